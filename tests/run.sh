#!/usr/bin/env bash
# tests/run.sh -- the test suite, run by `make test` (TESTS="name ..." picks some).
#
# Every test prints what it measured and its tolerance; the suite prints a summary
# and exits non-zero if any test failed. A test that exits 77 could not run here
# (say, no Slurm): it is shown as `skip`, with its reason above, and is neither a
# pass nor a failure. Run directories go to $TEST_OUT (default:
# a fresh temporary directory, removed when all tests pass).
set -u
cd "$(dirname "$0")/.."
BIN=${BIN:-bin}
TESTBIN=${TESTBIN:-build/tests}
KEEP=0
if [ -n "${TEST_OUT:-}" ]; then OUT=$TEST_OUT; KEEP=1; else OUT=$(mktemp -d /tmp/dfsph-test.XXXXXX); fi
mkdir -p "$OUT"
SOLVE="$BIN/dfsph-solve"
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
# several solvers run at once in some tests: OpenMP threads must not spin at barriers
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}
# sanitizer runs: fail on the first report
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# dfsph-sweep's widening (the last run of a sweep resumed with the idle cores) only in
# the test that asks for it (sweep_widen): runs slowed by sanitizers or valgrind would
# otherwise be widened in other tests and change the attempts they count
export DFSPH_SWEEP_WIDEN_MIN=${DFSPH_SWEEP_WIDEN_MIN:-1e9}

solve() { "$SOLVE" "$@" --quiet; }
# is_num VALUE: VALUE is a finite decimal number (a value parsed from a program's output:
# empty, text, nan or inf means the output changed, and awk would compare it as a string)
is_num() { [[ $1 =~ ^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$ ]]; }
# the --set options of an integrator name; leapfrog_merge: leapfrog_rkl2 with numerics.viscous_merge
integrator_opts() {
    if [ "$1" = leapfrog_merge ]; then echo "--set numerics.integrator=leapfrog_rkl2 --set numerics.viscous_merge=true"
    else echo "--set numerics.integrator=$1"; fi
}

# ---------------------------------------------------------------- the tests

t_kernel() { "$TESTBIN/test_kernel"; }
t_hb_slot() { "$TESTBIN/test_hb_slot"; }
# tests/outlet_head.c on a block at rest against the barrier (1 cm, t = 0, hydrostatic
# start): the mean pressure of the particles below the 2 cm outlet, at y = 0.5 and 1.5 cm
# under a 10 cm column, is rho0 g cos(theta) (0.1 - 0.01) = 925.8 Pa; no fluid downstream,
# so no gradient and no closed-form flow; the block beyond the barrier: the reverse
t_outlet_head() {
    local blk=(--dx 0.01 --until 0.001 --set output.interval=0.001 --set fluid.debris.y1=0.1)
    solve flume --out "$OUT/oh_up" "${blk[@]}" --set fluid.debris.x0=1.50 --set fluid.debris.x1=1.60 &&
        solve flume --out "$OUT/oh_down" "${blk[@]}" --set fluid.debris.x0=1.65 --set fluid.debris.x1=1.75 || return 1
    "$TESTBIN/outlet_head" "$OUT/oh_up/snap_000000.h5" "$OUT/oh_down/snap_000000.h5" | awk '
        BEGIN { pe = 1157 * 9.81 * cos(25 * atan2(1, 1) / 45) * 0.09 }
        /^#/ { next }
        { n++; pu[n] = $2; pd[n] = $3; G[n] = $4; q[n] = $8 }
        END {
            e1 = (pu[1] - pe) / pe; e2 = (pd[2] - pe) / pe
            printf "block upstream: p_up %.1f Pa (hydrostatic %.1f: %+.3f %%), G %g, q_slot %g\n", pu[1], pe, 100 * e1, G[1], q[1]
            printf "block downstream: p_down %.1f Pa (%+.3f %%), p_up %g, G %g\n", pd[2], 100 * e2, pu[2], G[2]
            ok = n == 2 && e1 * e1 < 2.5e-5 && e2 * e2 < 2.5e-5 && G[1] == 0 && q[1] == 0 && pd[1] == 0 && pu[2] == 0 && G[2] == 0
            printf "tolerance 0.5 %%: %s\n", ok ? "ok" : "FAIL"; exit !ok }'
}
t_neighbour() { "$TESTBIN/test_neighbour"; }
t_input_errors() { tests/input_errors.sh "$BIN" "$OUT/input_errors"; }
# the command line of the three programs: --opt VALUE and --opt=VALUE, unknown options,
# --version, no arguments; dfsph-solve on a missing scene and on a study (tests/cli.sh)
t_cli() { tests/cli.sh "$BIN" "$OUT/cli"; }

t_hydrostatic() {
    solve configs/hydrostatic.cfg --out "$OUT/hydrostatic" && "$TESTBIN/check_hydrostatic" "$OUT/hydrostatic/final.h5"
}

t_poiseuille_newtonian() {
    # the reference integrator (RK4 on every term) and the split one
    solve configs/poiseuille_newtonian.cfg --out "$OUT/pn_rk4" &&
        "$TESTBIN/check_poiseuille" "$OUT/pn_rk4/final.h5" 0.02 &&
        solve configs/poiseuille_newtonian.cfg --out "$OUT/pn_rkl2" --set numerics.integrator=rk4_rkl2 &&
        "$TESTBIN/check_poiseuille" "$OUT/pn_rkl2/final.h5" 0.02
}

t_wall_slip() {
    # solids[].slip, a wall condition per solid (boundary.h): the Newtonian channel with
    # its upper plate free-slip and half its depth is one half of the full channel, the
    # same closed form with 2 d (check_poiseuille); and every solid free-slip one by one
    # is numerics.boundary = ghost_freeslip, to the bit (a short flume)
    local half=(--set fluid.channel.y1=0.02 --set solids.upper_plate.y0=0.02 --set solids.upper_plate.y1=0.03
                --set domain.y1=0.03 --set 'solids.upper_plate.slip="free_slip"' --set numerics.integrator=rk4_rkl2)
    solve configs/poiseuille_newtonian.cfg --out "$OUT/slip_half" "${half[@]}" &&
        "$TESTBIN/check_poiseuille" "$OUT/slip_half/final.h5" 0.02 || return 1
    solve configs/flume.cfg --out "$OUT/slip_global" --dx 0.02 --until 0.3 --threads 1 \
        --set 'numerics.boundary="ghost_freeslip"' 2>/dev/null || return 1
    solve configs/flume.cfg --out "$OUT/slip_each" --dx 0.02 --until 0.3 --threads 1 \
        --set 'solids.bed.slip="free_slip"' --set 'solids.back_wall.slip="free_slip"' \
        --set 'solids.barrier.slip="free_slip"' 2>/dev/null || return 1
    if h5diff -q "$OUT/slip_global/final.h5" "$OUT/slip_each/final.h5" /particles /particles; then
        echo "  every solid free_slip = numerics.boundary ghost_freeslip: the same bits  ok"
    else
        echo "  every solid free_slip differs from numerics.boundary ghost_freeslip  FAIL"
        return 1
    fi
}

