#!/bin/bash
# scripts/refine_theta25.sh (`make refine-theta25`): a refinement zone at the dam (issue
# 25, lever 1; configs/studies/refine_theta25.cfg): I25, I25-H0 and I25-H2 at 1 cm and
# 5 mm with the fast path, uniform and with the debris at half the spacing in the box
# around the barrier and its outlet, and their Table 2 by dfsph-post. Resumable like
# every study; ~45 min on 2 cores, two runs at a time with 1 thread each. Writes, for
# committing,
#   docs/reference/table2_refine_theta25.csv, .md   dfsph-post's table2 of the study
#   docs/reference/refine_theta25.txt               commit, machine, wall per case, wall_s
# docs/validation.md ("A refinement zone") sets them beside the uniform 2.5 mm rows of
# docs/reference/table2_fast_theta25.csv.
set -euo pipefail
. scripts/validation_lib.sh
REF=${REF:-docs/reference}
mkdir -p "$REF"
reference_study refine_theta25 -j 2 --threads 1
cat "$REF/table2_refine_theta25.md" "$REF/refine_theta25.txt"
