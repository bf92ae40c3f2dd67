#!/bin/bash
# scripts/reference_theta25.sh (`make reference-theta25`): the seven theta = 25 deg cases
# of the test program at the reference resolution with the fast path
# (configs/studies/fast_theta25.cfg: 2.5 mm, merged leapfrog at cfl 1), their Table 2
# by dfsph-post, and beside it the study's rows (tests/data/paper_table2_theta25.tsv)
# with each difference against the tolerance issue 24 sets (h_max, u_max, Hj 10 %; Qp
# 20 % where Qp > 0.01 m^2/s; RE 5 points; EB 0.05). Resumable like every study; ~100
# min on 2 cores, one run at a time with 2 threads. Writes, for committing,
#   docs/reference/table2_fast_theta25.csv, .md   dfsph-post's table2 of the study
#   docs/reference/fast_theta25_vs_study.md        the comparison
#   docs/reference/fast_theta25.txt                commit, machine, wall per case, wall_s
set -euo pipefail
. scripts/validation_lib.sh
REF=${REF:-docs/reference}
mkdir -p "$REF"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
reference_study fast_theta25 -j 1 --threads 2

# the comparison: columns of table2.csv by name; the study's values in its units (cm into m)
awk -F'\t' -v OFS='\t' '!/^#/ && $1 != "id" { print $1, $4, $5, $7, $9, $10, $11, $12 }' \
    tests/data/paper_table2_theta25.tsv >"$tmp/study.tsv"
awk -F, -v study="$tmp/study.tsv" '
    BEGIN { while ((getline l < study) > 0) { split(l, a, "\t"); id = a[1]; S[id, "hmax"] = a[2]; S[id, "umax"] = a[3];
            S[id, "hj"] = a[4]; S[id, "qp"] = a[5]; S[id, "qr"] = a[6]; S[id, "re"] = a[7]; S[id, "eb"] = a[8] } }
    NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
    function num(x) { return x != "" && x != "-" && x != "nan" }
    function rel(sim, pub, tol,   d) { if (!num(sim) || !num(pub)) return "-"; d = 100 * (sim - pub) / pub;
        return sprintf("%.4g (%+.0f %%%s)", sim, d, (d < 0 ? -d : d) <= tol ? "" : ", out") }
    function pts(sim, pub, tol,   d) { if (!num(sim) || !num(pub)) return "-"; d = sim - pub;
        return sprintf("%.1f (%+.1f%s)", sim, d, (d < 0 ? -d : d) <= tol ? "" : ", out") }
    function hm(sim, pubcm) { return num(pubcm) ? rel(sim, pubcm / 100, 10) : "-" }
    {
        id = $c["run"]
        qp = $c["qp_m2_s"]; pq = S[id, "qp"]
        qtxt = num(pq) && pq > 0.01 ? rel(qp, pq, 20) : (num(qp) ? sprintf("%.4g (study %s)", qp, pq) : "-")
        eb = $c["eb"]; pe = S[id, "eb"]
        etxt = num(eb) && num(pe) ? sprintf("%.3f (%+.3f%s)", eb, eb - pe, (eb - pe < 0 ? pe - eb : eb - pe) <= 0.05 ? "" : ", out") : "-"
        printf "| %s | %s | %s | %s | %s | %s | %s | %s |\n", id, hm($c["hmax_m"], S[id, "hmax"]),
            rel($c["umax_m_s"], S[id, "umax"], 10), hm($c["hj_m"], S[id, "hj"]), qtxt,
            num($c["qr_m2_s"]) ? sprintf("%.4g (study %s)", $c["qr_m2_s"], S[id, "qr"]) : "-",
            pts($c["re_pct"], S[id, "re"], 5), etxt
    }' "$REF/table2_fast_theta25.csv" >"$tmp/rows.md"
rev=$(git rev-parse --short HEAD 2>/dev/null || echo '?')
{
    echo "# The theta = 25 deg rows at 2.5 mm (fast path) against the study"
    echo
    echo "Written by \`make reference-theta25\` (scripts/reference_theta25.sh) at $rev on $(date -u +%F)."
    echo "dfsph: configs/studies/fast_theta25.cfg (dx = 2.5 mm, merged leapfrog at cfl 1); the study: tests/data/paper_table2_theta25.tsv."
    echo "Each cell: dfsph's value (its difference from the study's; \"out\": beyond issue 24's tolerance:"
    echo "h_max, u_max, Hj 10 %; Qp 20 % where the study's Qp > 0.01 m^2/s; RE 5 points; EB 0.05)."
    echo "Qp of the free flow I25 is its Qpf. Lengths in m, discharges in m^2/s, RE in %."
    echo
    echo "| case | h_max (m) | u_max (m/s) | Hj (m) | Qp (m^2/s) | Qr (m^2/s) | RE (%) | EB |"
    echo "|---|---:|---:|---:|---:|---:|---:|---:|"
    cat "$tmp/rows.md"
} >"$REF/fast_theta25_vs_study.md"
cat "$REF/fast_theta25_vs_study.md" "$REF/fast_theta25.txt"
