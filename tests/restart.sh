#!/usr/bin/env bash
# Restart tests (issue 3): interrupt a run any way you like, resume it, and it ends
# in the same bytes as the run that was never interrupted.
#
#   restart.sh BIN TESTBIN WORKDIR kill      SIGKILL at random moments, resume each time
#   restart.sh BIN TESTBIN WORKDIR term      SIGTERM: checkpoint, exit 75, resume
#   restart.sh BIN TESTBIN WORKDIR damaged   truncated / bit-flipped newest checkpoint; truncated final.h5
#   restart.sh BIN TESTBIN WORKDIR config    a checkpoint of another configuration: exit 2
#   restart.sh BIN TESTBIN WORKDIR diskfull  failing checkpoint writes (injected; tmpfs if mountable)
#
# The case: the flume at dx = 1 cm to t = 0.4 s (split integrator, or the one named
# by RESTART_INTEGRATOR; RESTART_SET adds options, e.g. --set KEY=VALUE), checkpoints
# every 0.02 s of simulated time, snapshots every 0.1 s. Compared: final.h5 /particles and monitors.h5 (h5diff, exact).
set -u
BIN=$1; TESTBIN=$2; W=$3; WHAT=$4
SOLVE="$BIN/dfsph-solve"
CASE=(configs/flume.cfg --dx 0.01 --until 0.4 --set numerics.integrator=${RESTART_INTEGRATOR:-rk4_rkl2}
      --set numerics.cfl=${RESTART_CFL:-1.0} --set checkpoint.interval=0.02
      --set output.interval=0.1 --quiet ${RESTART_SET:-})
mkdir -p "$W"

reference() {
    [ -f "$W/ref/final.h5" ] || "$SOLVE" "${CASE[@]}" --out "$W/ref" || { echo "  reference run failed"; exit 1; }
}

same_as_reference() {
    local d=$1 ok=0
    if h5diff -q "$W/ref/final.h5" "$d/final.h5" /particles /particles; then
        echo "  final.h5 /particles identical to the uninterrupted run  ok"
    else
        echo "  final.h5 /particles differ from the uninterrupted run  FAIL"; ok=1
    fi
    if h5diff -q "$W/ref/monitors.h5" "$d/monitors.h5"; then
        echo "  monitors.h5 identical ($(h5ls "$d/monitors.h5/time" | awk '{print $3}' | tr -d '{}' | cut -d/ -f1) samples)  ok"
    else
        echo "  monitors.h5 differs from the uninterrupted run  FAIL"; ok=1
    fi
    return $ok
}

