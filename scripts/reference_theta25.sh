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
reference_study fast_theta25 -j 1 --threads 2

study_comparison_md "$REF/table2_fast_theta25.csv" "$REF/fast_theta25_vs_study.md" reference-theta25 \
    "fast path" "configs/studies/fast_theta25.cfg (dx = 2.5 mm, merged leapfrog at cfl 1)"
cat "$REF/fast_theta25_vs_study.md" "$REF/fast_theta25.txt"
