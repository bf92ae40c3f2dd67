#!/usr/bin/env bash
# bench/run.sh -- `make bench`: the cost of the solver on the flume scene (theta =
# 25 deg, Hc = 2 cm), for a fixed number of steps from the release. Prints tables;
# asserts nothing (speed is reported, never tested).
#
# Table 1 (per resolution, integrator, threads):
#   fluid, ghosts      particles (ghosts are neighbours only; they do no pair loops)
#   evals              full rate evaluations (RK4: 4 per step)
#   stage_evals/s      (fluid + ghost) x evaluations / wall s: the throughput of the
#                      full delta-plus-SPH stage (lists, ghosts, both pair passes)
#   part_steps/s       fluid x steps / wall s
#   us/part_step       wall / (fluid x steps), microseconds
#   shares of the wall time: neighbour lists, ghost values, gradients pass, rates
#   pass, viscous sub-steps, integration
#   vapp/st            viscous matrix applications (RKL2/RKL1 stages) per step: the
#                      split integrators' work per step, which grows as dx^(-1/2)
# Table 2: 2-thread speed-up, and the cost per particle-step relative to ~4k.
#
# Each row runs max(BENCH_STEPS, BENCH_PSTEPS / fluid) steps, so that the small rows
# are not a few tenths of a second (at 40 steps the 4k leapfrog rows took 0.2 s, and
# their 2-thread speed-up read anything from 1.0x to 1.8x from one pass to the next).
# Within each repeat the thread counts run one right after the other, so a slow
# stretch of a shared machine slows both sides of a speed-up, not one.
#
# Environment: BENCH_STEPS (default 40), BENCH_PSTEPS (default 2000000 fluid particle-
# steps), BENCH_DX ("0.005 0.0025 0.00215 0.00125": 4k, 16k,
# 22k (29.5k with its ghosts: the size of issue 6's throughput target),
# 64k fluid particles), BENCH_INTEGRATORS ("rk4 rk4_rkl2 leapfrog_rkl2 leapfrog_merge";
# leapfrog_merge: leapfrog_rkl2 with numerics.viscous_merge), BENCH_THREADS ("1 2"),
# BENCH_REPEAT (3: each row is the fastest of that many identical runs).
#
# Table 3 (waiting threads, ~1 minute): how the OpenMP threads wait at barriers. The
# same short run (flume, BENCH_WAIT_DX 0.02, to BENCH_WAIT_UNTIL 0.05 s, 2 threads)
# under three policies: "active" (OMP_WAIT_POLICY=active: spin until work comes),
# "spin300000" (GOMP_SPINCOUNT=300000: libgomp's default when nothing is set, what the
# solver did before it re-executed itself to wait passively; spelled out, since
# nothing set now means passive) and "default" (nothing set: passive, solver/main.c);
# BENCH_WAIT_POLICIES picks others (active, spinN for GOMP_SPINCOUNT=N, default),
# BENCH_WAIT_CONDS the conditions (quiet loaded).
# Each on the machine as it is ("quiet") and with a busy shell loop per core started
# and killed here ("loaded"), alternating the policies within each of
# BENCH_WAIT_REPEAT (3) repeats; medians of the solver's wall time (timing.txt,
# without the ~20 ms of the re-execution). Every run's final.h5 /particles must
# equal the first's (h5diff): the policy changes how threads wait, not the bits.
# The load average before each condition says how quiet "quiet" was.
#
# Table 4 (zone, ~2 minutes at the default): the cost of a refinement zone
# (resolution.refine_*, issue 25 lever 1) where the flow fills it. I25-H2 with the
# fast path (the paper preset's integrator: leapfrog_rkl2, viscous_merge, cfl 1) from
# its state at BENCH_ZONE_T0 (0.7 s: the front has passed the dam, the zone is full of
# debris), three ways for each coarse dx of BENCH_ZONE_DX ("0.01"; "0.01 0.005" adds
# the 5 mm flume with a 2.5 mm zone, ~15 minutes more): uniform at dx, dx with the box
# x = 1.50-1.80 m, y = -0.05-0.15 m at dx/2 (configs/studies/refine_theta25.cfg's
# zone), uniform at dx/2. Each runs to T0 once (a checkpoint there), then
# max(BENCH_STEPS, BENCH_PSTEPS / fluid) steps from it, 1 thread, the fastest of
# BENCH_REPEAT. Columns: fluid and fine (level-1) particles at the end, steps,
# us/pstep (wall per fluid particle-step), us/step, and the cost per step relative to
# the uniform dx/2 run (what the zone saves against refining everywhere). The zone
# keeps every particle on the fine level's time step (sim.h), so the steps from T0 to
# the end are those of the dx/2 run, and the cost per step is the whole saving. Held
# at rest, skipped: none (lever 2, deactivation, is not built: `make work-share`
# measured <= 0.9 % of the particle-steps at rest).
#
# BENCH_TABLES ("scaling wait zone"): which tables to make (scaling: tables 1 and 2).
set -eu
cd "$(dirname "$0")/.."
BIN=${BIN:-bin}
STEPS=${BENCH_STEPS:-40}
PSTEPS=${BENCH_PSTEPS:-2000000}
REPEAT=${BENCH_REPEAT:-3}
DXS=${BENCH_DX:-0.005 0.0025 0.00215 0.00125}
INTEGRATORS=${BENCH_INTEGRATORS:-rk4 rk4_rkl2 leapfrog_rkl2 leapfrog_merge}
THREADS=${BENCH_THREADS:-1 2}
TABLES=${BENCH_TABLES:-scaling wait zone}
ZONE_DX=${BENCH_ZONE_DX:-0.01}
ZONE_T0=${BENCH_ZONE_T0:-0.7}
OUT=$(mktemp -d /tmp/dfsph-bench.XXXXXX)
LOADERS=()
trap '[ ${#LOADERS[@]} -eq 0 ] || kill "${LOADERS[@]}" 2>/dev/null; rm -rf "$OUT"' EXIT