t_leapfrog() {
    # the leapfrog split integrator (one evaluation per step) at cfl 1.25, a quarter above
    # the constant the project uses with it (at cfl 2 the tank's pressure is far out of
    # tolerance: docs/validation.md, "leapfrog"): the tank at rest, the Newtonian
    # Poiseuille flow, and the water dam break against Martin & Moyce with
    # t_dambreak_water's tolerances (the one of the three where the density follows a
    # velocity divergence: leaving it out of the drift, or taking it before the kick,
    # blows the run up)
    solve configs/dambreak_water.cfg --out "$OUT/lf_dambreak" --until 0.25 --set numerics.integrator=leapfrog_rkl2 \
        --set numerics.cfl=1.25 || return 1
    "$TESTBIN/check_dambreak" "$OUT/lf_dambreak" tests/data 0.25 0.10 >"$OUT/lf_dambreak.txt"
    local rc=$?
    tail -n 3 "$OUT/lf_dambreak.txt"
    [ $rc -eq 0 ] &&
        solve configs/hydrostatic.cfg --out "$OUT/lf_hydrostatic" --set numerics.integrator=leapfrog_rkl2 \
        --set numerics.cfl=1.25 && "$TESTBIN/check_hydrostatic" "$OUT/lf_hydrostatic/final.h5" &&
        solve configs/poiseuille_newtonian.cfg --out "$OUT/lf_poiseuille" --set numerics.integrator=leapfrog_rkl2 &&
        "$TESTBIN/check_poiseuille" "$OUT/lf_poiseuille/final.h5" 0.02
}

t_viscous_startup() {
    # the start-up of the Newtonian Poiseuille flow from rest, at t = 0.08 s (half the
    # e-folding time of its slowest mode; u_max 37 % of the steady one), against the sine
    # series (check_poiseuille --transient): the time integration of the viscous term,
    # which the steady profile cannot test. The acoustic step is 18x the explicit viscous
    # limit here. The tolerances: RK4's is its spatial error with room; the split
    # integrators' is wider, their error falling with cfl towards RK4's; with
    # numerics.viscous_merge wider again (one RKL2 sub-step over dt damps the stiff
    # modes of the wall layers less than two over dt/2), tighter with viscous_sts = rkl1
    # (the Legendre polynomial damps them more than RKL2's); dropping the owed
    # half-step (the first half over dt/2 only) fails far outside every one. With
    # numerics.viscous_every = 2 the splitting's macro-step is two steps: at cfl 0.5 it
    # is cfl 1's step, and the error is the merge's at cfl 1 with room (0.039 against
    # 0.031; at cfl 1 it is 0.082, the step here being 1/9 of the time tested). The
    # measured errors: docs/validation.md, "viscous_startup".
    local rc=0 integ merge tol sts every cfl
    for v in "rk4 false 0.005 rkl2" "rk4_rkl2 false 0.02 rkl2" "leapfrog_rkl2 false 0.02 rkl2" \
             "leapfrog_rkl2 true 0.04 rkl2" "leapfrog_rkl2 false 0.02 rkl1" "leapfrog_rkl2 true 0.025 rkl1" \
             "leapfrog_rkl2 true 0.045 rkl2 2 0.5"; do
        set -- $v; integ=$1; merge=$2; tol=$3; sts=$4; every=${5:-1}; cfl=${6:-1.0}
        local d="$OUT/startup_${integ}_${merge}_${sts}_${every}_$cfl"
        solve configs/poiseuille_newtonian.cfg --out "$d" --until 0.08 --set numerics.integrator=$integ \
            --set numerics.viscous_merge=$merge --set numerics.viscous_sts=$sts \
            --set numerics.viscous_every=$every --set numerics.cfl=$cfl || return 1
        echo "  $integ, viscous_merge $merge, viscous_sts $sts$([ "$every" = 1 ] || echo ", viscous_every $every, cfl $cfl"):"
        local out st
        out=$("$TESTBIN/check_poiseuille" "$d/final.h5" $tol --transient); st=$?
        echo "$out" | grep "L2 error"
        [ $st -eq 0 ] || rc=1
    done
    return $rc
}

t_poiseuille_bingham() {
    solve configs/poiseuille_bingham.cfg --out "$OUT/pbingham" && "$TESTBIN/check_poiseuille" "$OUT/pbingham/final.h5" 0.02
}

t_poiseuille_hb() {
    solve configs/poiseuille_hb.cfg --out "$OUT/phb" && "$TESTBIN/check_poiseuille" "$OUT/phb/final.h5" 0.02
}

t_dambreak_water() {
    # Front: the converged solution runs ahead of the experiment for 1 <= T <= 3 (the
    # experiment's gate delays the release; the figures: docs/validation.md,
    # "dambreak_water"): the front is held to 25 %, the residual column to 10 %.
    solve configs/dambreak_water.cfg --out "$OUT/dambreak_water" --until 0.25 &&
        "$TESTBIN/check_dambreak" "$OUT/dambreak_water" tests/data 0.25 0.10 &&
        # the series of the validation study (scripts/validate_dambreak.sh): one line per
        # snapshot, the connected front never ahead of the farthest particle
        "$TESTBIN/check_dambreak" --series "$OUT/dambreak_water" |
        awk -v n="$(ls "$OUT"/dambreak_water/snap_*.h5 | wc -l)" '
            /^#/ { next } { rows++; if ($4 > $2 + 1e-12 || $5 < 0) bad++; last = $2 }
            END { printf "  check_dambreak --series: %d rows for %d snapshots, front at the end %.4f m, %d bad rows\n",
                         rows, n, last, bad
                  exit !(rows == n && bad == 0 && last > 0.1) }'
}

