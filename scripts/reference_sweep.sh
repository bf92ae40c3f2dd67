#!/bin/bash
# scripts/reference_sweep.sh (`make reference-sweep`): issue 25's timing of the whole
# paper sweep as a user runs it: a fresh clone of the committed HEAD in a scratch
# folder, `make sweep` there (the paper preset, 21 runs, build included) timed end to
# end, and docs/reference/sweep_paper.txt with the commit, the machine and a line
# `wall_s = N`. Nothing of this checkout's results/ is used or touched.
#
# Interrupted, run it again with the same SWEEP_DIR (printed at the start) and it
# resumes the sweep there, as `make sweep` does; each stretch's wall time is kept in
# SWEEP_DIR/segments, and sweep_paper.txt gives their sum and their number (a sweep
# timed in one stretch says `segments = 1`). Machine time: ~2.5 h on 2 cores
# (docs/reference/paper.txt: the runs alone). SWEEP_STUDY and SWEEP_PRESET (default
# test_program, paper) time another study, into $REF/sweep_<study>_<preset>.txt (the
# script's own check: SWEEP_STUDY=test_tiny SWEEP_PRESET= REF=/tmp/x, seconds). After
# each stretch a calibration run measures the machine's speed (calibrate, below).
set -euo pipefail
cd "$(dirname "$0")/.."
REF=${REF:-docs/reference}
rev=$(git rev-parse HEAD)
study=${SWEEP_STUDY:-test_program}
preset=${SWEEP_PRESET-paper}
out=$REF/sweep_paper.txt
[ "$study/$preset" = test_program/paper ] || out=$REF/sweep_${study}_${preset:-default}.txt
W=${SWEEP_DIR:-}
if [ -z "$W" ]; then
    W=$(mktemp -d /tmp/dfsph-sweep.XXXXXX)
fi
echo "reference_sweep: SWEEP_DIR=$W (rerun with it to resume)"
if [ ! -d "$W/dfsph/.git" ]; then
    git clone -q --no-local . "$W/dfsph"
    git -C "$W/dfsph" checkout -q "$rev"
fi
have=$(git -C "$W/dfsph" rev-parse HEAD)
# a sweep begun at an older commit is resumed, and times that commit
[ "$have" = "$rev" ] || { echo "reference_sweep: resuming the sweep of $(git -C "$W/dfsph" rev-parse --short HEAD) in $W (HEAD is $(git rev-parse --short HEAD))"; rev=$have; }
# The machine's speed at the end of each stretch, outside the timed part: two runs of
# the 2.5 mm flume at once (as the sweep runs them: 1 thread each), CALIB_STEPS steps
# of the paper preset's numerics from t = 0; steps/s of each, from its timing.txt.
# Shared cores vary: one case has run at 37-40 and at 57-61 steps/s two at a time on
# the same machine on other days, so a wall is read beside this number.
calibrate() {
    local b=$W/dfsph/bin/dfsph-solve c=$W/calib.d k
    [ -x "$b" ] || return 0
    rm -rf "$c"; mkdir -p "$c"
    for k in 1 2; do
        "$b" "$W/dfsph/configs/flume.cfg" --dx "${CALIB_DX:-0.0025}" --steps "${CALIB_STEPS:-300}" --threads 1 --quiet \
            --set numerics.integrator='"leapfrog_rkl2"' --set numerics.cfl=1 --set numerics.viscous_merge=true \
            --out "$c/$k" 2>/dev/null &
    done
    wait
    for k in 1 2; do
        awk '$1 == "steps" { n = $2 } $1 == "wall" { w = $2 } END { if (w > 0) printf "%.1f\n", n / w }' "$c/$k/timing.txt" 2>/dev/null
    done | paste -sd ' ' >>"$W/calib"
    rm -rf "$c"
}
t0=$(date +%s.%N)
st=0
make -C "$W/dfsph" sweep STUDY="$study" PRESET="$preset" || st=$?
t1=$(date +%s.%N)
awk -v a="$t0" -v b="$t1" -v s="$st" 'BEGIN { printf "%.1f %d\n", b - a, s }' >>"$W/segments"
calibrate
[ $st -eq 0 ] || { echo "reference_sweep: make sweep ended with $st; run again with SWEEP_DIR=$W to resume"; exit $st; }
db=$W/dfsph/results/$study.db
{
    echo "commit = $(git rev-parse --short "$rev") (the sweep's checkout: a fresh clone, build included)"
    echo "machine = $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //')"
    echo "command = make sweep STUDY=$study${preset:+ PRESET=$preset} (dfsph-sweep run's defaults: a run per core, 1 thread each)"
    echo "cases = $(sqlite3 "$db" "SELECT count(*) FROM cases WHERE status = 'done'") done of $(sqlite3 "$db" "SELECT count(*) FROM cases")"
    echo "runs_wall_s = $(sqlite3 "$db" "SELECT printf('%.0f', sum(wall_s)) FROM cases") (the runs' walls summed: core time)"
    echo "segments = $(wc -l <"$W/segments") (stretches of wall time; 1: uninterrupted)"
    [ -s "$W/calib" ] && echo "calib_steps_per_s = $(paste -sd ';' "$W/calib") (after each stretch: two 2.5 mm flume runs at once, ${CALIB_STEPS:-300} steps of the paper preset's numerics, 1 thread each; the machine's speed)"
    awk '{ s += $1 } END { printf "wall_s = %.0f\n", s }' "$W/segments"
} >"$out"
cat "$out"
