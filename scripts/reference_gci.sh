#!/bin/bash
# scripts/reference_gci.sh (`make reference-gci`): the convergence of the outlet metrics
# over three resolution levels of the outlet region (issue 25), from
# configs/studies/gci_outlet.cfg: I25, I25-H1 and I25-H2 with the fast path and a
# refinement zone at the outlet, the scene at dx = 1 cm, 5 mm, 2.5 mm and the zone at
# half of it (5, 2.5, 1.25 mm). Resumable like every study; a run per core, 1 thread
# each. Writes, for committing,
#   docs/reference/gci.csv   one row per case, metric and level:
#                            case, metric, level, dx_m, value, order, gci_pct
#                            (dx_m: the zone's spacing, dx/2; order and gci_pct repeated
#                            on each row of their case and metric; order empty where the
#                            three levels show none: oscillatory or divergent)
#   docs/reference/gci.md    the same as a table, with each sequence's convergence
#   docs/reference/gci.txt   commit, machine, wall per case
#
# The grid convergence index (Roache 1998, Verification and Validation in Computational
# Science and Engineering; Celik et al. 2008, J. Fluids Eng. 130, 078001), as
# scripts/gci.awk computes it for make validate-flume: with f1, f2, f3 the values on the
# fine, middle and coarse levels and r = 2 the ratio, a monotone sequence
# (0 < (f2 - f1)/(f3 - f2) < 1) has the observed order p = ln((f3 - f2)/(f2 - f1))/ln r
# and GCI = 1.25 |f2 - f1| / |f1| / (r^min(p, 2) - 1); an oscillatory or divergent one
# has no order and GCI = 3 |f2 - f1| / |f1| / (r - 1).
# The metrics are dfsph-post's (table metrics): qp_m2_s, re_pct and eb; EB of each level
# against that level's free flow (post_compute.c, find_refs: the same dx).
set -euo pipefail
. scripts/validation_lib.sh
REF=${REF:-docs/reference}
S=gci_outlet
METRICS="qp_m2_s re_pct eb"
mkdir -p "$REF"
run_study "$S"   # a run per core, 1 thread each (dfsph-sweep run's defaults)
"$BIN/dfsph-post" "$RESULTS/$S.db" --uncertainty none --no-figures --quiet --tables "$RESULTS/$S"

T=$(mktemp -d /tmp/dfsph-gci.XXXXXX)
trap 'rm -rf "$T"' EXIT
# gci.awk's input: "kind dx case wall v..." sorted by kind, then dx ascending; the kind
# is the case without its level (I25-H2), dx the zone's spacing
# (EB only against the free flow of its own level: dfsph-post falls back to another
# level's when its own has not run, which is no member of the sequence)
sqlite3 -separator ' ' "$RESULTS/$S.db" "SELECT substr(pc.case_id, instr(pc.case_id, '-') + 1), 0.5 * pc.dx_m,
    pc.case_id, printf('%.1f', pc.wall_s), COALESCE(m.qp_m2_s, 'nan'), COALESCE(m.re_pct, 'nan'),
    CASE WHEN f.dx_m = pc.dx_m THEN COALESCE(m.eb, 'nan') ELSE 'nan' END
    FROM post_cases pc JOIN metrics m ON m.case_id = pc.case_id LEFT JOIN post_cases f ON f.case_id = pc.free_ref
    WHERE pc.status = 'done' AND pc.kind = 'open' ORDER BY 1, 2" >"$T/cases"
awk -v metrics="$METRICS" -f scripts/gci.awk "$T/cases" >"$T/gci"
[ "$(wc -l <"$T/gci")" -gt 1 ] || { echo "$S: fewer than three finished levels of a case: no GCI"; exit 1; }

# the long form (scripts/gci_long.awk), with each level's label (Z10, Z5, Z2.5)
awk '{ l = $3; sub(/-.*/, "", l); printf "%s,%s,%s\n", $1, l, $2 }' "$T/cases" >"$T/levels"
awk -f scripts/gci_long.awk "$T/levels" "$T/gci" >"$REF/gci.csv"

{
    echo "# The outlet metrics over three levels of the outlet region (make reference-gci)"
    echo
    echo "configs/studies/gci_outlet.cfg: the fast path, a zone at half the scene's spacing in the box"
    echo "x = 1.54-1.72 m, y = -0.05-0.08 m around the outlet; the scene at 1 cm, 5 mm, 2.5 mm (levels"
    echo "Z10, Z5, Z2.5), the zone at 5, 2.5, 1.25 mm (dx_m below). Ratio 2. GCI of the finest level"
    echo "(Roache; scripts/reference_gci.sh has the formulas); issue 25 asks GCI <= 10 % for Qp of"
    echo "I25-H2 and <= 20 % for I25-H1, with an observed order."
    echo
    echo "| case | metric | Z10 | Z5 | Z2.5 | convergence | order p | GCI |"
    echo "|---|---|---:|---:|---:|---|---:|---:|"
    awk -F, 'NR > 1 { printf "| %s | %s | %.4g | %.4g | %.4g | %s | %s | %s |\n", $2, $1, $8, $7, $6, $9,
                      ($10 == "" ? "-" : sprintf("%.2f", $10)), ($12 == "" ? "-" : sprintf("%.1f %%", 100 * $12)) }' "$T/gci"
    # what has fewer than three levels with a value: its levels so far
    awk -v metrics="$METRICS" 'BEGIN { nm = split(metrics, M, " ") }
        { k = $1; if (!(k in seen)) { seen[k] = 1; ks[++nk] = k }
          for (j = 1; j <= nm; j++) if ($(4 + j) != "nan") { n[k, j]++; v[k, j] = v[k, j] sprintf(" %s %.4g,", $3, $(4 + j)) } }
        END { for (a = 1; a <= nk; a++) for (j = 1; j <= nm; j++) if (n[ks[a], j] < 3) {
                  if (!hdr++) print "\nNot yet on three levels (the runs so far; `make reference-gci` resumes):\n"
                  s = v[ks[a], j]; sub(/,$/, "", s); printf "- %s %s:%s\n", ks[a], M[j], (s == "" ? " none" : s) } }' "$T/cases"
} >"$REF/gci.md"
reference_provenance "$S" "$REF/gci.txt" "dfsph-sweep run (a run per core, 1 thread each)"
cat "$REF/gci.md"