t_surface_shift() {
    # the surge of the water dam break (a/20, t = 0.3 s, the stability map's scene) is a
    # sheet a few particles thick, all of them on the free surface: with the shifting of
    # model.md (zero there) several per cent of its particles end with a neighbour
    # closer than 0.5 dx (printed, not checked); with numerics.surface_shift = tangential
    # (the default) the tangential part of the shift is kept there too, and the sheet
    # stays free of clumps (held to 1 %). The figures: docs/validation.md, "surface_shift".
    local m line rc=0 cf
    for m in zero tangential; do
        solve configs/dambreak_water.cfg --out "$OUT/surface_shift_$m" --dx 0.0028575 --until 0.3 \
            --set output.interval=0 --set numerics.surface_shift=$m || return 1
        line=$("$TESTBIN/run_quality" "$OUT/surface_shift_$m/final.h5") || return 1
        cf=$(echo "$line" | awk '{ for (i = 1; i < NF; i++) if ($i == "clumped") print $(i + 1) }')
        echo "  surface_shift = $m: clumped fraction $cf ($line)"
        if ! is_num "$cf"; then echo "  no clumped fraction in run_quality's line  FAIL"; rc=1
        elif [ "$m" = tangential ] && ! awk -v c="$cf" 'BEGIN { exit !(c < 0.01) }'; then echo "  above 0.01  FAIL"; rc=1; fi
    done
    return $rc
}

t_threads() {
    # a short flume run gives the same bytes with 1 and 2 threads, for each integrator
    local rc=0
    for integ in rk4 rk4_rkl2 leapfrog_rkl2 leapfrog_merge; do
        local opt; read -ra opt <<<"$(integrator_opts $integ)"
        for th in 1 2; do
            solve configs/flume.cfg --out "$OUT/threads_${integ}_$th" --dx 0.01 --until 0.25 --threads $th \
                "${opt[@]}" --set output.interval=0 || return 1
        done
        if h5diff -q "$OUT/threads_${integ}_1/final.h5" "$OUT/threads_${integ}_2/final.h5" /particles /particles; then
            echo "  $integ: final.h5 /particles identical for 1 and 2 threads  ok"
        else
            echo "  $integ: final.h5 /particles differ between 1 and 2 threads  FAIL"
            rc=1
        fi
    done
    return $rc
}

t_wait_policy() {
    # dfsph-solve waits passively unless the user chose (solver/main.c re-executes itself
    # with OMP_WAIT_POLICY=PASSIVE before libgomp's constructor reads it): libgomp's own
    # report of the spin count of the image that runs (OMP_DISPLAY_ENV=verbose prints one
    # per loaded image; the last is the one that runs): 0 with nothing set, the user's
    # with OMP_WAIT_POLICY or GOMP_SPINCOUNT set. And the re-executed solver is still the
    # process its parent started: bad input exits 2, SIGTERM to the parent's pid
    # checkpoints and exits 75. (This file exports OMP_WAIT_POLICY: each case unsets it.)
    local rc=0 v got st d="$OUT/wait_policy" pid i
    for v in "none 0" "OMP_WAIT_POLICY=active 30000000000" "OMP_WAIT_POLICY=passive 0" "GOMP_SPINCOUNT=1000 1000"; do
        set -- $v
        got=$(env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT OMP_DISPLAY_ENV=verbose $([ "$1" = none ] || echo "$1") \
            "$SOLVE" --version 2>&1 >/dev/null | sed -n "s/^ *GOMP_SPINCOUNT = '\([0-9]*\)'.*/\1/p" | tail -n 1)
        if [ "$got" = "$2" ]; then echo "  $1 set: spin count $got  ok"
        else echo "  $1 set: spin count ${got:-not reported}, expected $2  FAIL"; rc=1; fi
    done
    env -u OMP_WAIT_POLICY "$SOLVE" --no-such-option 2>/dev/null; st=$?
    echo "  bad option, re-executed: exit $st (expected 2)"
    [ $st -eq 2 ] || rc=1
    env -u OMP_WAIT_POLICY "$SOLVE" configs/flume.cfg --out "$d" --dx 0.02 --until 5 --quiet \
        --set checkpoint.interval=0.01 --set output.interval=0 2>"$d.log" &
    pid=$!
    for i in $(seq 600); do
        ls "$d"/checkpoint_*.h5 >/dev/null 2>&1 && break
        kill -0 $pid 2>/dev/null || break
        sleep 0.05
    done
    kill -TERM $pid 2>/dev/null
    wait $pid; st=$?
    echo "  SIGTERM to the pid its parent started, after a checkpoint: exit $st (expected 75)"
    [ $st -eq 75 ] || { rc=1; cat "$d.log"; }
    return $rc
}

# the values of dataset DSET of FILE, comma-separated (rows START.. COUNT of them if given)
h5vals() { h5dump -y -w 0 -A 0 -d "$2" ${3:+-s "$3" -c "$4"} "$1" | awk 'f { gsub(/ /, ""); print; exit } /DATA \{/ { f = 1 }'; }

