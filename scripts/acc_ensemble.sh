#!/usr/bin/env bash
# scripts/acc_ensemble.sh -- `make acc-ensemble` (issue 6): the fast path's accuracy
# against RK4 with the trajectory scatter measured on both sides. Runs
# configs/studies/acc_ensemble.cfg (I25-H2 at dx = 5 mm to t = 1 s; every scheme several times
# with a round-off perturbation, numerics.sort_every; resumable), post-processes it,
# and prints per scheme (the case label up to its first '_': rk4, merge, rkl1, m05, lf, split) the
# members' mean of Hj, Qp, RE and EB, their sample standard deviation, and the mean's
# difference from the RK4 members' mean with its standard error
# sqrt(sd_a^2/n_a + sd_rk4^2/n_rk4). EB of a member counts only where dfsph-post
# compared it with a free flow of its own scheme (label <scheme>free_*: the same
# numerics, and the same sort_every where there is one; post_compute.c find_refs).
# Writes the section "ensemble" of reports/validation/report.md.
set -eu
cd "$(dirname "$0")/.."
. scripts/validation_lib.sh
S=acc_ensemble
run_study $S
T=$(mktemp -d /tmp/dfsph-ensemble.XXXXXX)
trap 'rm -rf "$T"' EXIT
ensemble_cases $S rk4 >"$T/cases"
ensemble_table rk4 RK4 <"$T/cases" >"$T/table"
cat "$T/table"
{
    echo "<!-- ensemble:begin (scripts/acc_ensemble.sh; do not edit) -->"
    echo "## The fast path against RK4, with round-off members (\`make acc-ensemble\`)"
    echo
    echo "I25-H2 at dx = 5 mm to t = 1 s (configs/studies/acc_ensemble.cfg); each scheme run with"
    echo "numerics.sort_every = 45-55 (round-off perturbations). Values: members' mean ±"
    echo "sample standard deviation; differences: mean against the RK4 members' mean ± its"
    echo "standard error. EB (energy breaking) of a member against the free flow of its own"
    echo "scheme (label <scheme>free_*), where the study has one; the free runs' own"
    echo "scatter enters through their round-off members (the same sort_every)."
    echo
    cat "$T/table"
    echo
    echo "Members:"
    echo
    ensemble_members <"$T/cases"
    echo "<!-- ensemble:end -->"
} >"$T/section"
report_section ensemble "$T/section" "$REPORT/report.md"
echo "acc_ensemble: table in $REPORT/report.md (section ensemble)"

# Headline numbers against tests/golden/validate_acc_ensemble.ref (golden_check,
# scripts/validation_lib.sh): the members and the mean Hj, Qp, RE and EB of RK4 and of
# the fast path (the merged leapfrog, label merge), the two the table compares.
awk '{ g = $1; sub(/_.*/, "", g); if (g != "rk4" && g != "merge") next
       m[g]++; for (k = 1; k <= 4; k++) if ($(k + 1) != "nan") { n[g, k]++; s[g, k] += $(k + 1) } }
     END { split("hj_m qp_m2_s re_pct eb", name, " ")
           for (g in m) { printf "%s.members %d\n", g, m[g]
             for (k = 1; k <= 4; k++) printf "%s.%s_mean %s\n", g, name[k], n[g, k] ? sprintf("%.6g", s[g, k] / n[g, k]) : "nan" } }' \
    "$T/cases" >"$T/values"
golden_pick "$T/values" >"$T/headlines" <<'EOF'
# The members are the study's (a member that fails or is added changes the means).
rk4.members abs 0
merge.members abs 0
# A mean of n round-off members scatters by sd / sqrt(n), a new draw against the old by
# sqrt(2) times that (docs/performance.md's table: RK4 and merge, n = 8): Hj 0.65 / 1.1 %,
# Qp 1.2 / 1.0 %, RE 0.02 / 0.03 points, EB 0.0006 / 0.0004. The tolerances are 2.7 to
# 9 of those. (The study pins model.md's surface rule: the switch of the default does not
# reach it.)
rk4.hj_m_mean rel 0.03
rk4.qp_m2_s_mean rel 0.05
rk4.re_pct_mean abs 0.1
rk4.eb_mean abs 0.003
merge.hj_m_mean rel 0.03
merge.qp_m2_s_mean rel 0.05
merge.re_pct_mean abs 0.1
merge.eb_mean abs 0.003
EOF
golden_check acc_ensemble "$T/headlines" acc-ensemble
