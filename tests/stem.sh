#!/usr/bin/env bash
# The shared approach flow (solver/stem.h): a run that starts from the stem another
# run published ends in the same bytes as the same run from t = 0.
#
#   stem.sh BIN WORKDIR
#
# The case: the flume at dx = 1 cm, the fast path (merged leapfrog, the viscous
# sub-step every other step, so that the owed viscous time crosses the stem), the
# box of configs/studies/test_program.cfg (x 1.60-1.65 m, y 0-1 m). The free flow
# publishes; I25-H2 and the closed dam (whose settle keys differ, and whose barrier
# covers the bed's ghosts) start from its stem, as dfsph-sweep starts them (a run
# directory holding case.cfg, --resume). Compared with the runs from t = 0:
# final.h5 /particles and monitors.h5 (h5diff, exact). Also: a branched run killed
# (SIGTERM) and resumed, a damaged stem (the run starts from t = 0 instead) and bad
# options (exit 2).
set -u
BIN=$1; W=$2
SOLVE="$BIN/dfsph-solve"
rm -rf "$W"; mkdir -p "$W"
BASE=(configs/flume.cfg --dx 0.01 --until 1.0 --set numerics.integrator="\"leapfrog_rkl2\""
      --set numerics.cfl=1.0 --set numerics.viscous_merge=true --set numerics.viscous_every=2
      --set output.interval=0.1 --threads 1)
STEM=(--stem-dir "$W/stems" --stem-box "1.6,1.65,0,1.0")
# shellcheck disable=SC2034 # H2 and H0 are read through declare -n
H2=(--set solids.barrier.y0=0.02)
# shellcheck disable=SC2034
H0=(--set solids.barrier.y0=0 --set monitors.stop_when_settled=true --set monitors.settle_ek=1.0e-5)
fail=0

same() { # DIR_A DIR_B WHAT
    if h5diff -q "$1/final.h5" "$2/final.h5" /particles /particles && h5diff -q "$1/monitors.h5" "$2/monitors.h5"; then
        echo "  $3: final.h5 /particles and monitors.h5 identical to the run from t = 0  ok"
    else
        echo "  $3: differs from the run from t = 0  FAIL"; fail=1
    fi
}

# as dfsph-sweep launches a case: its directory holds case.cfg, --resume
sweep_like() { # DIR ARGS...
    local d=$1; shift
    mkdir -p "$d" && echo "# the case" >"$d/case.cfg"
    "$SOLVE" "${BASE[@]}" --out "$d" --resume "$@" 2>"$d.log"
}

"$SOLVE" "${BASE[@]}" --set solids.barrier.enabled=false --out "$W/free" "${STEM[@]}" 2>"$W/free.log" ||
    { echo "  the free flow failed"; cat "$W/free.log"; exit 1; }
stem=$(ls -d "$W"/stems/*/ 2>/dev/null | head -n 1)
if [ -n "$stem" ] && [ -f "$stem/key.txt" ] && grep -q "the stem of this run is in" "$W/free.log"; then
    echo "  the free flow published its stem: $(grep -o 't = [0-9.]* s, step [0-9]*' "$W/free.log")  ok"
else
    echo "  the free flow published no stem  FAIL"; cat "$W/free.log"; exit 1
fi

for c in H2 H0; do
    declare -n set=$c
    "$SOLVE" "${BASE[@]}" "${set[@]}" --out "$W/$c.full" 2>"$W/$c.full.log" || { echo "  $c from t = 0 failed"; exit 1; }
    sweep_like "$W/$c" "${set[@]}" "${STEM[@]}" || { echo "  $c from the stem failed"; cat "$W/$c.log"; exit 1; }
    if grep -q "starting from the stem" "$W/$c.log" && [ -f "$W/$c/stem" ]; then
        echo "  $c: $(grep -o 'starting from the stem .*' "$W/$c.log" | sed "s|$W/||")  ok"
    else
        echo "  $c did not start from the stem  FAIL"; cat "$W/$c.log"; fail=1
    fi
    same "$W/$c.full" "$W/$c" "$c"
done
if [ ! -e "$W/H2/snap_000000.h5" ] && [ -e "$W/H2/snap_000009.h5" ]; then
    echo "  H2 from the stem: no snapshot before the stem, those after it written  ok"
else
    snaps=("$W"/H2/snap_*.h5)
    echo "  H2 from the stem: ${#snaps[@]} snapshots, snap_000000.h5 among them (none before the stem expected)  FAIL"; fail=1
fi

# killed (SIGTERM: checkpoint, exit 75) after its start from the stem, then resumed
sweep_like "$W/H2.term" "${H2[@]}" "${STEM[@]}" --max-wall 0.5
rc=$?
sweep_like "$W/H2.term" "${H2[@]}" "${STEM[@]}" || { echo "  the resumed run failed"; exit 1; }
if [ $rc -eq 75 ] && grep -q "resuming from" "$W/H2.term.log"; then
    same "$W/H2.full" "$W/H2.term" "H2 from the stem, stopped (exit $rc) and resumed"
else
    echo "  H2 from the stem: stop exit $rc (75 expected), then no resume  FAIL"; fail=1
fi

# a damaged stem (its key.txt not the run's): a warning, and the run from t = 0
cp -r "$W/stems" "$W/stems.bad"
printf 'x' >>"$(ls -d "$W"/stems.bad/*/ | head -n 1)/key.txt"
sweep_like "$W/H2.bad" "${H2[@]}" --stem-dir "$W/stems.bad" --stem-box 1.6,1.65,0,1.0 ||
    { echo "  H2 beside a damaged stem failed"; exit 1; }
if grep -q "starting from t = 0" "$W/H2.bad.log" && [ ! -f "$W/H2.bad/stem" ]; then
    echo "  a damaged stem: $(grep -o 'key.txt is not.*' "$W/H2.bad.log" | head -n 1)  ok"
    same "$W/H2.full" "$W/H2.bad" "H2 beside a damaged stem"
else
    echo "  a damaged stem was used  FAIL"; cat "$W/H2.bad.log"; fail=1
fi

# bad options: exit 2, nothing written
for bad in "--stem-dir $W/x" "--stem-box 1.6,1.65,0,1" "--stem-dir $W/x --stem-box 1.65,1.6,0,1" \
           "--stem-dir $W/x --stem-box 1.6,1.65,0"; do
    # shellcheck disable=SC2086 # the options are words
    "$SOLVE" "${BASE[@]}" --out "$W/bad" $bad 2>"$W/bad.log"
    rc=$?
    if [ $rc -eq 2 ] && [ ! -e "$W/bad" ]; then
        echo "  $bad: exit 2: $(head -n 1 "$W/bad.log" | sed "s|$W/||")  ok"
    else
        echo "  $bad: exit $rc (2 expected)  FAIL"; fail=1
    fi
done
exit $fail