# snapshots.xmf of a run directory: its grid "fluid" has, for every snapshot, as many
# particles as the snapshot's n_fluid, read from the snapshot's /fluid views, and those
# are its fluid rows: /particles/kind is 1 at row n_ghost - 1 and 0 from n_ghost on,
# /fluid/kind all 0, /fluid/id the ids of /particles rows n_ghost..; its grid
# "all_particles" has n_fluid + n_ghost from /particles
check_xmf_fluid() {
    local d=$1 rc=0 nsnap=0 grid snap ne src nf ng f kinds want
    while read -r grid snap ne src; do
        f=$d/$snap.h5
        nf=$(h5dump -a n_fluid "$f" | sed -n 's/^ *(0): //p')
        ng=$(h5dump -a n_ghost "$f" | sed -n 's/^ *(0): //p')
        if [ "$grid" = fluid ]; then
            nsnap=$((nsnap + 1))
            want=$(printf '1'; printf ',0%.0s' $(seq "$nf"))
            kinds=$(h5vals "$f" /particles/kind $((ng - 1)) $((nf + 1)))
            if [ "$ne" != "$nf" ] || [ "$src" != "$snap.h5:/fluid/position" ] || [ "$kinds" != "$want" ] ||
                [ "$(h5vals "$f" /fluid/kind)" != "${want#1,}" ] ||
                [ "$(h5vals "$f" /fluid/id)" != "$(h5vals "$f" /particles/id "$ng" "$nf")" ]; then
                echo "  snapshots.xmf grid fluid, $snap: $ne particles from $src; the file: n_fluid $nf, n_ghost $ng;" \
                     "/particles/kind from row $((ng - 1)), /fluid/kind or /fluid/id not those of the fluid rows  FAIL"
                rc=1
            fi
        elif [ "$ne" != $((nf + ng)) ] || [ "$src" != "$snap.h5:/particles/position" ]; then
            echo "  snapshots.xmf grid all_particles, $snap: $ne particles from $src, the file $nf + $ng  FAIL"; rc=1
        fi
    done < <(awk '/<Grid Name="(fluid|all_particles)"/ { split($0, q, "\""); grid = q[2] }
                  /<Grid Name="snap_/ { split($0, q, "\""); snap = q[2] }
                  /NumberOfElements=/ { match($0, /NumberOfElements="[0-9]+"/); ne = substr($0, RSTART + 18, RLENGTH - 19) }
                  /<Geometry/ { geo = 1 } /<\/Geometry>/ { geo = 0 }
                  geo && /Format="HDF"/ { src = $0; sub(/.*Format="HDF">/, "", src); sub(/<.*/, "", src); print grid, snap, ne, src }' \
             "$d/snapshots.xmf")
    [ $nsnap -gt 0 ] || { echo "  snapshots.xmf names no grid fluid with snapshots  FAIL"; rc=1; }
    [ $rc -eq 0 ] && echo "  snapshots.xmf: grid fluid, $nsnap snapshots, each with the snapshot's n_fluid particles" \
        "(its /fluid views: rows $ng.. of $((nf + ng)), all kind 0, their ids)  ok"
    return $rc
}

