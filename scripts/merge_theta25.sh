#!/bin/bash
# scripts/merge_theta25.sh (`make merge-theta25`): merging back outside a refinement zone
# (issue 25, lever 1; resolution.refine_merge, solver/sim.h, levels;
# configs/studies/merge_theta25.cfg): refine_theta25's zone runs of I25, I25-H0 and
# I25-H2 at 5 mm and 1 cm, without (Z) and with (M) the merge, and their Table 2 by
# dfsph-post. Resumable like every study; ~1 h on 2 cores, two runs at a time with 1
# thread each, the H2 pair of 5 mm side by side first. Writes, for committing,
#   docs/reference/table2_merge_theta25.csv, .md   dfsph-post's table2 of the study
#   docs/reference/merge_theta25.txt               commit, machine, wall per case, wall_s
# docs/validation.md and docs/performance.md ("A refinement zone") read them.
set -euo pipefail
. scripts/validation_lib.sh
REF=${REF:-docs/reference}
mkdir -p "$REF"
reference_study merge_theta25 -j 2 --threads 1
cat "$REF/table2_merge_theta25.md" "$REF/merge_theta25.txt"
