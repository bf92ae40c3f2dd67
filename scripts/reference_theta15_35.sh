#!/bin/bash
# scripts/reference_theta15_35.sh (`make reference-theta15-35`): the fourteen theta = 15
# and 35 deg cases of the test program, the slopes the study withholds for a blind check,
# at the reference resolution with the fast path (configs/studies/fast_theta15_35.cfg:
# 2.5 mm, merged leapfrog at cfl 1), and their Table 2 by dfsph-post. Resumable like
# every study; ~4 h on 2 cores, one run at a time with 2 threads. Writes, for committing,
#   docs/reference/table2_fast_theta15_35.csv, .md   dfsph-post's table2 of the study
#   docs/reference/fast_theta15_35.txt               commit, machine, wall per case, wall_s
# (no comparison: the study's rows for these slopes are not given to the project).
set -euo pipefail
. scripts/validation_lib.sh
REF=${REF:-docs/reference}
mkdir -p "$REF"
reference_study fast_theta15_35 -j 1 --threads 2
cat "$REF/table2_fast_theta15_35.md" "$REF/fast_theta15_35.txt"