# final.h5's /monitors_summary: each maximum has the unit of its series in monitors.h5,
# each time of a maximum "s", and every attribute its unit beside it (<name>_units)
check_summary_units() {
    local d=$1 rc=0 attrs series s a want got n=0
    attrs=$(h5dump -A -g /monitors_summary "$d/final.h5" |
        awk '/ATTRIBUTE "/ { split($0, q, "\""); name = q[2] } /^ *\(0\): / { v = $0; sub(/^ *\(0\): /, "", v); gsub(/"/, "", v); print name, v }')
    series=$(h5ls -r "$d/monitors.h5" | awk '$2 == "Dataset" && $1 != "/time" { print $1 }')
    for s in $series; do
        a=${s#/}; a=${a//\//_}
        want=$(h5dump -a "$s/units" "$d/monitors.h5" | sed -n 's/^ *(0): "\(.*\)"/\1/p')
        for pair in "${a}_max=$want" "${a}_t_max=s"; do
            n=$((n + 1))
            got=$(awk -v k="${pair%%=*}_units" '$1 == k { $1 = ""; sub(/^ /, ""); print }' <<<"$attrs")
            [ "$got" = "${pair#*=}" ] || { echo "  /monitors_summary ${pair%%=*}: unit '$got', expected '${pair#*=}'  FAIL"; rc=1; }
        done
    done
    local bare
    bare=$(awk '$1 !~ /_units$/ { print $1 }' <<<"$attrs" | while read -r a; do
        awk -v k="${a}_units" '$1 == k { f = 1 } END { exit !f }' <<<"$attrs" || echo "$a"; done)
    [ -z "$bare" ] || { echo "  /monitors_summary attributes without a unit: $bare  FAIL"; rc=1; }
    [ $n -gt 0 ] || { echo "  no monitor series in $d/monitors.h5  FAIL"; rc=1; }
    [ $rc -eq 0 ] && echo "  final.h5 /monitors_summary: $n maxima and times of $(wc -w <<<"$series") series, each with" \
        "its series' unit ($(awk '$1 == "I_h_max_units" || $1 == "II_Q_max_units" { printf "%s %s; ", $1, $2 }' <<<"$attrs")...), samples too  ok"
    return $rc
}

t_outputs_inert() {
    # writing a snapshot recomputes derived fields for the file; whatever an integrator
    # carries from step to step must survive it: a run with snapshots every 0.05 s ends
    # in the same bytes as one without (before the shifting velocities were kept,
    # leapfrog_rkl2's differed), for each integrator
    local rc=0
    # (leapfrog_merge: leapfrog_rkl2 with numerics.viscous_merge, whose snapshots apply the
    # owed viscous sub-step to the velocities they write and take it back)
    for integ in rk4 rk4_rkl2 leapfrog_rkl2 leapfrog_merge; do
        local opt; read -ra opt <<<"$(integrator_opts $integ)"
        for oi in 0 0.05; do
            solve configs/flume.cfg --out "$OUT/inert_${integ}_$oi" --dx 0.01 --until 0.25 --threads 1 \
                "${opt[@]}" --set output.interval=$oi || return 1
        done
        if h5diff -q "$OUT/inert_${integ}_0/final.h5" "$OUT/inert_${integ}_0.05/final.h5" /particles /particles; then
            echo "  $integ: final.h5 /particles identical with and without snapshots  ok"
        else
            echo "  $integ: final.h5 /particles differ with snapshots every 0.05 s  FAIL"
            rc=1
        fi
    done
    # and what the files of a run say about themselves (docs/files.md)
    check_xmf_fluid "$OUT/inert_rk4_0.05" || rc=1
    check_summary_units "$OUT/inert_rk4_0.05" || rc=1
    return $rc
}

t_clamp_partial() {
    # after a wall clamp only what involves a moved particle is recomputed: the rows of
    # the pair cache that hold one (sim.h) and the ghosts whose MLS candidates include
    # one (boundary.h). A flume run with clamps gives the same bytes as one that
    # recomputes everything after each clamp (DFSPH_PARTIAL=off), for the two
    # integrators whose velocity divergence, viscous matrix build or ghost update
    # follows a clamp
    local rc=0
    for integ in leapfrog_merge rk4_rkl2; do
        local opt; read -ra opt <<<"$(integrator_opts $integ)"
        solve configs/flume.cfg --out "$OUT/partial_${integ}" --dx 0.01 --until 0.3 "${opt[@]}" \
            --set output.interval=0 || return 1
        DFSPH_PARTIAL=off solve configs/flume.cfg --out "$OUT/partial_${integ}_off" --dx 0.01 --until 0.3 \
            "${opt[@]}" --set output.interval=0 || return 1
        local t="$OUT/partial_${integ}/timing.txt" clamps rows grows
        clamps=$(awk '$1 == "wall_clamps" { print $2 }' "$t")
        rows=$(awk '$1 == "pair_rows_refreshed" { print $2 }' "$t")
        grows=$(awk '$1 == "ghost_rows_refreshed" { print $2 }' "$t")
        local what="$clamps clamps, $rows pair rows and $grows ghost rows recomputed"
        if ! [[ $rows =~ ^[0-9]+$ && $grows =~ ^[0-9]+$ ]]; then
            echo "  $integ: pair_rows_refreshed or ghost_rows_refreshed in timing.txt not a count: $what  FAIL"
            rc=1
        elif [ "$rows" -le 0 ] || [ "$grows" -le 0 ]; then
            echo "  $integ: $what: a partial update never ran, the test checks nothing  FAIL"
            rc=1
        elif h5diff -q "$OUT/partial_${integ}/final.h5" "$OUT/partial_${integ}_off/final.h5" /particles /particles; then
            echo "  $integ: $what: final.h5 /particles identical to recomputing everything  ok"
        else
            echo "  $integ: $what: final.h5 /particles differ from recomputing everything  FAIL"
            rc=1
        fi
    done
    return $rc
}

t_blowup() {
    # an unstable time step (cfl 4 with RK4) is caught: exit 3, a diagnosis, no hang
    local rc
    timeout 120 "$SOLVE" configs/dambreak_water.cfg --out "$OUT/blowup" --quiet --dx 0.0028575 --until 0.2 \
        --set numerics.cfl=4 --set numerics.c_force=10 2>"$OUT/blowup.err"
    rc=$?
    echo "  exit status $rc (expected 3); diagnosis: $(cat "$OUT/blowup/blowup.txt" 2>/dev/null)"
    [ $rc -eq 3 ] && grep -q "at t = " "$OUT/blowup/blowup.txt" && [ ! -e "$OUT/blowup/final.h5" ]
}

t_wall_clamp() {
    # a thin sheet (2 rows) thrown at the floor of the tank at 2 m/s: without the clamp
    # particle records of several snapshots are inside a wall (docs/validation.md,
    # "wall_clamp"); with it none, in any snapshot
    solve configs/hydrostatic.cfg --out "$OUT/wall_clamp" --until 0.15 --set output.interval=0.01 \
        --set fluid.liquid.y0=0.05 --set fluid.liquid.y1=0.07 --set fluid.liquid.v0=-2 --set material.mu=0.01 &&
        echo "  $(grep wall_clamps "$OUT/wall_clamp/timing.txt") (particles put back)" &&
        "$TESTBIN/check_walls" "$OUT"/wall_clamp/snap_*.h5 "$OUT/wall_clamp/final.h5"
}

# restart equivalence and damaged / refused / failing checkpoints (tests/restart.sh)
t_restart_kill() { tests/restart.sh "$BIN" "$TESTBIN" "$OUT/restart" kill; }
# the same with the leapfrog integrator, whose rates are carried from step to step
t_restart_leapfrog() { RESTART_INTEGRATOR=leapfrog_rkl2 tests/restart.sh "$BIN" "$TESTBIN" "$OUT/restart_lf" kill; }
# and with numerics.viscous_merge, whose checkpoints hold velocities that still owe a viscous sub-step
t_restart_merge() {
    RESTART_INTEGRATOR=leapfrog_rkl2 RESTART_SET="--set numerics.viscous_merge=true" \
        tests/restart.sh "$BIN" "$TESTBIN" "$OUT/restart_merge" kill || return 1
    # and deterministically the case that crashed once (the work arrays of the owed
    # sub-step did not exist before the first step): a resume from a checkpoint written
    # at t = 0.1 s, where a snapshot is due before the resumed run takes a step
    local d="$OUT/restart_merge/snapfirst" ck
    solve configs/flume.cfg --out "$d" --dx 0.01 --until 0.12 --set numerics.integrator=leapfrog_rkl2 \
        --set numerics.viscous_merge=true --set checkpoint.interval=0.05 --set checkpoint.keep=10 \
        --set output.interval=0.1 || return 1
    cp -r "$d" "$d.resumed"
    ck=$(ls "$d.resumed"/checkpoint_*.h5 | sort | tail -n 1)
    rm -f "$ck" "$d.resumed/final.h5" "$d.resumed"/snap_000001.h5
    "$SOLVE" configs/flume.cfg --out "$d.resumed" --dx 0.01 --until 0.12 --set numerics.integrator=leapfrog_rkl2 \
        --set numerics.viscous_merge=true --set checkpoint.interval=0.05 --set checkpoint.keep=10 \
        --set output.interval=0.1 --quiet --resume || { echo "  resume from the t = 0.1 s checkpoint failed  FAIL"; return 1; }
    if h5diff -q "$d/final.h5" "$d.resumed/final.h5" /particles /particles &&
        h5diff -q "$d/snap_000001.h5" "$d.resumed/snap_000001.h5" /particles /particles; then
        echo "  resumed at t = 0.1 s with a snapshot due first: snapshot and final.h5 the same bytes  ok"
    else
        echo "  resumed at t = 0.1 s: snapshot or final.h5 differ  FAIL"; return 1
    fi
}
# and with numerics.viscous_every = 3: checkpoints fall inside a cycle of three steps,
# with one to three steps' viscous time owed
t_restart_every() {
    RESTART_INTEGRATOR=leapfrog_rkl2 RESTART_SET="--set numerics.viscous_merge=true --set numerics.viscous_every=3" \
        tests/restart.sh "$BIN" "$TESTBIN" "$OUT/restart_every" kill
}
t_restart_term() { tests/restart.sh "$BIN" "$TESTBIN" "$OUT/restart" term; }
# the shared approach flow (solver/stem.h): runs started from another run's stem end in
# the bytes of the runs from t = 0 (tests/stem.sh)
t_stem() { tests/stem.sh "$BIN" "$OUT/stem"; }
t_restart_damaged() { tests/restart.sh "$BIN" "$TESTBIN" "$OUT/restart" damaged; }
t_restart_config() { tests/restart.sh "$BIN" "$TESTBIN" "$OUT/restart" config; }
t_restart_diskfull() { tests/restart.sh "$BIN" "$TESTBIN" "$OUT/restart" diskfull; }
# every write of the solver's files, the sweep's and dfsph-post's database failing in turn
# (an LD_PRELOAD shim, tests/faultshim.c): a clear exit, valid checkpoints, an intact
# database, and a rerun with the undisturbed results (tests/faults.sh)
t_faults() { tests/faults.sh "$BIN" "$TESTBIN" "$OUT/faults"; }

# the batch driver dfsph-sweep on the tiny study configs/studies/test_tiny.cfg (tests/sweep.sh)
# every SQL statement in pipeline/ is constant text; values are bound (tests/sql_audit.sh)
t_sql_audit() { tests/sql_audit.sh; }
t_gci() { tests/gci.sh; }
# golden_check (scripts/validation_lib.sh), the validation targets' comparison with
# tests/golden/validate_NAME.ref, on synthetic headline files (tests/golden_check.sh)
t_golden_check() { tests/golden_check.sh; }
t_sweep_input() { tests/sweep.sh "$BIN" "$OUT/sweep" input; }
t_sweep_kill() { tests/sweep.sh "$BIN" "$OUT/sweep" kill; }
t_sweep_term() { tests/sweep.sh "$BIN" "$OUT/sweep" term; }
t_sweep_concurrent() { tests/sweep.sh "$BIN" "$OUT/sweep" concurrent; }
t_sweep_failed() { tests/sweep.sh "$BIN" "$OUT/sweep" failed; }
t_sweep_stale() { tests/sweep.sh "$BIN" "$OUT/sweep" stale; }
t_sweep_import() { tests/sweep.sh "$BIN" "$OUT/sweep" import; }
t_sweep_stem() { tests/sweep.sh "$BIN" "$OUT/sweep" stem; }
t_sweep_widen() { tests/sweep.sh "$BIN" "$OUT/sweep" widen; }
# the Slurm launcher against a real single-node Slurm started for the test (skips, exit 77, if it cannot start)
t_slurm() { tests/sweep.sh "$BIN" "$OUT/sweep" slurm; }

# the fuzz targets' committed inputs (tests/fuzz/TARGET/corpus and regressions/), replayed
# through the same entry points without libFuzzer (docs/hardening.md); `make fuzz` fuzzes
t_fuzz_replay() {
    local t rc=0 out
    for t in config checkpoint monitors; do
        # leaks inside HDF5 and libconfig on damaged input are theirs (tests/fuzz/lsan.supp);
        # an allocation too large for ASan returns NULL, as malloc does without it
        out=$(LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0 \
            ASAN_OPTIONS="$ASAN_OPTIONS:allocator_may_return_null=1" \
            "$TESTBIN/fuzz_replay_$t" tests/fuzz/$t/corpus $(ls -d tests/fuzz/$t/regressions 2>/dev/null) \
            2>"$OUT/fuzz_replay_$t.log") || { rc=1; echo "  $t: FAIL (log: $OUT/fuzz_replay_$t.log)"; tail -n 20 "$OUT/fuzz_replay_$t.log"; }
        echo "  $t: ${out:-no summary}"
    done
    return $rc
}

# dfsph-post: the metrics on synthetic series, bad input, a tiny real study (tests/post_study.sh)
t_metrics() { "$TESTBIN/test_metrics"; }
t_post_errors() { tests/post_study.sh "$BIN" "$OUT/post" errors "$TESTBIN"; }
t_post_study() { tests/post_study.sh "$BIN" "$OUT/post" study "$TESTBIN"; }
# dfsph-post RUN_DIR: one run's report (post_run.c) from a short flume run with 5 snapshots
t_post_run() {
    local d="$OUT/post_run" r="$OUT/post_run/report" rc=0 nsnap size fr
    solve configs/flume.cfg --out "$d" --dx 0.02 --until 0.4 --set output.interval=0.1 --threads 1 || return 1
    "$BIN/dfsph-post" "$d" --quiet || return 1
    nsnap=$(ls "$d"/snap_*.h5 | wc -l)
    # the monitor figure at the size its script asks for; one frame per snapshot in each
    # frame, all of one size, and each animation of that size with one image per frame
    # images FILE... [check_images options first]: checks them, prints the first line and the summary
    images() { "$TESTBIN/check_images" "$@" >"$d/images.txt"; local st=$?; head -n 1 "$d/images.txt"; tail -n 1 "$d/images.txt"; return $st; }
    images --size 1100x980 "$r/run_monitors.png" || rc=1
    for fr in flume lab; do
        size=$("$TESTBIN/check_images" "$r/frames/${fr}_0000.png" | awk '$2 == "png" { sub(",", "", $5); print $3 "x" $5 }')
        [ "${size%x*}" = 900 ] || { echo "  $fr frame $size, not 900 pixels wide  FAIL"; rc=1; }
        local nfr; nfr=$(ls "$r"/frames/${fr}_*.png | wc -l)
        echo "  $fr frame: $nfr frames for $nsnap snapshots, $size"
        [ "$nfr" -eq "$nsnap" ] || rc=1
        images --size "$size" --frames 1 "$r"/frames/${fr}_*.png || rc=1
        images --size "$size" --frames "$nsnap" "$r/animation_$fr.gif" || rc=1
    done
    # the lab frame shows the slope: the bed's ghost particles (flume frame 0 < x < 1.6 m,
    # y < 0) descend at -tan(25 deg) = -0.4663 in (X, Z) (the sign of the rotation)
    awk '/^#/ || NF < 5 { next } $1 > 0 && $1 < 1.6 && $2 < 0 && $2 > -0.05 { n++; sx += $3; sz += $4; sxx += $3 * $3; sxz += $3 * $4 }
         END { b = (n * sxz - sx * sz) / (n * sxx - sx * sx); e = b + 0.46631
               printf "  lab frame: the bed descends at %.4f (-tan 25 deg = -0.4663; error %.1e, tolerance 1e-3) from %d particles  %s\n", b, e, n, (e < 1e-3 && e > -1e-3 && n > 50) ? "ok" : "FAIL"
               exit !(e < 1e-3 && e > -1e-3 && n > 50) }' "$r/data/frames.dat" || rc=1
    # colour by viscosity (log scale), two frames; bad input: a folder that is no run, a colour
    "$BIN/dfsph-post" "$d" --quiet --colour viscosity --frames 2 --reports "$d/report_visc" &&
        images --frames 2 "$d/report_visc/animation_lab.gif" || rc=1
    local st
    "$BIN/dfsph-post" "$OUT" --quiet 2>"$d/err.txt"; st=$?
    echo "  a folder without config.resolved.cfg: exit $st: $(head -c 160 "$d/err.txt")"
    [ $st -eq 2 ] && [ ! -e "$OUT/report" ] || rc=1
    "$BIN/dfsph-post" "$d" --quiet --colour density 2>/dev/null; st=$?
    echo "  --colour density: exit $st (2 expected)"
    [ $st -eq 2 ] || rc=1
    return $rc
}
# tests/work_share.c (make work-share, docs/performance.md): a Herschel-Bulkley liquid at
# rest in the tank is all quiet; the Bingham channel's plug is unyielded but moves at
# ~30 mm/s, far above u_c = c gamma_dot_c h, so nothing there is still, not even at c = 5.
# The outlet's zone: a 10 x 10 lattice at 1 cm on x 1.50-1.60, y 0-0.10 against the 2 cm
# outlet (centre 1.625, 0.01) has 9 points within 5 cm (counted by hand: 5 in the column
# 3 cm from the centre, 4 in the one 4 cm from it) and all 100 within 20 cm; no barrier, no zone
t_work_share() {
    local hb=(--set 'material.rheology="herschel_bulkley"' --set material.tau_y=10 --set material.k=1
              --set material.n=1 --set material.gamma_dot_c=0.1)
    solve configs/hydrostatic.cfg --out "$OUT/ws_tank" --until 0.4 --set output.interval=0.1 "${hb[@]}" &&
        solve configs/poiseuille_bingham.cfg --out "$OUT/ws_plug" --until 0.5 --set output.interval=0.25 || return 1
    "$TESTBIN/work_share" "$OUT/ws_tank" >"$OUT/ws_tank.txt" && "$TESTBIN/work_share" "$OUT/ws_plug" >"$OUT/ws_plug.txt" ||
        return 1
    awk -v tank="$OUT/ws_tank.txt" '
        FNR == 1 { f++ }
        /^mean/ { for (k = 1; k <= NF; k++) M[f, $k] = $(k + 1) }
        /^[0-9]/ && f == 2 { umed = $9 }
        END {
            printf "tank at rest: quiet share at c = 1 %.4f (needs >= 0.99)\n", M[1, "quiet_c1"]
            printf "Bingham channel: still share at c = 5 %.4f (needs <= 0.01), unyielded median speed %.3g m/s\n",
                M[2, "still_c5"], umed
            exit !(M[1, "quiet_c1"] >= 0.99 && M[2, "still_c5"] <= 0.01 && umed > 0.01)
        }' "$OUT/ws_tank.txt" "$OUT/ws_plug.txt" || return 1
    local blk=(--dx 0.01 --until 0.001 --set output.interval=0.001 --set fluid.debris.x0=1.50
               --set fluid.debris.x1=1.60 --set fluid.debris.y1=0.1)
    solve flume --out "$OUT/ws_zone" "${blk[@]}" &&
        solve flume --out "$OUT/ws_free" "${blk[@]}" --set solids.barrier.enabled=false || return 1
    local zone free
    zone=$("$TESTBIN/work_share" "$OUT/ws_zone" | awk '$1 == "0.000" { print $10, $12 }') &&
        free=$("$TESTBIN/work_share" "$OUT/ws_free" | awk '$1 == "0.000" { print $10 }') || return 1
    echo "outlet zone at t = 0: within 5 cm and 20 cm: $zone (needs 0.0900 1.0000); free flow: $free (needs nan)"
    [ "$zone" = "0.0900 1.0000" ] && [ "$free" = nan ] || return 1
    # The slow film behind the front: a 40 x 10 block at 1 cm on x 1.00-1.40 m, half of it
    # upstream of x_f = 1.60 - 0.40 m, at rest (2 ms of gravity: 2 cm/s at most) is a slow
    # film from the first snapshot after t = 0 on, a share of 0.5 over the run's two
    # snapshot times; moving at 0.1 m/s (above FILM_U) its band is never slow: no film, and
    # no time from which one is counted (nan)
    local film=(--dx 0.01 --until 0.002 --set output.interval=0.001 --set fluid.debris.x0=1.00
                --set fluid.debris.x1=1.40 --set fluid.debris.y1=0.1)
    solve flume --out "$OUT/ws_film" "${film[@]}" &&
        solve flume --out "$OUT/ws_film_fast" "${film[@]}" --set fluid.debris.u0=0.1 || return 1
    local rest fast
    rest=$("$TESTBIN/work_share" "$OUT/ws_film" | sed -n 's/.*from t = \([0-9.]*\) s, mean over the run \([0-9.]*\) .*/\1 \2/p') &&
        fast=$("$TESTBIN/work_share" "$OUT/ws_film_fast" | sed -n 's/.*from t = \([0-9.a-z]*\) s, mean over the run \([0-9.]*\) .*/\1 \2/p') || return 1
    echo "slow film behind the front: at rest from t, share $rest (needs 0.001 0.5000); moving: $fast (needs nan 0.0000)"
    [ "$rest" = "0.001 0.5000" ] && [ "$fast" = "nan 0.0000" ]
}
# dfsph-post --uncertainty: the bands from a table gci, scaled to each case's dx (tests/post_uncertainty.sh)
# The refinement zone (resolution.refine_*; sim.h, levels): the Newtonian Poiseuille
# channel with its lower half at dx/2 against the closed form, and the tank at rest
# with its left half at dx/2 (the uniform tests' tolerances); the flume at 1 cm with a zone the front crosses by 0.4 s: particles are
# split, the mass (fluid + outflow) stays that of t = 0 to round-off, and 1 and 2
# threads give the same bytes. With resolution.refine_merge, a zone the front leaves by
# 0.4 s (x 0.4-0.9 m): fine particles merge back behind it, the mass stays that of
# t = 0 to round-off, 1 and 2 threads give the same bytes. Kill and resume:
# restart_refine (with the merge, so with splits and merges).
t_refine() {
    local rc=0 half=(--set resolution.refine_x0=0.0 --set resolution.refine_x1=0.012
                     --set resolution.refine_y0=-0.01 --set resolution.refine_y1=0.02)
    solve configs/poiseuille_newtonian.cfg --out "$OUT/refine_pn" --set numerics.integrator=leapfrog_rkl2 "${half[@]}" &&
        "$TESTBIN/check_poiseuille" "$OUT/refine_pn/final.h5" 0.02 || rc=1
    solve configs/hydrostatic.cfg --out "$OUT/refine_tank" $(integrator_opts leapfrog_rkl2) --set numerics.cfl=1.25 \
        --set resolution.refine_x0=-0.05 \
        --set resolution.refine_x1=0.2 --set resolution.refine_y0=-0.05 --set resolution.refine_y1=0.3 &&
        "$TESTBIN/check_hydrostatic" "$OUT/refine_tank/final.h5" || rc=1
    for th in 1 2; do
        solve configs/flume.cfg --out "$OUT/refine_flume_$th" --dx 0.01 --until 0.4 --threads $th \
            $(integrator_opts leapfrog_merge) --set output.interval=0 $REFINE_FLUME || return 1
    done
    for th in 1 2; do
        solve configs/flume.cfg --out "$OUT/refine_merge_$th" --dx 0.01 --until 0.4 --threads $th \
            $(integrator_opts leapfrog_merge) --set output.interval=0 $REFINE_MERGE || return 1
    done
    local run key n
    for run in refine_flume refine_merge; do
        local d="$OUT/${run}_1"
        for key in splits $([ $run = refine_merge ] && echo merged); do
            n=$(awk -v k=$key '$1 == k {print $2}' "$d/timing.txt")
            if [ "${n:-0}" -gt 0 ]; then echo "  $run: $key $n  ok"
            else echo "  $run: $key ${n:-none} (timing.txt; needs > 0)  FAIL"; rc=1; fi
        done
        h5dump -m %.17g -d /mass/total -y -w 0 "$d/monitors.h5" | awk -F, -v run=$run '/^ *[0-9]/ {
            for (i = 1; i <= NF; i++) if ($i ~ /[0-9]/) { v = $i + 0; if (n++ == 0) m0 = v; e = (v - m0) / m0; if (e < 0) e = -e; if (e > emax) emax = e } }
            END { ok = n > 100 && emax <= 1e-12; printf "  %s: mass (fluid + outflow) over %d samples, max relative change %.2e (tolerance 1e-12)  %s\n", run, n, emax, ok ? "ok" : "FAIL"; exit !ok }' || rc=1
        if h5diff -q "$OUT/${run}_1/final.h5" "$OUT/${run}_2/final.h5" /particles /particles; then
            echo "  $run: final.h5 /particles identical for 1 and 2 threads  ok"
        else
            echo "  $run: final.h5 /particles differ between 1 and 2 threads  FAIL"; rc=1
        fi
    done
    return $rc
}
REFINE_FLUME="--set resolution.refine_x0=0.6 --set resolution.refine_x1=1.2 --set resolution.refine_y0=-0.05 --set resolution.refine_y1=0.2"
REFINE_MERGE="--set resolution.refine_x0=0.4 --set resolution.refine_x1=0.9 --set resolution.refine_y0=-0.05 --set resolution.refine_y1=0.2 --set resolution.refine_merge=true"
t_restart_refine() {
    RESTART_INTEGRATOR=leapfrog_rkl2 RESTART_SET="$REFINE_MERGE" tests/restart.sh "$BIN" "$TESTBIN" "$OUT/restart_refine" kill
}

