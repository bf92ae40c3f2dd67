#!/bin/bash
# scripts/reference_paper.sh (`make reference-paper`): the test program's 21 cases at its
# paper preset (configs/studies/test_program.cfg: 2.5 mm, the fast path), the database
# `make sweep` makes (results/test_program.db: this target and `make sweep` take up each
# other's runs), and its Table 2 by dfsph-post with the resolution bands of
# results/conv_flume.db (`make validate-flume`) where it holds a table gci, else without
# bands. Runs of the same resolved configuration made by fast_theta25 or fast_theta15_35
# (`make reference-theta25`, `make reference-theta15-35`) are adopted (dfsph-sweep
# import), the rest run, two at a time with 1 thread each (what all 21 cost:
# docs/reference/paper.txt). Resumable like every study. Writes, for committing,
#   docs/reference/table2_paper.csv, .md   dfsph-post's table2 (issue 24's Table 2)
#   docs/reference/paper.txt               commit, machine, wall per case, wall_s (their sum)
#   docs/reference/paper_vs_study.md       the theta = 25 deg rows against the study's
set -euo pipefail
. scripts/validation_lib.sh
REF=${REF:-docs/reference}
mkdir -p "$REF"
unc=none
if [ -f "$RESULTS/conv_flume.db" ] &&
   [ "$(sqlite3 "$RESULTS/conv_flume.db" "SELECT count(*) FROM sqlite_master WHERE name = 'gci'")" = 1 ]; then
    unc=$RESULTS/conv_flume.db
else
    echo "reference_paper: no table gci in $RESULTS/conv_flume.db (make validate-flume): Table 2 without bands"
fi
REF_NAME=paper REF_PRESET=paper REF_IMPORT="fast_theta25 fast_theta15_35" REF_UNCERTAINTY=$unc \
    reference_study test_program -j 2 --threads 1

study_comparison_md "$REF/table2_paper.csv" "$REF/paper_vs_study.md" reference-paper \
    "the paper preset" \
    "docs/reference/table2_paper.csv (configs/studies/test_program.cfg, preset paper: dx = 2.5 mm, merged leapfrog at cfl 1)" \
    "Bands: $unc. Why each metric outside lies there: docs/validation.md, \"The θ = 25° rows at the reference resolution\"."
cat "$REF/paper_vs_study.md" "$REF/paper.txt"