wall() { awk '$1 == "wall" { print $2 }' "$1/timing.txt"; }

scaling_tables() {
    printf '%-14s %-8s %3s %7s %6s %6s %7s %13s %12s %11s %5s %5s %5s %5s %5s %5s %7s\n' integrator dx thr fluid ghosts \
        evals wall_s stage_evals/s part_steps/s us/pstep nbr% bnd% grad% rate% visc% intg% vapp/st
    for integ in $INTEGRATORS; do
        opt=(--set numerics.integrator="$integ")
        [ "$integ" = leapfrog_merge ] && opt=(--set numerics.integrator=leapfrog_rkl2 --set numerics.viscous_merge=true)
        for dx in $DXS; do
            # the row's fluid count, from a one-step run, sets its number of steps
            "$BIN/dfsph-solve" configs/flume.cfg --out "$OUT/size" --dx "$dx" --steps 1 --threads 1 \
                "${opt[@]}" --set output.interval=0 --quiet
            nf=$(awk '$1 == "fluid" { print $2 }' "$OUT/size/timing.txt")
            rm -rf "$OUT/size"
            steps=$(( (PSTEPS + nf - 1) / nf ))
            [ "$steps" -lt "$STEPS" ] && steps=$STEPS
            # the fastest of REPEAT runs: on a shared (virtual) machine the others are
            # slowed by neighbours, never sped up (the runs are identical otherwise)
            for r in $(seq "$REPEAT"); do
                for th in $THREADS; do
                    d="$OUT/$integ-$dx-$th"
                    "$BIN/dfsph-solve" configs/flume.cfg --out "$d.$r" --dx "$dx" --steps "$steps" --threads "$th" \
                        "${opt[@]}" --set output.interval=0 --quiet 2> >(grep -v 'numerics.wall_clamp put' >&2)
                    if [ ! -d "$d" ] || awk -v a="$(wall "$d.$r")" -v b="$(wall "$d")" 'BEGIN { exit !(a < b) }'; then
                        rm -rf "$d"; mv "$d.$r" "$d"
                    else
                        rm -rf "$d.$r"
                    fi
                done
            done
            for th in $THREADS; do
                d="$OUT/$integ-$dx-$th"
                awk -v integ="$integ" -v dx="$dx" -v th="$th" '{v[$1]=$2} END {
                    w=v["wall"]; n=v["fluid"]+v["ghosts"]; ps=v["fluid"]*v["steps"];
                    printf "%-14s %-8s %3d %7d %6d %6d %7.2f %13.3g %12.3g %11.3f %5.1f %5.1f %5.1f %5.1f %5.1f %5.1f %7.2f\n",
                        integ, dx, th, v["fluid"], v["ghosts"], v["evaluations"], w, n*v["evaluations"]/w, ps/w, 1e6*w/ps,
                        100*v["time_neighbour"]/w, 100*v["time_boundary"]/w, 100*v["time_gradients"]/w,
                        100*v["time_rates"]/w, 100*v["time_viscous"]/w, 100*v["time_integrate"]/w,
                        v["viscous_applications"]/v["steps"] }' "$d/timing.txt" \
                    | tee -a "$OUT/table"
            done
        done
    done
    echo
    echo "speed-up with 2 threads, and cost per particle-step relative to the coarsest resolution:"
    awk '{ key=$1" "$2; us[key" "$3]=$10; va[key]=$17; if (!($1 in first)) first[$1]=$2; order[++n]=key }
         END { for (i=1;i<=n;i++) { k=order[i]; if (seen[k]++) continue; split(k,a," ");
                 s = (us[k" 2"] > 0 && us[k" 1"] > 0) ? sprintf("%.2fx", us[k" 1"]/us[k" 2"]) : "-";
                 k1 = a[1]" "first[a[1]]; r1 = us[k1" 1"];
                 rel = (r1 > 0 && us[k" 1"] > 0) ? sprintf("%.2f", us[k" 1"]/r1) : "-";
                 vrel = va[k1] > 0 ? sprintf(" (viscous applications per step x %.2f)", va[k]/va[k1]) : "";
                 printf "  %-14s dx %-8s speed-up %-7s cost/particle-step (1 thread) x %s%s\n", a[1], a[2], s, rel, vrel } }' "$OUT/table"
    echo "($(nproc) cores, $(git describe --always --dirty 2>/dev/null || echo unknown), max($STEPS, $PSTEPS / fluid) steps from the release, fastest of $REPEAT runs)"
}

