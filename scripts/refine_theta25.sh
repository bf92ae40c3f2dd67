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
if [ "${VALIDATE_NO_RUN:-0}" != 1 ]; then
    "$BIN/dfsph-sweep" init refine_theta25 --results "$RESULTS"
    st=0
    "$BIN/dfsph-sweep" run refine_theta25 --results "$RESULTS" -j 2 --threads 1 || st=$?
    [ $st -eq 0 ] || { echo "refine_theta25.sh: dfsph-sweep run ended with $st (75: interrupted, run again)"; exit $st; }
fi
"$BIN/dfsph-post" "$RESULTS/refine_theta25.db" --uncertainty none --no-figures --tables "$RESULTS/refine_theta25"
cp "$RESULTS/refine_theta25/table2.csv" "$REF/table2_refine_theta25.csv"
cp "$RESULTS/refine_theta25/table2.md" "$REF/table2_refine_theta25.md"
reference_provenance refine_theta25 "$REF/refine_theta25.txt"
sed -i 's/^runs = .*/runs = two at a time, 1 thread each (dfsph-sweep run -j 2 --threads 1)/' "$REF/refine_theta25.txt"
cat "$REF/table2_refine_theta25.md" "$REF/refine_theta25.txt"
