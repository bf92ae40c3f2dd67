#!/usr/bin/env bash
# scripts/split_accuracy.sh -- `make split-accuracy` (issue 6): the split integrator
# (rk4_rkl2) at cfl 1.5, 1, 0.5 and 0.25 against the RK4 reference and an RK4
# round-off twin, I25-H2 at dx = 5 mm to t = 1 s (configs/acc_split.cfg, resumable).
# dfsph-post measures Hj, Qp and the retained fraction at the end (RE at t = 1 s; EB
# needs a free-flow run and is left out); the table gives each relative to the RK4
# run, and the twin's difference is the round-off band any 2 % claim must clear.
# Writes the section "split" of reports/validation/report.md and prints the table.
set -eu
cd "$(dirname "$0")/.."
. scripts/validation_lib.sh
S=acc_split
DB=$RESULTS/$S.db
run_study $S
"$BIN/dfsph-post" "$DB" --no-figures --quiet --reports "$REPORT/$S" --tables "$RESULTS/$S" --uncertainty none

T=$(mktemp -d /tmp/dfsph-split.XXXXXX)
trap 'rm -rf "$T"' EXIT
sqlite3 -separator ' ' "$DB" "SELECT pc.case_id, printf('%.0f', pc.wall_s), COALESCE(m.hj_m, 'nan'),
    COALESCE(m.qp_m2_s, 'nan'), COALESCE(m.re_pct, 'nan') FROM post_cases pc JOIN metrics m ON m.case_id = pc.case_id
    WHERE pc.status = 'done' ORDER BY pc.rowid" >"$T/cases"
grep -q '^rk4 ' "$T/cases" || { cat "$T/cases"; echo "split_accuracy: no finished rk4 case in $DB"; exit 1; }
steps() { awk '$1 == "steps" { print $2 }' "$RESULTS/$S/$1/timing.txt" 2>/dev/null || echo "-"; }
while read -r id _; do echo "$id $(steps "$id")"; done <"$T/cases" >"$T/steps"
awk 'NR == FNR { st[$1] = $2; next }
     { L[FNR] = $0 } $1 == "rk4" { h = $3; q = $4; r = $5 }
     END { for (i = 1; i <= FNR; i++) { split(L[i], v, " ")
             printf "| %s | %s | %s | %.4f | %+.2f %% | %.5f | %+.2f %% | %.2f | %+.2f pt |\n", v[1], v[2], st[v[1]],
                    v[3], 100 * (v[3] - h) / h, v[4], 100 * (v[4] - q) / q, v[5], v[5] - r } }' "$T/steps" "$T/cases" >"$T/table"
{
    echo "<!-- split:begin (scripts/split_accuracy.sh writes this section) -->"
    echo "## The split integrator against RK4 (issue 6)"
    echo
    echo "I25-H2 at dx = 5 mm to t = 1 s (configs/$S.cfg; database \`$DB\`), 1 thread per run."
    echo "Hj and Qp by dfsph-post's definitions; the retained fraction at t = 1 s (RE's"
    echo "definition, read before the end of the outflow). Differences relative to the RK4 run;"
    echo "rk4_twin is RK4 with the neighbour sort every 51 steps instead of 50 (round-off only)."
    echo
    echo "| case | wall s | steps | Hj (m) | Hj vs RK4 | Qp (m²/s) | Qp vs RK4 | retained (%) | vs RK4 |"
    echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|"
    cat "$T/table"
    echo
    echo "Discussion: docs/performance.md. Regenerate: \`make split-accuracy\`."
    echo "(generated $(date -u +%Y-%m-%d) by $(git describe --always --dirty 2>/dev/null || echo unknown))"
    echo "<!-- split:end -->"
} >"$T/section"
report_section split "$T/section" "$REPORT/report.md"
cat "$T/table"
echo "split_accuracy: $REPORT/report.md"
