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

study_comparison "$REF/table2_fast_theta25.csv" >"$tmp/rows.md"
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