t_post_uncertainty() { tests/post_uncertainty.sh "$BIN" "$OUT/post/uncertainty"; }

ALL=(kernel hb_slot outlet_head neighbour input_errors cli blowup wall_clamp hydrostatic poiseuille_newtonian wall_slip leapfrog viscous_startup poiseuille_bingham
     poiseuille_hb dambreak_water surface_shift threads wait_policy outputs_inert clamp_partial restart_kill restart_leapfrog restart_merge restart_every stem restart_term restart_damaged restart_config restart_diskfull
     faults fuzz_replay sql_audit sweep_input sweep_kill sweep_term sweep_concurrent sweep_failed sweep_stale sweep_import sweep_stem sweep_widen slurm metrics post_errors post_study
     post_run post_uncertainty gci golden_check work_share refine restart_refine)

# ---------------------------------------------------------------- driver

if [ $# -gt 0 ]; then SEL=("$@"); else SEL=("${ALL[@]}"); fi
declare -a RESULTS
nfail=0
nskip=0
for name in "${SEL[@]}"; do
    if ! declare -F "t_$name" >/dev/null; then
        echo "unknown test: $name (tests: ${ALL[*]})"; exit 2
    fi
    echo "=== $name"
    t0=$(date +%s.%N)
    "t_$name"; rc=$?
    if [ $rc -eq 0 ]; then res=pass
    elif [ $rc -eq 77 ]; then res=skip; nskip=$((nskip + 1))
    else res=FAIL; nfail=$((nfail + 1)); fi
    t1=$(date +%s.%N)
    RESULTS+=("$(printf '%-24s %-5s %7.1f s' "$name" "$res" "$(awk -v a="$t0" -v b="$t1" 'BEGIN{print b-a}')")")
done
echo
echo "=== summary (${SANITIZE:+SANITIZE=$SANITIZE, }$OMP_NUM_THREADS threads, outputs in $OUT)"
printf '%s\n' "${RESULTS[@]}"
if [ $nfail -eq 0 ]; then
    if [ $nskip -eq 0 ]; then echo "all ${#SEL[@]} tests passed"
    else echo "$(( ${#SEL[@]} - nskip )) of ${#SEL[@]} tests passed, $nskip skipped (could not run here: see their output)"; fi
    [ $KEEP -eq 1 ] || rm -rf "$OUT"
    exit 0
fi
echo "$nfail of ${#SEL[@]} tests FAILED$([ $nskip -gt 0 ] && echo ", $nskip skipped") (outputs kept in $OUT)"
exit 1
