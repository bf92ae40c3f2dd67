#!/usr/bin/env bash
# scripts/acc_every.sh -- `make acc-every` (issue 25): numerics.viscous_every, the merged
# viscous sub-step at every N-th step only, against every step (the paper preset's fast
# path) with round-off members. Runs configs/studies/acc_every.cfg (I25-H2 at dx = 5 mm
# to t = 1 s; resumable), post-processes it, and prints per scheme (merge, every2,
# every4) the members' mean of Hj, Qp, RE and EB ± their sample standard deviation with
# the mean's difference from the merge members' (ensemble_table, scripts/validation_lib.sh),
# and the cost: steps, viscous matrix applications and wall per member (timing.txt;
# the walls compare only within one run of this script, on one machine).
# Writes the section "every" of reports/validation/report.md.
set -eu
cd "$(dirname "$0")/.."
. scripts/validation_lib.sh
S=acc_every
run_study $S
T=$(mktemp -d /tmp/dfsph-every.XXXXXX)
trap 'rm -rf "$T"' EXIT
ensemble_cases $S merge >"$T/cases"
ensemble_table merge merge <"$T/cases" >"$T/table"
# the cost of the dam runs (not the free flows), per scheme
for id in $(sqlite3 "$RESULTS/$S.db" "SELECT id FROM cases WHERE status = 'done' AND id NOT LIKE '%free%' ORDER BY seq"); do
    awk -v id="$id" '{ v[$1] = $2 } END { print id, v["steps"], v["viscous_applications"], v["wall"] }' "$RESULTS/$S/$id/timing.txt"
done | awk '{ g = $1; sub(/_.*/, "", g); if (!(g in n)) order[++ng] = g
              n[g]++; st[g] += $2; va[g] += $3; w[g] += $4
              if (!(g in lo) || $4 < lo[g]) lo[g] = $4; if ($4 > hi[g]) hi[g] = $4 }
     END { print "| scheme | members | steps | viscous applications | per step | wall per member (s) |"
           print "|---|---:|---:|---:|---:|---:|"
           for (i = 1; i <= ng; i++) { g = order[i]
               printf "| %s | %d | %.0f | %.0f | %.2f | %.0f (%.0f-%.0f) |\n", g, n[g], st[g] / n[g], va[g] / n[g],
                      va[g] / st[g], w[g] / n[g], lo[g], hi[g] } }' >"$T/cost"
cat "$T/table"
echo
cat "$T/cost"
{
    echo "<!-- every:begin (scripts/acc_every.sh; do not edit) -->"
    echo "## The viscous sub-step every N steps, with round-off members (\`make acc-every\`)"
    echo
    echo "I25-H2 at dx = 5 mm to t = 1 s (configs/studies/acc_every.cfg): the merged leapfrog at"
    echo "cfl 1 with numerics.viscous_every = 1 (merge: the paper preset's numerics), 2 and 4,"
    echo "each run with numerics.sort_every = 45-55 (round-off perturbations). Values: members'"
    echo "mean ± sample standard deviation; differences: mean against the merge members' mean"
    echo "± its standard error. EB against the free flow of the member's own scheme."
    echo
    cat "$T/table"
    echo
    echo "Cost of the finished dam runs (means per member; walls from one machine, one run at a time):"
    echo
    cat "$T/cost"
    echo
    echo "Members:"
    echo
    ensemble_members <"$T/cases"
    echo "<!-- every:end -->"
} >"$T/section"
report_section every "$T/section" "$REPORT/report.md"
echo "acc_every: table in $REPORT/report.md (section every)"
