#!/bin/bash
# scripts/work_share.sh (`make work-share`): where the particles of I25-H2 are,
# snapshot by snapshot, at 1 cm and 5 mm (configs/studies/work_share.cfg) and, where
# results/fast_theta25/I25-H2 exists, at 2.5 mm: the share of the debris at rest and
# the share near the bottom outlet, measured by tests/work_share.c (its header defines
# still, quiet, the speed factor c and the outlet's zone). Writes the section
# work_share of reports/validation/report.md and each run's full table beside it.
#
# The ceilings of a two-level resolution (fine inside R of the outlet, 2x coarser
# outside) follow from the share f of the particle-steps inside R of a uniform run:
# cost (f + (1 - f)/4) of the uniform run's with one time step for all, (f + (1 - f)/8)
# with a time step per level; the transition band, splitting and merging are not
# counted, so these bound the speed-up from above.
set -euo pipefail
. scripts/validation_lib.sh
run_study work_share
out=$REPORT/work_share
mkdir -p "$out"
sec=$out/section.md
rows_rest=$out/rest.md rows_zone=$out/zone.md
: >"$rows_rest"
: >"$rows_zone"
for dir in "$RESULTS"/work_share/dx10 "$RESULTS"/work_share/dx5 "$RESULTS"/fast_theta25/I25-H2; do
    [ -d "$dir" ] && ls "$dir"/snap_*.h5 >/dev/null 2>&1 || continue
    tab=$out/$(echo "$dir" | tr / _).txt
    "$TESTBIN/work_share" "$dir" >"$tab"
    dxv=$(sed -n 's/^ *dx = \([0-9.e-]*\);.*/\1/p' "$dir/config.resolved.cfg" | head -1)
    awk -v run="$dir" -v dx="$dxv" -v rest="$rows_rest" -v zone="$rows_zone" '
        /^# u_c/ { split($0, a, "= "); split(a[3], b, ","); uc = b[1] }
        /^[0-9]/ { q1 = $4; q2 = $6; q5 = $8; um = $9 }
        /^mean/ { for (k = 1; k <= NF; k++) M[$k] = $(k + 1) }
        /^slow film/ { film = "-"; if (match($0, /from t = [0-9.]+ s, mean over the run [0-9.]+/)) {
            split(substr($0, RSTART, RLENGTH), a, " "); film = sprintf("%.1f %% from t = %s s", 100 * a[10], a[4]) } }
        END {
            printf "| %s | %s | %s | %.1f %% / %.1f %% | %.1f %% / %.1f %% | %.1f %% / %.1f %% | %s | %s |\n", run, dx, uc,
                100 * M["quiet_c1"], 100 * q1, 100 * M["quiet_c2"], 100 * q2, 100 * M["quiet_c5"], 100 * q5, um,
                film >>rest
            printf "| %s | %s", run, dx >>zone
            split("0.05 0.10 0.20", R, " ")
            for (r = 1; r <= 3; r++) { f = M["near_r" R[r]];
                printf " | %.1f %% (%.1fx, %.1fx)", 100 * f, 1 / (f + (1 - f) / 4), 1 / (f + (1 - f) / 8) >>zone }
            printf " |\n" >>zone
        }' "$tab"
done
{
    echo "<!-- work_share:begin (scripts/work_share.sh, $(date -u +%F), $(git rev-parse --short HEAD 2>/dev/null || echo '?')) -->"
    echo "## Where the particles are (make work-share)"
    echo
    echo "I25-H2 to 5 s, merged leapfrog at cfl 1; shares of the fluid particles averaged over the snapshots"
    echo "after t = 0, and at the last one (tests/work_share.c: still = unyielded and slower than"
    echo "c gamma_dot_c h; quiet = still with every fluid neighbour within 2h still; slow film = upstream of"
    echo "the barrier's face less 0.40 m and slower than 0.05 m/s, once the 0.20 m behind it are: a 4:1 merge"
    echo "would save 3/4 of its share)."
    echo
    echo "| run | dx (m) | u_c at c = 1 (m/s) | quiet, c = 1: mean / at 5 s | quiet, c = 2 | quiet, c = 5 | median speed of the unyielded at 5 s (m/s) | slow film behind the front: mean over the run |"
    echo "|---|---:|---:|---:|---:|---:|---:|---:|"
    cat "$rows_rest"
    echo
    echo "Within R of the outlet's centre, mean over the snapshots after t = 0 (in brackets: the"
    echo "speed-up ceilings of a resolution 2x coarser outside R, one time step / a time step per level)."
    echo
    echo "| run | dx (m) | R = 5 cm | R = 10 cm | R = 20 cm |"
    echo "|---|---:|---:|---:|---:|"
    cat "$rows_zone"
    echo "<!-- work_share:end -->"
} >"$sec"
rm -f "$rows_rest" "$rows_zone"
cat "$sec"
report_section work_share "$sec" "$REPORT/report.md"