checkpoints() { ls "$1"/checkpoint_*.h5 2>/dev/null | sort; }
# all_valid DIR: DIR holds at least one checkpoint, and check_checkpoint finds every one valid
# (a glob that matched nothing must fail, not pass as "all of none valid")
all_valid() {
    local cps; mapfile -t cps < <(checkpoints "$1")
    [ ${#cps[@]} -gt 0 ] || { echo "  no checkpoint in $1  FAIL"; return 1; }
    "$TESTBIN/check_checkpoint" "${cps[@]}"
}

# run the case in the background, signal it `delay` seconds after it wrote n new
# checkpoints (progress, not wall time alone: the same test runs on fast and slow
# machines); echo its exit status
run_and_signal() {
    local d=$1 sig=$2 n=$3 delay=$4 before seen i; shift 4
    before=$(checkpoints "$d"); seen=$before
    "$SOLVE" "${CASE[@]}" --out "$d" "$@" 2>>"$d.log" &
    local pid=$!
    for i in $(seq 1200); do
        # the union of what each look saw: the solver keeps only the newest few
        seen=$(printf '%s\n%s\n' "$seen" "$(checkpoints "$d")" | sort -u)
        [ "$(comm -13 <(echo "$before") <(echo "$seen") | grep -c .)" -ge "$n" ] && break
        kill -0 $pid 2>/dev/null || break
        sleep 0.05
    done
    sleep "$delay"
    kill -"$sig" $pid 2>/dev/null
    wait $pid
    echo $?
}

case $WHAT in
kill)
    reference
    d="$W/kill"; rm -rf "$d" "$d.log"
    RANDOM=${RESTART_SEED:-4242}
    kills=0
    # the longest delay: 0.4 s, or an eighth of the uninterrupted run's wall on a machine
    # where that is shorter (a fast machine finished the run before the third kill)
    dmax=$(awk '$1 == "wall" { w = $2 / 8; printf "%.3f", w < 0.4 ? w : 0.4 }' "$W/ref/timing.txt" 2>/dev/null)
    [ -n "$dmax" ] || dmax=0.4
    for round in 1 2 3 4 5; do
        # 0 to dmax s after 1 to 3 new checkpoints: anywhere in a step, a checkpoint, a snapshot
        ncp=$((1 + RANDOM % 3))
        delay=$(awk -v r=$RANDOM -v m="$dmax" 'BEGIN { printf "%.2f", m * r / 32767 }')
        args=(); [ $round -gt 1 ] && args=(--resume)
        st=$(run_and_signal "$d" KILL $ncp "$delay" "${args[@]}")
        echo "  round $round: SIGKILL $delay s after $ncp new checkpoints -> exit $st"
        [ "$st" = 137 ] && kills=$((kills + 1))
    done
    "$SOLVE" "${CASE[@]}" --out "$d" --resume 2>>"$d.log" || { echo "  final resume failed  FAIL"; exit 1; }
    resumes=$(grep -c "resuming from" "$d.log")
    echo "  $kills runs killed, $resumes resumed from a checkpoint"
    [ $kills -ge 3 ] || { echo "  fewer than 3 kills landed (machine too fast?)  FAIL"; exit 1; }
    same_as_reference "$d"
    ;;
term)
    reference
    d="$W/term"; rm -rf "$d" "$d.log"
    fail=0
    for round in 1 2 3; do
        args=(); [ $round -gt 1 ] && args=(--resume)
        st=$(run_and_signal "$d" TERM 2 0.1 "${args[@]}")
        echo "  round $round: SIGTERM 0.1 s after 2 new checkpoints -> exit $st (75: interrupted, resumable)"
        [ "$st" = 75 ] || fail=1
    done
    st=$(run_and_signal "$d" INT 1 0.05 --resume)
    echo "  SIGINT 0.05 s after a new checkpoint -> exit $st"
    [ "$st" = 75 ] || fail=1
    "$SOLVE" "${CASE[@]}" --out "$d" --max-wall 0.5 --resume 2>>"$d.log"; st=$?
    echo "  --max-wall 0.5 -> exit $st"
    [ "$st" = 75 ] || fail=1
    "$SOLVE" "${CASE[@]}" --out "$d" --resume 2>>"$d.log" || fail=1
    # resuming a finished run does nothing
    before=$(stat -c %Y "$d/final.h5")
    "$SOLVE" "${CASE[@]}" --out "$d" --resume 2>"$d.noop"; st=$?
    after=$(stat -c %Y "$d/final.h5")
    echo "  --resume of the finished run -> exit $st: $(cat "$d.noop")"
    [ "$st" = 0 ] && [ "$before" = "$after" ] && grep -q "nothing to do" "$d.noop" || fail=1
    same_as_reference "$d" || fail=1
    exit $fail
    ;;
damaged)
    reference
    fail=0
    for how in truncate bitflip; do
        d="$W/damaged_$how"; rm -rf "$d" "$d.log"
        "$SOLVE" "${CASE[@]}" --out "$d" --set time.end=0.2 2>>"$d.log"  # stops at 0.2 s with checkpoints
        newest=$(checkpoints "$d" | tail -n1)
        [ -n "$newest" ] || { echo "  the run to 0.2 s left no checkpoint  FAIL"; fail=1; continue; }
        rm -f "$d/final.h5"    # not finished: the resume must use a checkpoint
        if [ $how = truncate ]; then
            truncate -s $(( $(stat -c %s "$newest") / 2 )) "$newest"
            echo "  truncated $(basename "$newest") to half its size"
        else
            "$TESTBIN/h5_corrupt" "$newest" /particles/position | sed 's/^/  /'
        fi
        "$TESTBIN/check_checkpoint" "$newest" >/dev/null && { echo "  damaged checkpoint passes validation  FAIL"; fail=1; }
        "$SOLVE" "${CASE[@]}" --out "$d" --resume 2>"$d.resume"; st=$?
        printf 'dfsph-solve --resume, newest checkpoint %s\t%s\t%s\n' "$([ $how = truncate ] && echo truncated || echo "with a flipped bit")" \
            $st "$(grep -m1 'is damaged' "$d.resume" | sed "s|$W/||g")" >>"$W/catalogue.tsv"
        grep -q "is damaged" "$d.resume" && echo "  reported: $(grep -m1 'is damaged' "$d.resume" | cut -c1-150)" ||
            { echo "  damage not reported  FAIL"; fail=1; }
        same_as_reference "$d" || fail=1
    done
    # a finished run whose final.h5 is truncated (final.h5 is sealed, solver/io.h): not
    # taken as finished; the resume continues from the final checkpoint, which ends the
    # run at once and writes final.h5 again
    d="$W/damaged_final"; rm -rf "$d"; cp -r "$W/ref" "$d"
    truncate -s $(( $(stat -c %s "$d/final.h5") / 2 )) "$d/final.h5"
    echo "  truncated final.h5 of the finished run to half its size"
    "$SOLVE" "${CASE[@]}" --out "$d" --resume 2>"$d.resume"; st=$?
    printf 'dfsph-solve --resume of a finished run, final.h5 truncated\t%s\t%s\n' $st \
        "$(grep -m1 'final.h5' "$d.resume" | sed "s|$W/||g")" >>"$W/catalogue.tsv"
    if [ $st = 0 ] && grep -q "final.h5: no integrity trailer (truncated.*not taken as a finished run" "$d.resume" &&
        grep -q "resuming from" "$d.resume"; then
        echo "  exit 0, reported: $(grep -m1 'final.h5' "$d.resume" | sed "s|$W/||g" | cut -c1-150)"
    else
        echo "  exit $st: $(head -c 300 "$d.resume")  FAIL"; fail=1
    fi
    "$SOLVE" "${CASE[@]}" --out "$d" --resume 2>"$d.noop"
    grep -q "nothing to do" "$d.noop" && echo "  the rewritten final.h5 marks the run finished  ok" ||
        { echo "  the rewritten final.h5 is not taken as finished: $(cat "$d.noop")  FAIL"; fail=1; }
    same_as_reference "$d" || fail=1
    exit $fail
    ;;