# the environment of a wait policy of table 3: active, spinN (GOMP_SPINCOUNT=N), default (none)
policy_env() {
    case $1 in
        active) echo OMP_WAIT_POLICY=active ;;
        spin[0-9]*) echo "GOMP_SPINCOUNT=${1#spin}" ;;
        default) ;;
        *) echo "bench: unknown wait policy $1 (active, spinN, default)" >&2; exit 2 ;;
    esac
}

wait_table() {
    local dx=${BENCH_WAIT_DX:-0.02} until=${BENCH_WAIT_UNTIL:-0.05} repeat=${BENCH_WAIT_REPEAT:-3}
    local policies=(${BENCH_WAIT_POLICIES:-active spin300000 default}) cond pol r d ref="" ndiff=0 nrun=0 i first=""
    local case=(configs/flume.cfg --dx "$dx" --until "$until" --threads 2 --set output.interval=0 --quiet)
    declare -A walls load
    for pol in "${policies[@]}"; do policy_env "$pol" >/dev/null; done
    local conds=(${BENCH_WAIT_CONDS:-quiet loaded})
    for cond in "${conds[@]}"; do
        if [ $cond = loaded ]; then
            # (timeout: a loop outlives no bench killed with SIGKILL by more than 10 minutes)
            for i in $(seq "$(nproc)"); do timeout 600 bash -c 'while :; do :; done' & LOADERS+=($!); done
            sleep 1
        fi
        load[$cond]=$(cut -d' ' -f1-3 /proc/loadavg)
        for r in $(seq "$repeat"); do
            for pol in "${policies[@]}"; do
                d="$OUT/wait-$cond-$pol-$r"
                local env=(env -u OMP_WAIT_POLICY -u OMP_WAIT_POLICY_ALL -u GOMP_SPINCOUNT)
                env+=($(policy_env "$pol"))
                "${env[@]}" "$BIN/dfsph-solve" "${case[@]}" --out "$d" 2> >(grep -v 'is only 1.00 dx wide' >&2)
                walls[$cond-$pol]+="$(wall "$d") "
                nrun=$((nrun + 1))
                if [ -z "$ref" ]; then ref=$d/final.h5; first=$d
                elif ! h5diff -q "$ref" "$d/final.h5" /particles /particles; then ndiff=$((ndiff + 1)); fi
            done
        done
        if [ $cond = loaded ]; then kill "${LOADERS[@]}" 2>/dev/null; wait "${LOADERS[@]}" 2>/dev/null || true; LOADERS=(); fi
    done
    local fluid steps
    fluid=$(awk '$1 == "fluid" { print $2 }' "$first/timing.txt"); steps=$(awk '$1 == "steps" { print $2 }' "$first/timing.txt")
    echo
    echo "waiting threads: flume dx $dx to t = $until s ($fluid fluid, $steps steps), 2 threads, median wall s of $repeat (all runs)"
    printf '%-8s %-12s %-24s %8s %s\n' cond policy environment median runs
    for cond in "${conds[@]}"; do
        for pol in "${policies[@]}"; do
            printf '%-8s %-12s %-24s %8s %s\n' "$cond" "$pol" "$(policy_env "$pol" | grep . || echo '(nothing: passive)')" \
                "$(echo ${walls[$cond-$pol]} | tr ' ' '\n' | sort -g | awk '{ v[NR] = $1 } END { printf "%.3f", NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }')" \
                "${walls[$cond-$pol]}"
        done
    done
    echo "(load average before: quiet ${load[quiet]:--}, loaded ${load[loaded]:--}, with $(nproc) busy loops; $(nproc) cores)"
    echo "final.h5 /particles: $((nrun - 1 - ndiff)) of $((nrun - 1)) runs identical to the first (h5diff)"
    [ $ndiff -eq 0 ] || { echo "the wait policy changed the bits"; return 1; }
}

