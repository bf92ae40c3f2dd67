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
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
unc=none
if [ -f "$RESULTS/conv_flume.db" ] &&
   [ "$(sqlite3 "$RESULTS/conv_flume.db" "SELECT count(*) FROM sqlite_master WHERE name = 'gci'")" = 1 ]; then
    unc=$RESULTS/conv_flume.db
else
    echo "reference_paper: no table gci in $RESULTS/conv_flume.db (make validate-flume): Table 2 without bands"
fi
REF_NAME=paper REF_PRESET=paper REF_IMPORT="fast_theta25 fast_theta15_35" REF_UNCERTAINTY=$unc \
    reference_study test_program -j 2 --threads 1

study_comparison "$REF/table2_paper.csv" >"$tmp/rows.md"
rev=$(git rev-parse --short HEAD 2>/dev/null || echo '?')
{
    echo "# The theta = 25 deg rows of the paper preset's Table 2 against the study"
    echo
    echo "Written by \`make reference-paper\` (scripts/reference_paper.sh) at $rev on $(date -u +%F)."
    echo "dfsph: docs/reference/table2_paper.csv (configs/studies/test_program.cfg, preset paper: dx = 2.5 mm,"
    echo "merged leapfrog at cfl 1); the study: tests/data/paper_table2_theta25.tsv."
    echo "Each cell: dfsph's value (its difference from the study's; \"out\": beyond issue 24's tolerance:"
    echo "h_max, u_max, Hj 10 %; Qp 20 % where the study's Qp > 0.01 m^2/s; RE 5 points; EB 0.05)."
    echo "Qp of the free flow I25 is its Qpf. Lengths in m, discharges in m^2/s, RE in %."
    echo "Bands: $unc. Why each metric outside lies there: docs/validation.md, \"The θ = 25° rows at the reference resolution\"."
    echo
    echo "| case | h_max (m) | u_max (m/s) | Hj (m) | Qp (m^2/s) | Qr (m^2/s) | RE (%) | EB |"
    echo "|---|---:|---:|---:|---:|---:|---:|---:|"
    cat "$tmp/rows.md"
} >"$REF/paper_vs_study.md"
cat "$REF/paper_vs_study.md" "$REF/paper.txt"