config)
    d="$W/config"; rm -rf "$d"
    "$SOLVE" "${CASE[@]}" --out "$d" --max-wall 1 2>/dev/null
    out=$("$SOLVE" "${CASE[@]}" --out "$d" --resume --set gravity.theta_deg=30 2>&1); st=$?
    printf 'dfsph-solve --resume with another configuration\t%s\t%s\n' $st "$(head -n1 <<<"$out" | sed "s|$W/||g")" >>"$W/catalogue.tsv"
    echo "  resume with theta = 30 deg -> exit $st: $(echo "$out" | cut -c1-200)"
    [ $st -eq 2 ] && grep -q "theta_deg" <<<"$out" || { echo "  FAIL"; exit 1; }
    out=$("$SOLVE" "${CASE[@]}" --out "$d" --resume --force --set gravity.theta_deg=30 --until 0.05 2>&1); st=$?
    echo "  with --force -> exit $st"
    [ $st -eq 0 ] || { echo "  FAIL"; exit 1; }
    ;;
diskfull)
    reference
    fail=0
    d="$W/diskfull"; rm -rf "$d"
    out=$(DFSPH_FAULT=checkpoint:4 "$SOLVE" "${CASE[@]}" --out "$d" 2>&1); st=$?
    echo "  4th checkpoint write fails -> exit $st: $(echo "$out" | grep -m1 checkpoint | cut -c1-160)"
    [ $st -eq 1 ] || fail=1
    all_valid "$d" || fail=1
    ls "$d"/*.tmp >/dev/null 2>&1 && { echo "  temporary file left behind  FAIL"; fail=1; }
    out=$(DFSPH_FAULT=monitors:2 "$SOLVE" "${CASE[@]}" --out "$d" --resume 2>&1); st=$?
    echo "  monitors.h5 write fails -> exit $st: $(echo "$out" | grep -m1 monitors | cut -c1-160)"
    [ $st -eq 1 ] || fail=1
    "$SOLVE" "${CASE[@]}" --out "$d" --resume 2>/dev/null || fail=1
    same_as_reference "$d" || fail=1
    # a real full disk, where this machine lets us mount a small tmpfs
    m="$W/tmpfs"; mkdir -p "$m"
    if mount -t tmpfs -o size=400k tmpfs "$m" 2>/dev/null; then
        out=$("$SOLVE" "${CASE[@]}" --out "$m/run" --set output.interval=0 2>&1); st=$?
        echo "  400 kB tmpfs -> exit $st: $(echo "$out" | grep -m1 -i "cannot" | cut -c1-160)"
        [ $st -eq 1 ] || fail=1
        all_valid "$m/run" || fail=1
        umount "$m"
    else
        echo "  (no tmpfs mount on this machine: the full-disk case is covered by the injected failures only)"
    fi
    exit $fail
    ;;
*) echo "unknown restart test $WHAT"; exit 2 ;;
esac