zone_table() {
    local fast=(--set numerics.integrator=leapfrog_rkl2 --set numerics.viscous_merge=true --set numerics.cfl=1.0
                --set output.interval=0)
    local box=(--set resolution.refine_x0=1.50 --set resolution.refine_x1=1.80
               --set resolution.refine_y0=-0.05 --set resolution.refine_y1=0.15)
    echo "refinement zone: I25-H2 from t = $ZONE_T0 s, fast path, 1 thread"
    printf '%-14s %-8s %7s %7s %6s %7s %9s %9s %12s\n' config dx fluid fine steps wall_s us/pstep us/step step_vs_fine
    for dx in $ZONE_DX; do
        local half rows=() d name opt
        half=$(awk -v d="$dx" 'BEGIN { printf "%.6g", d / 2 }')
        for name in uniform zone uniform_half; do
            opt=(--dx "$dx"); [ $name = uniform_half ] && opt=(--dx "$half"); [ $name = zone ] && opt+=("${box[@]}")
            d="$OUT/zone-$name-$dx"
            # the state at T0: the checkpoint its end writes
            "$BIN/dfsph-solve" configs/flume.cfg --out "$d.t0" "${opt[@]}" "${fast[@]}" --until "$ZONE_T0" \
                --set checkpoint.interval="$ZONE_T0" --threads 2 --quiet 2> >(grep -v 'numerics.wall_clamp put' >&2)
            nf=$(awk '$1 == "fluid" { print $2 }' "$d.t0/timing.txt")
            steps=$(( (PSTEPS + nf - 1) / nf )); [ "$steps" -lt "$STEPS" ] && steps=$STEPS
            for r in $(seq "$REPEAT"); do
                rm -rf "$d.$r"; mkdir -p "$d.$r"; cp "$d.t0"/checkpoint_*.h5 "$d.$r"/
                "$BIN/dfsph-solve" configs/flume.cfg --out "$d.$r" "${opt[@]}" "${fast[@]}" --until 5 --resume --force \
                    --steps "$steps" --threads 1 --quiet 2> >(grep -v 'numerics.wall_clamp put\|another configuration' >&2)
                if [ ! -d "$d" ] || awk -v a="$(wall "$d.$r")" -v b="$(wall "$d")" 'BEGIN { exit !(a < b) }'; then
                    rm -rf "$d"; mv "$d.$r" "$d"
                else
                    rm -rf "$d.$r"
                fi
            done
            # timing.txt's steps count from the release; the checkpoint's name holds T0's step
            step0=$(ls "$d.t0"/checkpoint_*.h5 | sed 's/.*checkpoint_0*\([0-9][0-9]*\)\.h5/\1/' | sort -n | tail -n1)
            rows+=("$name $(awk -v s0="$step0" '{ v[$1] = $2 } END { printf "%d %d %d %.6f", v["fluid"], v["fluid_fine"], v["steps"] - s0, v["wall"] }' "$d/timing.txt")")
        done
        printf '%s\n' "${rows[@]}" | awk -v dx="$dx" '
            { n[NR] = $1; f[NR] = $2; fi[NR] = $3; st[NR] = $4; w[NR] = $5 }
            END { ref = w[3] / st[3]; for (i = 1; i <= NR; i++)
                  printf "%-14s %-8s %7d %7d %6d %7.2f %9.3f %9.1f %11.2fx\n", n[i], dx, f[i], fi[i], st[i], w[i],
                      1e6 * w[i] / (f[i] * st[i]), 1e6 * w[i] / st[i], (w[i] / st[i]) / ref }'
    done
    echo "(us/step: the whole scene's wall per step; step_vs_fine: against uniform dx/2, whose time step the zone"
    echo " takes; held at rest and skipped: none, lever 2 not built. $(nproc) cores,"
    echo " $(git describe --always --dirty 2>/dev/null || echo unknown), fastest of $REPEAT)"
}

for t in $TABLES; do
    case $t in
        scaling) scaling_tables ;;
        wait) wait_table ;;
        zone) zone_table ;;
        *) echo "bench: unknown table $t (scaling, wait, zone)" >&2; exit 2 ;;
    esac
done
