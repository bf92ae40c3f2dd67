#!/usr/bin/env bash
# Fault injection (issue 9): make the writes of each write site fail in turn, with the
# LD_PRELOAD shim TESTBIN/faultshim.so (tests/faultshim.c), and check what is left.
#
#   faults.sh BIN TESTBIN WORKDIR [solver|stem|sweep|post ...]   (default: all four; post needs
#                                                           sweep's reference; sweep_init: init only;
#                                                           sweep_import: import only)
#
# For each site, an undisturbed run first counts the site's write calls (write,
# pwrite, writev, fsync, fdatasync, ftruncate, rename, fflush/fclose of a stream:
# see faultshim.c); then one run per call index fails that call with ENOSPC:
#   - the program exits with status 1 (not 0, not a signal, no sanitizer report) and a
#     message that names the file whose write failed
#   - solver: every checkpoint left in the run directory passes check_checkpoint, no
#     *.tmp is left; database: PRAGMA integrity_check is ok, no case in a state that
#     the failure cannot explain (a case 'failed' because the driver could not write)
#   - a rerun without the fault (dfsph-solve --resume, dfsph-sweep run, dfsph-post)
#     exits 0 and gives the same results as the undisturbed run: final.h5
#     /particles, monitors.h5, the snapshots' /particles and snapshots.xmf (solver);
#     those of every case, each case done once (sweep); the post tables (post)
# Which indices: every call when a site has at most FAULTS_SAMPLE (default 7) calls;
# else the first 3, the last 3 and FAULTS_SAMPLE - 6 evenly spaced between them (the
# calls come in groups, e.g. write, fsync, rename of one file: the first and last
# groups whole, and some in between). FAULTS_SAMPLE=0: every call.
#
# Sites: the solver's checkpoint, monitors, snapshot (snap_*.h5, snapshots.xmf),
# final and config (config.resolved.cfg) files on a 0.1 s flume at dx = 2 cm;
# dfsph-sweep run's database (its -wal and -shm too) on a 3-case study of 0.04 s, and
# init's, and import's (the copied run directories and the database);
# dfsph-post's database (and its table files) on that study's results.
#
# Then, one or two representative calls each (not in turn):
#   - the advisory files: the solver's status and timing.txt (exit 0, a warning, the
#     same results); the sweep's case.cfg and solver.log lines (local launcher) and the
#     Slurm launcher's manifest, written with the task script before sbatch (sbatch,
#     squeue, scancel replaced by stand-ins that fail): exit 1 naming the file, or 0 for
#     a lost log line; the cases left
#     interrupted or pending, never failed; the rerun completes with the same results
#   - short writes (FAULTSHIM_SHORT): a checkpoint's and final.h5's image and the
#     database's write-ahead log (the rest is written: the same results); the
#     checkpoint's followed by a full disk (exit 1, nothing truncated under its name)
#   - a disk that stays full (FAULTSHIM_FAIL=N+) from the middle of a solver run (the
#     second snapshot's index) and of a sweep (the driver's database): exit 1, what was
#     committed before is kept, and the resume / rerun gives the undisturbed results
set -u
BIN=$1; TESTBIN=$2; W=$3; shift 3
PARTS=("$@"); [ ${#PARTS[@]} -eq 0 ] && PARTS=(solver stem sweep post)
SOLVE="$BIN/dfsph-solve"; SWEEP="$BIN/dfsph-sweep"; POST="$BIN/dfsph-post"
SHIM=$(cd "$(dirname "$TESTBIN/faultshim.so")" && pwd)/faultshim.so
K=${FAULTS_SAMPLE:-7}
mkdir -p "$W"
W=$(cd "$W" && pwd)
fail=0

say() { echo "  $*"; }
[ -f "$SHIM" ] || { say "no $SHIM (make builds it)  FAIL"; exit 1; }
# Under AddressSanitizer its runtime must come first in LD_PRELOAD (faultshim.c)
PRELOAD=$SHIM
if [[ ${SANITIZE:-} == *address* ]]; then
    asan=$(${CC:-cc} -print-file-name=libasan.so)
    [ -f "$asan" ] || { say "SANITIZE=$SANITIZE but no libasan.so from ${CC:-cc} -print-file-name"; exit 77; }
    PRELOAD="$asan:$SHIM"
fi
say "LD_PRELOAD=$PRELOAD"

# with_shim GLOB FAIL TAG CMD...: run CMD with the shim; TAG.trace, TAG.report
with_shim() {
    local glob=$1 n=$2 tag=$3; shift 3
    rm -f "$tag.trace" "$tag.report"
    LD_PRELOAD=$PRELOAD FAULTSHIM_PATH=$glob FAULTSHIM_FAIL=$n FAULTSHIM_TRACE=$tag.trace \
        FAULTSHIM_REPORT=$tag.report "$@"
}
calls_of() { awk '{ s += $4 } END { print s + 0 }' "$1.report" 2>/dev/null || echo 0; }
failed_of() { awk '{ s += $6 } END { print s + 0 }' "$1.report" 2>/dev/null || echo 0; }
# the file whose write failed (the target of a rename), without .tmp
failed_file() { awk '/ FAILED$/ { sub(/ SHORT FAILED$/, " FAILED"); print $(NF - 1) }' "$1.trace" | sed -e 's/\.tmp$//' -e 's/-\(wal\|shm\|journal\)$//' | head -1; }
failed_call() { awk '/ FAILED$/ { s = sub(/ SHORT FAILED$/, " FAILED"); n = split($(NF - 1), p, "/"); print $2 (s ? " (short)" : "") " " p[n] }' "$1.trace" | head -1; }
# nth_call TAG FUNCTION K [REGEX]: the index of the K-th call of FUNCTION (on a file whose path matches REGEX)
nth_call() { awk -v fn="$2" -v k="$3" -v re="${4:-}" '$2 == fn && $NF ~ re && ++n == k { print $1; exit }' "$1.trace"; }
# the files a run committed (renamed into place) before its first failed call
committed_before() { awk '/ FAILED$/ { exit } $2 == "rename" && !seen[$NF]++ { print $NF }' "$1.trace"; }
kinds() { awk '{ if (!($2 in k)) o[++m] = $2; k[$2]++ } END { for (i = 1; i <= m; i++) printf "%s%s %d", (i > 1 ? ", " : ""), o[i], k[o[i]] }' "$1.trace"; }

sample() { # sample N: the call indices to fail
    local n=$1 m j
    if [ "$K" -eq 0 ] || [ "$n" -le "$K" ]; then seq 1 "$n"; return; fi
    m=$((K - 6))
    { seq 1 3; seq $((n - 2)) "$n"; for j in $(seq 1 $m); do echo $((3 + j * (n - 6) / (m + 1))); done; } | sort -nu
}

# the exit status and stderr of a faulted run: status 1, no signal, no sanitizer
# report, a dfsph-* message naming the file; echo a problem, or nothing
bad_exit() { # status errfile file
    local st=$1 err=$2 file=$3
    grep -qE "Sanitizer|runtime error:" "$err" && { echo "sanitizer report"; return; }
    [ "$st" -eq 1 ] || { echo "exit $st (expected 1)"; return; }
    grep -E "^dfsph-[a-z]+: " "$err" | grep -qF "$(basename "$file")" || echo "no message naming $(basename "$file")"
}

# ------------------------------------------------------------------ the solver
CASE=(configs/flume.cfg --dx 0.02 --until 0.1 --set solids.barrier.enabled=false --set numerics.integrator=rk4_rkl2
      --set checkpoint.interval=0.02 --set output.interval=0.05 --threads 1 --quiet)

same_end() { # dir: final.h5 /particles and monitors.h5 of the undisturbed run; echo the differences
    local d=$1 r=$W/solver/ref
    h5diff -q "$r/final.h5" "$d/final.h5" /particles /particles >/dev/null 2>&1 || echo -n "final.h5 "
    h5diff -q "$r/monitors.h5" "$d/monitors.h5" >/dev/null 2>&1 || echo -n "monitors.h5 "
}
same_run() { # dir: the same results as the undisturbed run; echo the differences
    local d=$1 r=$W/solver/ref f b
    same_end "$d"
    for f in "$r"/snap_*.h5; do
        b=$(basename "$f")
        h5diff -q "$f" "$d/$b" /particles /particles >/dev/null 2>&1 || echo -n "$b "
    done
    cmp -s "$r/snapshots.xmf" "$d/snapshots.xmf" || echo -n "snapshots.xmf "
}

solver_site() { # site glob
    local site=$1 glob=$2
    local base=$W/solver/$site d i n st why msg ok=0 nf=0
    rm -rf "$base"*
    with_shim "$glob" 0 "$base.count" "$SOLVE" "${CASE[@]}" --out "$base.count" 2>"$base.count.err" ||
        { say "$site: the counting run failed: $(tail -1 "$base.count.err")  FAIL"; fail=1; return; }
    n=$(calls_of "$base.count")
    local diff; diff=$(same_run "$base.count")
    [ -z "$diff" ] || { say "$site: the counting run (shim, nothing failed) differs: $diff FAIL"; fail=1; }
    [ "$n" -gt 0 ] || { say "$site: no write calls matched $glob  FAIL"; fail=1; return; }
    local idx; idx=$(sample "$n" | tr '\n' ' ')
    for i in $idx; do
        d=$base.$i
        with_shim "$glob" "$i" "$d" "$SOLVE" "${CASE[@]}" --out "$d" 2>"$d.err"; st=$?
        why=""
        [ "$(failed_of "$d")" -eq 1 ] || why="call $i not reached ($(calls_of "$d") calls); "
        why+=$(bad_exit $st "$d.err" "$(failed_file "$d")")
        local cps=("$d"/checkpoint_*.h5) nvalid=0
        for f in "${cps[@]}"; do
            [ -e "$f" ] || continue
            if "$TESTBIN/check_checkpoint" "$f" >/dev/null; then nvalid=$((nvalid + 1)); else why+=" $(basename "$f") invalid"; fi
        done
        ls "$d"/*.tmp >/dev/null 2>&1 && why+=" left $(cd "$d" && ls *.tmp)"
        "$SOLVE" "${CASE[@]}" --out "$d" --resume 2>>"$d.resume.err" || why+=" the resume failed: $(tail -1 "$d.resume.err")"
        local df; df=$(same_run "$d"); [ -n "$df" ] && why+=" after the resume, differs: $df"
        msg=$(grep -m1 -E "^dfsph-solve: " "$d.err" | sed 's/^dfsph-solve: //' | sed "s|$W/||g" | cut -c1-150)
        if [ -z "$why" ]; then
            say "$site call $i ($(failed_call "$d")): exit 1 \"$msg\"; $nvalid checkpoints valid; resumed: same results  ok"
        else
            say "$site call $i ($(failed_call "$d")): exit $st \"$msg\": $why  FAIL"; ok=1
        fi
        nf=$((nf + 1))
    done
    say "== $site: $n calls ($(kinds "$base.count")), $nf failed in turn (calls $idx)$([ $ok -eq 0 ] && echo "  ok" || echo "  FAIL")"
    [ $ok -eq 0 ] || fail=1
}

# verdict TAG WHY TEXT: print the line of one faulted run (ok when WHY is empty)
verdict() {
    if [ -z "$2" ]; then say "$1: $3  ok"; else say "$1: $3: $2 FAIL"; fail=1; fi
}
# every checkpoint in dir valid, at least MIN of them; echo a problem, or nothing
checkpoints_ok() { # dir min
    local f n=0
    for f in "$1"/checkpoint_*.h5; do
        [ -e "$f" ] || continue
        "$TESTBIN/check_checkpoint" "$f" >/dev/null || echo -n "$(basename "$f") invalid; "
        n=$((n + 1))
    done
    [ $n -ge "$2" ] || echo -n "$n checkpoints left (at least $2 expected); "
}

# The advisory files (status, timing.txt): what drivers and benchmarks read, not results.
# A failed write is a warning naming the file; the run goes on to the undisturbed
# results, exit 0; --resume then finds it finished.
solver_advisory() { # file glob call...
    local file=$1 glob=$2; shift 2
    local base=$W/solver/advisory_$file d i st why msg
    rm -rf "$base"*
    for i in "$@"; do
        d=$base.$i
        with_shim "$glob" "$i" "$d" "$SOLVE" "${CASE[@]}" --out "$d" 2>"$d.err"; st=$?
        why=""
        [ "$(failed_of "$d")" -eq 1 ] || why+="call $i not reached; "
        grep -qE "Sanitizer|runtime error:" "$d.err" && why+="sanitizer report; "
        [ $st -eq 0 ] || why+="exit $st (expected 0); "
        msg=$(grep -m1 "^dfsph-solve: warning: cannot write .*/$file: " "$d.err" | sed "s|$W/||g" | cut -c1-130)
        [ -n "$msg" ] || why+="no warning naming $file; "
        ls "$d"/*.tmp >/dev/null 2>&1 && why+="left $(cd "$d" && ls *.tmp); "
        local df; df=$(same_run "$d"); [ -n "$df" ] && why+="differs: $df; "
        "$SOLVE" "${CASE[@]}" --out "$d" --resume 2>"$d.resume.err" && grep -q "nothing to do" "$d.resume.err" ||
            why+="--resume did not find it finished: $(tail -1 "$d.resume.err"); "
        verdict "advisory $file call $i ($(failed_call "$d"))" "$why" \
            "exit 0 \"$msg\"; same results; --resume: nothing to do"
    done
}

# A short write (FAULTSHIM_SHORT: write() puts half the buffer on disk and returns that
# count): the writer must write the rest (or report it), never put a truncated file
# under its name. The K-th write of a site: exit 0, the undisturbed results, no .tmp,
# the checkpoints valid. With FULL, every later call of the site fails too (a disk
# that fills inside the buffer): exit 1 naming the file, no .tmp, the checkpoints
# before it valid, and the resume gives the undisturbed results.
solver_short() { # site glob K [full]: site and glob those of solver_site, whose counting trace it reads
    local site=$1 glob=$2 k=$3 full=${4:-} base=$W/solver/short_$1 d i n st why df
    local count=$W/solver/$site.count
    [ -f "$count.trace" ] || { say "short write $site: no counting trace of solver_site $site  FAIL"; fail=1; return; }
    i=$(nth_call "$count" write "$k")
    [ -n "$i" ] || { say "short write $site: no write number $k in $(calls_of "$count") calls  FAIL"; fail=1; return; }
    n=$i${full:++}
    d=$base.$n
    rm -rf "$d"*
    FAULTSHIM_SHORT=1 with_shim "$glob" "$n" "$d" "$SOLVE" "${CASE[@]}" --out "$d" 2>"$d.err"; st=$?
    why=$(grep -q " SHORT FAILED$" "$d.trace" || echo -n "call $i was no short write; ")
    # the checkpoints committed before call i (checkpoint.keep = 2 of them are kept)
    local before; before=$(awk -v i="$i" '$1 >= i { exit } $2 == "rename" && $NF ~ /checkpoint_/ { n++ } END { print n + 0 }' "$count.trace")
    why+=$(checkpoints_ok "$d" $((before < 2 ? before : 2)))
    ls "$d"/*.tmp >/dev/null 2>&1 && why+="left $(cd "$d" && ls *.tmp); "
    if [ -z "$full" ]; then
        [ $st -eq 0 ] || why+="exit $st (expected 0: the rest written by another write()): $(grep -m1 '^dfsph-solve: ' "$d.err" | cut -c1-150); "
        grep -qE "Sanitizer|runtime error:" "$d.err" && why+="sanitizer report; "
        df=$(same_run "$d"); [ -n "$df" ] && why+="differs: $df; "
        verdict "short write, $site call $i ($(failed_call "$d"))" "$why" \
            "exit 0, $(grep -c " write " "$d.trace") writes for $(grep -c " write " "$count.trace"); same results"
    else
        why+=$(bad_exit $st "$d.err" "$(failed_file "$d")")
        "$SOLVE" "${CASE[@]}" --out "$d" --resume 2>"$d.resume.err" || why+=" the resume failed: $(tail -1 "$d.resume.err")"
        df=$(same_run "$d"); [ -n "$df" ] && why+=" after the resume, differs: $df"
        verdict "short write, $site call $i, then a full disk ($(failed_call "$d"))" "$why" \
            "exit 1 \"$(grep -m1 '^dfsph-solve: ' "$d.err" | sed "s|$W/||g" | cut -c14-140)\"; $(ls "$d"/checkpoint_*.h5 2>/dev/null | wc -l) checkpoints valid; resumed: same results"
    fi
}

# A disk that stays full: every write call to the run directory fails from the rename
# of the second snapshot's index on (FAULTSHIM_FAIL=N+; mid-run, and a file that
# exists is being replaced). Exit 1 naming the file; every file committed before it
# is still there (the snapshots identical to the undisturbed run's, the newest
# checkpoint valid), no .tmp; once the disk is free, --resume gives the undisturbed
# results.
solver_full() {
    local glob='*/solver/full.*/*' base=$W/solver/full d n st why f last
    rm -rf "$base"*
    with_shim "$glob" 0 "$base.count" "$SOLVE" "${CASE[@]}" --out "$base.count" 2>/dev/null ||
        { say "full disk: the counting run failed  FAIL"; fail=1; return; }
    n=$(nth_call "$base.count" rename 2 'snapshots[.]xmf$')
    [ -n "$n" ] || { say "full disk: no second rename of snapshots.xmf in the counting run  FAIL"; fail=1; return; }
    d=$base.$n
    with_shim "$glob" "$n+" "$d" "$SOLVE" "${CASE[@]}" --out "$d" 2>"$d.err"; st=$?
    why=""
    [ "$(failed_of "$d")" -ge 1 ] || why+="call $n not reached; "
    why+=$(bad_exit $st "$d.err" "$(failed_file "$d")")
    local kept=0
    for f in $(committed_before "$d"); do
        case $(basename "$f") in
        checkpoint_*) last=$f ;;
        snap_*) h5diff -q "$W/solver/ref/$(basename "$f")" "$f" /particles /particles >/dev/null 2>&1 &&
                    kept=$((kept + 1)) || why+=" $(basename "$f") lost or changed;" ;;
        *) [ -e "$f" ] && kept=$((kept + 1)) || why+=" $(basename "$f") lost;" ;;
        esac
    done
    [ -n "${last:-}" ] && "$TESTBIN/check_checkpoint" "$last" >/dev/null || why+=" the newest checkpoint (${last:-none}) lost or invalid;"
    why+=$(checkpoints_ok "$d" 1)
    ls "$d"/*.tmp >/dev/null 2>&1 && why+=" left $(cd "$d" && ls *.tmp)"
    "$SOLVE" "${CASE[@]}" --out "$d" --resume 2>"$d.resume.err" || why+=" the resume failed: $(tail -1 "$d.resume.err")"
    local df; df=$(same_run "$d"); [ -n "$df" ] && why+=" after the resume, differs: $df"
    verdict "full disk from call $n of $(calls_of "$base.count") on ($(failed_call "$d"), $(failed_of "$d") calls failed)" "$why" \
        "exit 1 \"$(grep -m1 '^dfsph-solve: ' "$d.err" | sed "s|$W/||g" | cut -c14-140)\"; the $kept files committed before and $(basename "${last:-}") kept; resumed: same results"
}

solver_part() {
    mkdir -p "$W/solver"
    rm -rf "$W/solver/ref"
    "$SOLVE" "${CASE[@]}" --out "$W/solver/ref" 2>"$W/solver/ref.err" || { say "reference run failed  FAIL"; fail=1; return; }
    SOLVER_REF_MADE=1
    solver_site checkpoint '*/checkpoint_*'
    solver_site monitors '*/monitors.h5*'
    solver_site snapshot '*/snap_*|*/snapshots.xmf*'
    solver_site final '*/final.h5*'
    solver_site config '*/config.resolved.cfg*'
    # the first status (write; written again at exit) and timing.txt's rename
    solver_advisory status '*/status*' 1
    solver_advisory timing.txt '*/timing.txt*' 3
    # the third checkpoint's image (checkpoints are read back after the write), alone and
    # then with a full disk; final.h5's (not read back)
    solver_short checkpoint '*/checkpoint_*' 3
    solver_short checkpoint '*/checkpoint_*' 3 full
    solver_short final '*/final.h5*' 1
    solver_full
}

# ------------------------------------------------------------------ the stems
# --stem-dir (solver/stem.h): publishing a stem is not the run's result, so a failed
# write there is a warning and the run goes on (exit 0, the undisturbed results). What
# is left in the stem folder is no stem or a whole one (key.txt and a valid
# checkpoint), never a staging folder, and a second run of the key then starts from
# that stem or from t = 0, and ends in the undisturbed final.h5 and monitors.h5
# either way. The box lies just ahead of the debris (published at t = 0.046 s of 0.1).
STEM_BOX=0.72,0.8,0,1
# what a stem folder holds: "none", "one" (whole and valid), or a problem
stem_left() { # stems dir
    local s=$1 n
    ls -d "$s"/*.tmp.* >/dev/null 2>&1 && { echo "left $(cd "$s" && ls -d ./*.tmp.*)"; return; }
    n=$(find "$s" -mindepth 1 -maxdepth 1 -type d 2>/dev/null | wc -l)
    [ "$n" -eq 0 ] && { echo none; return; }
    [ "$n" -eq 1 ] || { echo "$n stems"; return; }
    local one; one=$(find "$s" -mindepth 1 -maxdepth 1 -type d)
    [ -s "$one/key.txt" ] || { echo "a stem without key.txt"; return; }
    local c; c=$(ls "$one"/checkpoint_*.h5 2>/dev/null)
    [ -n "$c" ] && "$TESTBIN/check_checkpoint" "$c" >/dev/null 2>&1 || { echo "a stem without a valid checkpoint"; return; }
    echo one
}
stem_part() {
    mkdir -p "$W/solver"
    # solver_part's reference, or one made here: a stale one (another build) differs in its code_version
    if [ -z "${SOLVER_REF_MADE:-}" ]; then
        rm -rf "$W/solver/ref"
        "$SOLVE" "${CASE[@]}" --out "$W/solver/ref" 2>"$W/solver/ref.err" || { say "stem: the reference run failed  FAIL"; fail=1; return; }
    fi
    local base=$W/solver/stem d i n st why left ok=0 nf=0 glob='*/solver/stem.*.stems/*'
    rm -rf "$base".*
    with_shim "$glob" 0 "$base.count" "$SOLVE" "${CASE[@]}" --out "$base.count" --stem-dir "$base.count.stems" \
        --stem-box "$STEM_BOX" 2>"$base.count.err" || { say "stem: the counting run failed: $(tail -1 "$base.count.err")  FAIL"; fail=1; return; }
    n=$(calls_of "$base.count")
    [ "$n" -gt 0 ] && [ "$(stem_left "$base.count.stems")" = one ] ||
        { say "stem: the counting run published no stem ($n write calls in its folder)  FAIL"; fail=1; return; }
    local idx; idx=$(sample "$n" | tr '\n' ' ')
    for i in $idx; do
        d=$base.$i
        with_shim "$glob" "$i" "$d" "$SOLVE" "${CASE[@]}" --out "$d" --stem-dir "$d.stems" --stem-box "$STEM_BOX" 2>"$d.err"; st=$?
        why=""
        [ "$(failed_of "$d")" -eq 1 ] || why+="call $i not reached; "
        grep -qE "Sanitizer|runtime error:" "$d.err" && why+="sanitizer report; "
        [ $st -eq 0 ] || why+="exit $st (expected 0); "
        local df; df=$(same_run "$d"); [ -n "$df" ] && why+="differs: $df; "
        left=$(stem_left "$d.stems")
        case $left in none | one) ;; *) why+="$left; " ;; esac
        # no stem: a warning says why. A stem: the failed call was the fsync of a folder
        # (the staging folder's, by checkpoint_write), whose status dfsph ignores
        # everywhere (fileutil.h): the rename is done, and a stem lost at a power cut
        # is no stem or one its seal refuses (from t = 0 either way)
        local warned=0
        grep -q "^dfsph-solve: warning: the stem is not published: " "$d.err" && warned=1
        case $left/$warned/$(failed_call "$d") in
        none/1/* | "one/0/fsync "*.tmp.*) ;;
        none/* | one/*) why+="$left stem, warning $warned after $(failed_call "$d"); " ;;
        esac
        # a second run of the key, from the stem if there is one
        "$SOLVE" "${CASE[@]}" --out "$d.next" --stem-dir "$d.stems" --stem-box "$STEM_BOX" 2>"$d.next.err" ||
            why+="the next run failed: $(tail -1 "$d.next.err"); "
        local from=t0
        grep -q "^dfsph-solve: starting from the stem " "$d.next.err" && from=stem
        [ "$from/$left" = stem/one ] || [ "$from/$left" = t0/none ] || why+="the next run started from $from with $left stem; "
        df=$(same_end "$d.next"); [ -n "$df" ] && why+="the next run differs: $df; "
        if [ -z "$why" ]; then
            say "stem call $i ($(failed_call "$d")): exit 0$([ $warned = 1 ] && echo " with a warning"), same results; $left stem left, the next run from ${from/t0/t = 0}: same results  ok"
        else
            say "stem call $i ($(failed_call "$d")): $why FAIL"; ok=1
        fi
        nf=$((nf + 1))
    done
    say "== stem publish: $n calls ($(kinds "$base.count")), $nf failed in turn (calls $idx)$([ $ok -eq 0 ] && echo "  ok" || echo "  FAIL")"
    [ $ok -eq 0 ] || fail=1
    stem_branch_file
}
# The branched run's own record RUN_DIR/stem (which stem it started from) is part of
# its results: its write failing is exit 1 naming it, and a rerun (--resume, as the
# sweep reruns) starts from the stem again and ends in the undisturbed results.
stem_branch_file() {
    local stems=$W/solver/stem.count.stems base=$W/solver/stem_file d i st why glob='*/solver/stem_file.*/stem*'
    rm -rf "$base".*
    for i in 1 3; do
        d=$base.$i
        with_shim "$glob" "$i" "$d" "$SOLVE" "${CASE[@]}" --out "$d" --stem-dir "$stems" --stem-box "$STEM_BOX" 2>"$d.err"; st=$?
        why=""
        [ "$(failed_of "$d")" -eq 1 ] || why+="call $i not reached; "
        grep -qE "Sanitizer|runtime error:" "$d.err" && why+="sanitizer report; "
        [ $st -eq 1 ] || why+="exit $st (expected 1); "
        local msg; msg=$(grep -m1 "^dfsph-solve: cannot write .*/stem: " "$d.err" | sed "s|$W/||g" | cut -c14-140)
        [ -n "$msg" ] || why+="no message naming the stem file; "
        ls "$d"/*.tmp >/dev/null 2>&1 && why+=" left $(cd "$d" && ls *.tmp)"
        "$SOLVE" "${CASE[@]}" --out "$d" --resume --stem-dir "$stems" --stem-box "$STEM_BOX" 2>"$d.resume.err" ||
            why+=" the rerun failed: $(tail -1 "$d.resume.err")"
        grep -q "^dfsph-solve: starting from the stem " "$d.resume.err" || why+=" the rerun did not start from the stem"
        [ -s "$d/stem" ] || why+=" no $d/stem after the rerun"
        local df; df=$(same_end "$d"); [ -n "$df" ] && why+=" after the rerun, differs: $df"
        verdict "the branched run's stem file, call $i ($(failed_call "$d"))" "$why" \
            "exit 1 \"$msg\"; rerun from the stem: same results"
    done
}

# ------------------------------------------------------------------ dfsph-sweep
CASES="F H0 H2"
write_study() {
    cat >"$W/sweep/faults_tiny.cfg" <<'EOF'
# tests/faults.sh: configs/studies/test_tiny.cfg made shorter and coarser (3 cases of 0.04 s)
scene = "flume";
description = "fault injection study";
set = [ "time.end=0.04", "numerics.integrator=\"rk4_rkl2\"", "checkpoint.interval=0.02",
        "output.interval=0.02", "resolution.dx=0.02" ];
axes = (
  { name = "hc_m"; key = "solids.barrier.y0"; column = "hc_m";
    levels = (
      { label = "F";  kind = "free";   set = [ "solids.barrier.enabled=false" ]; },
      { label = "H0"; kind = "closed"; value = 0.0;  },
      { label = "H2"; kind = "open";   value = 0.04; }
    ); }
);
EOF
}
STUDY_FILE() { echo "$W/sweep/faults_tiny.cfg"; }

same_sweep() { # results dir: echo differences from the undisturbed sweep
    local r=$1 c
    for c in $CASES; do
        h5diff -q "$W/sweep/ref/faults_tiny/$c/final.h5" "$r/faults_tiny/$c/final.h5" /particles /particles \
            >/dev/null 2>&1 || echo -n "$c/final.h5 "
        h5diff -q "$W/sweep/ref/faults_tiny/$c/monitors.h5" "$r/faults_tiny/$c/monitors.h5" >/dev/null 2>&1 ||
            echo -n "$c/monitors.h5 "
    done
}
q() { sqlite3 "$1" "$2" 2>&1; }

sweep_part() {
    mkdir -p "$W/sweep"
    write_study
    local S; S=$(STUDY_FILE)
    local base=$W/sweep/db r i n st why msg ok=0 nf=0 glob='*/faults_tiny.db*'
    rm -rf "$W/sweep/ref" "$base"*
    { "$SWEEP" init "$S" --results "$W/sweep/ref" && "$SWEEP" run "$S" --results "$W/sweep/ref" -j 1 --threads 1; } \
        >"$W/sweep/ref.out" 2>&1 || { say "reference sweep failed: $(tail -3 "$W/sweep/ref.out")  FAIL"; fail=1; return; }
    "$SWEEP" init "$S" --results "$base.count" >/dev/null 2>&1
    with_shim "$glob" 0 "$base.count" "$SWEEP" run "$S" --results "$base.count" -j 1 --threads 1 >"$base.count.out" 2>&1 ||
        { say "database: the counting sweep failed: $(tail -2 "$base.count.out")  FAIL"; fail=1; return; }
    n=$(calls_of "$base.count")
    [ "$n" -gt 0 ] || { say "database: no write calls matched  FAIL"; fail=1; return; }
    local idx; idx=$(sample "$n" | tr '\n' ' ')
    for i in $idx; do
        r=$base.$i
        "$SWEEP" init "$S" --results "$r" >/dev/null 2>&1 || { say "init failed  FAIL"; fail=1; return; }
        with_shim "$glob" "$i" "$r" "$SWEEP" run "$S" --results "$r" -j 1 --threads 1 >"$r.out" 2>"$r.err"; st=$?
        why=""
        [ "$(failed_of "$r")" -eq 1 ] || why="call $i not reached ($(calls_of "$r") calls); "
        why+=$(bad_exit $st "$r.err" "$(failed_file "$r")")
        local db=$r/faults_tiny.db ic states
        ic=$(q "$db" "PRAGMA integrity_check")
        [ "$ic" = ok ] || why+=" integrity_check: $ic"
        states=$(q "$db" "SELECT group_concat(id || ' ' || status, ', ') FROM cases")
        [ "$(q "$db" "SELECT count(*) FROM cases WHERE status NOT IN ('pending', 'running', 'interrupted', 'done')")" = 0 ] ||
            why+=" a case in a wrong state: $states"
        "$SWEEP" run "$S" --results "$r" -j 1 --threads 1 >"$r.rerun" 2>&1; st2=$?
        [ $st2 -eq 0 ] || why+=" the rerun: exit $st2: $(tail -1 "$r.rerun")"
        [ "$(q "$db" "SELECT count(*) FROM cases WHERE status = 'done'")" = 3 ] || why+=" not all done after the rerun"
        [ "$(q "$db" "SELECT sum(attempts) FROM cases")" = "$(q "$db" "SELECT count(*) FROM attempts")" ] ||
            why+=" attempts column and rows disagree"
        [ "$(q "$db" "PRAGMA integrity_check")" = ok ] || why+=" integrity_check after the rerun"
        local df; df=$(same_sweep "$r"); [ -n "$df" ] && why+=" after the rerun, differs: $df"
        msg=$(grep -m1 -E "^dfsph-sweep: " "$r.err" | sed 's/^dfsph-sweep: //' | sed "s|$W/||g" | cut -c1-150)
        if [ -z "$why" ]; then
            say "database call $i ($(failed_call "$r")): exit 1 \"$msg\"; integrity ok; left: $states; rerun: all done once, same results  ok"
        else
            say "database call $i ($(failed_call "$r")): exit $st \"$msg\": $why  FAIL"; ok=1
        fi
        nf=$((nf + 1))
    done
    say "== sweep database: $n calls ($(kinds "$base.count")), $nf failed in turn (calls $idx)$([ $ok -eq 0 ] && echo "  ok" || echo "  FAIL")"
    [ $ok -eq 0 ] || fail=1
}

# dfsph-sweep init: the cases written in one transaction; a failure leaves the
# database without them (or with all of them), and init again makes them
sweep_init_site() {
    local S; S=$(STUDY_FILE)
    local base=$W/sweep/init r i n st why msg ok=0 nf=0 glob='*/faults_tiny.db*'
    local cases_q="SELECT id, status, attempts, overrides, config, seq, preset FROM cases ORDER BY id"
    rm -rf "$base"*
    with_shim "$glob" 0 "$base.count" "$SWEEP" init "$S" --results "$base.count" >"$base.count.out" 2>&1 ||
        { say "init: the counting run failed: $(tail -2 "$base.count.out")  FAIL"; fail=1; return; }
    n=$(calls_of "$base.count")
    local want; want=$(q "$base.count/faults_tiny.db" "$cases_q")
    local idx; idx=$(sample "$n" | tr '\n' ' ')
    for i in $idx; do
        r=$base.$i
        with_shim "$glob" "$i" "$r" "$SWEEP" init "$S" --results "$r" >"$r.out" 2>"$r.err"; st=$?
        why=""
        [ "$(failed_of "$r")" -eq 1 ] || why="call $i not reached ($(calls_of "$r") calls); "
        why+=$(bad_exit $st "$r.err" "$(failed_file "$r")")
        local db=$r/faults_tiny.db ic left
        if [ -f "$db" ]; then
            ic=$(q "$db" "PRAGMA integrity_check")
            [ "$ic" = ok ] || why+=" integrity_check: $ic"
            if [ "$(q "$db" "SELECT count(*) FROM sqlite_master WHERE name = 'cases'")" = 1 ]; then
                left="$(q "$db" "SELECT count(*) FROM cases") cases, integrity ok"
            else
                left="a database without tables, integrity ok"
            fi
        else
            left="no database"
        fi
        "$SWEEP" init "$S" --results "$r" >"$r.rerun" 2>&1 || why+=" init again: $(tail -1 "$r.rerun")"
        [ "$(q "$db" "$cases_q")" = "$want" ] || why+=" the cases differ from an undisturbed init"
        msg=$(grep -m1 -E "^dfsph-sweep: " "$r.err" | sed 's/^dfsph-sweep: //' | sed "s|$W/||g" | cut -c1-150)
        if [ -z "$why" ]; then
            say "init call $i ($(failed_call "$r")): exit 1 \"$msg\"; left: $left; init again: the same cases  ok"
        else
            say "init call $i ($(failed_call "$r")): exit $st \"$msg\": $why  FAIL"; ok=1
        fi
        nf=$((nf + 1))
    done
    say "== sweep init database: $n calls ($(kinds "$base.count")), $nf failed in turn (calls $idx)$([ $ok -eq 0 ] && echo "  ok" || echo "  FAIL")"
    [ $ok -eq 0 ] || fail=1
}

# The driver's other files, a short write and a full disk, each on the same study.
# sweep_after R ST: the checks after a sweep whose driver met the fault (the run's
# stdout in R.out, stderr in R.err, the shim's files R.trace, R.report): exit 0, or 1
# with a message naming the file; no sanitizer report; PRAGMA integrity_check ok; no
# case failed because of it; no *.tmp left. Then `dfsph-sweep run` again, without the
# fault and with the local launcher: exit 0, every case done, attempts rows =
# attempts, and each case's results those of the undisturbed sweep. The problems go
# to WHY (global; empty if none), the states the fault left to LEFT.
sweep_after() {
    local r=$1 st=$2 db=$1/faults_tiny.db why="" ic st2
    grep -qE "Sanitizer|runtime error:" "$r.err" && why+="sanitizer report; "
    [ "$st" -eq 0 ] || why+=$(bad_exit "$st" "$r.err" "$(failed_file "$r")")
    ic=$(q "$db" "PRAGMA integrity_check")
    [ "$ic" = ok ] || why+=" integrity_check: $ic;"
    LEFT=$(q "$db" "SELECT group_concat(id || ' ' || status, ', ') FROM cases")
    [ "$(q "$db" "SELECT count(*) FROM cases WHERE status NOT IN ('pending', 'running', 'interrupted', 'done')")" = 0 ] ||
        why+=" a case in a wrong state: $LEFT;"
    [ -z "$(find "$r" -name '*.tmp')" ] || why+=" left $(find "$r" -name '*.tmp' -printf '%f ');"
    "$SWEEP" run "$(STUDY_FILE)" --results "$r" -j 1 --threads 1 >"$r.rerun" 2>&1; st2=$?
    [ $st2 -eq 0 ] || why+=" the rerun: exit $st2: $(tail -1 "$r.rerun");"
    [ "$(q "$db" "SELECT count(*) FROM cases WHERE status = 'done'")" = 3 ] || why+=" not all done after the rerun;"
    [ "$(q "$db" "SELECT sum(attempts) FROM cases")" = "$(q "$db" "SELECT count(*) FROM attempts")" ] ||
        why+=" attempts column and rows disagree;"
    [ "$(q "$db" "PRAGMA integrity_check")" = ok ] || why+=" integrity_check after the rerun;"
    local df; df=$(same_sweep "$r"); [ -n "$df" ] && why+=" after the rerun, differs: $df"
    WHY=$why
}
# sweep_fault TAG GLOB FAIL WANT [ENV=VALUE...] -- [dfsph-sweep run options]: init a
# fresh results directory W/sweep/TAG.FAIL, run the sweep with the shim failing call
# FAIL of GLOB's files (WANT: a pattern of the call it must be, as failed_call prints
# it), check (sweep_after), and print the verdict
sweep_fault() {
    local tag=$1 glob=$2 n=$3 want=$4; shift 4
    local envs=() r
    while [ $# -gt 0 ] && [ "$1" != -- ]; do envs+=("$1"); shift; done
    shift
    r=$W/sweep/$tag.$n
    rm -rf "$r"*
    "$SWEEP" init "$(STUDY_FILE)" --results "$r" >/dev/null 2>&1 || { say "$tag: init failed  FAIL"; fail=1; return; }
    env ${envs[@]+"${envs[@]}"} LD_PRELOAD=$PRELOAD FAULTSHIM_PATH=$glob FAULTSHIM_FAIL=$n FAULTSHIM_TRACE=$r.trace \
        FAULTSHIM_REPORT=$r.report "$SWEEP" run "$(STUDY_FILE)" --results "$r" --threads 1 "$@" >"$r.out" 2>"$r.err"
    local st=$? why="" msg
    [ "$(failed_of "$r")" -ge 1 ] || why+="call $n not reached ($(calls_of "$r") calls); "
    [[ $(failed_call "$r") == $want ]] || why+="call $n is not '$want'; "
    sweep_after "$r" $st
    why+=$WHY
    msg=$(grep -m1 -E "^dfsph-sweep: (cannot|DB|.*disk)" "$r.err" | sed 's/^dfsph-sweep: //' | sed "s|$W/||g" | cut -c1-130)
    verdict "$tag call $n ($(failed_call "$r"))" "$why" "exit $st${msg:+ \"$msg\"}; left: $LEFT; rerun: all done once, same results"
}
# sweep_count TAG GLOB [ENV=VALUE...] -- [options]: an undisturbed sweep with the shim
# counting (W/sweep/TAG.count.trace, .report)
sweep_count() {
    local tag=$1 glob=$2; shift 2
    local envs=() r=$W/sweep/$tag.count
    while [ $# -gt 0 ] && [ "$1" != -- ]; do envs+=("$1"); shift; done
    shift
    rm -rf "$r"*
    "$SWEEP" init "$(STUDY_FILE)" --results "$r" >/dev/null 2>&1
    env ${envs[@]+"${envs[@]}"} LD_PRELOAD=$PRELOAD FAULTSHIM_PATH=$glob FAULTSHIM_FAIL=0 FAULTSHIM_TRACE=$r.trace \
        FAULTSHIM_REPORT=$r.report "$SWEEP" run "$(STUDY_FILE)" --results "$r" --threads 1 "$@" >"$r.out" 2>&1
}

sweep_files() {
    local i
    # the local launcher's case.cfg and solver.log lines (the driver's calls only: the
    # solvers it starts inherit the shim, and write solver.log too). Per case: case.cfg
    # written atomically, the start line, the solver's run, the end line. Failed: the
    # first case's case.cfg rename (exit 1, the case left interrupted; a failed start
    # line takes the same path) and its end line (a log line lost: exit 0)
    local only_sweep=FAULTSHIM_EXE=*/dfsph-sweep files='*/solver.log|*/case.cfg*'
    sweep_count files "$files" $only_sweep -- -j 1
    i=$(nth_call "$W/sweep/files.count" rename 1)
    sweep_fault files "$files" "${i:-0}" "rename case.cfg" $only_sweep -- -j 1
    i=$(nth_call "$W/sweep/files.count" write 2 'solver[.]log$')
    sweep_fault files "$files" "${i:-0}" "write solver.log" $only_sweep -- -j 1
    # the Slurm launcher's manifest and task script (RUNS/slurm/submit-K.cases, .sh, in
    # that order, by the same write_file_atomic), before sbatch: stand-ins for sbatch,
    # squeue and scancel that fail (no cluster needed); the manifest's first call fails.
    # The rerun: the local launcher.
    local fake=$W/sweep/fakeslurm p
    mkdir -p "$fake"
    for p in sbatch squeue scancel; do
        printf '#!/bin/sh\necho "%s: a stand-in of tests/faults.sh: no cluster" >&2\nexit 1\n' $p >"$fake/$p"
        chmod +x "$fake/$p"
    done
    sweep_fault slurm '*/slurm/submit-*' 1 "* submit-*.cases.tmp" "PATH=$fake:$PATH" $only_sweep -- \
        --launcher slurm --solver "$(cd "$(dirname "$SOLVE")" && pwd)/$(basename "$SOLVE")"
    # the database: a short pwrite of the write-ahead log (SQLite writes the rest), and
    # a full disk from the middle of the run on (the driver's calls: its solvers are
    # not stopped by it), indices from the sweep part's counting run
    local dbc=$W/sweep/db.count k
    [ -f "$dbc.trace" ] || { say "database: no counting trace from the sweep part  FAIL"; fail=1; return; }
    k=$(awk '$2 == "pwrite64" { n++ } END { print int((n + 1) / 2) }' "$dbc.trace")
    i=$(nth_call "$dbc" pwrite64 "$k")
    [ -n "$i" ] || { say "database: no pwrite64 in the counting trace  FAIL"; fail=1; return; }
    sweep_fault short '*/faults_tiny.db*' "$i" "pwrite64 (short) *" FAULTSHIM_SHORT=1 -- -j 1
    i=$(( $(calls_of "$dbc") / 2 ))
    sweep_fault full '*/faults_tiny.db*' "$i+" "*" $only_sweep -- -j 1
}

# ------------------------------------------------------------------ dfsph-post
post_dump() { sqlite3 "$1" .dump 2>&1 | grep -v "created_at\|post_info" ; }

post_run() { # dir [shim args]: dfsph-post on a fresh copy of the reference database
    local d=$1; shift
    mkdir -p "$d/tables" "$d/reports"
    sqlite3 "$W/sweep/ref/faults_tiny.db" ".backup '$d/faults_tiny.db'"
    "$@" "$POST" "$d/faults_tiny.db" --root / --tables "$d/tables" --reports "$d/reports" --no-figures --quiet
}

post_site() { # site glob
    local site=$1 glob=$2
    local base=$W/post/$site i n st why msg ok=0 nf=0 was
    post_run "$base.count" with_shim "$glob" 0 "$base.count" 2>"$base.count.err" ||
        { say "post $site: the counting run failed  FAIL"; fail=1; return; }
    n=$(calls_of "$base.count")
    [ "$n" -gt 0 ] || { say "post $site: no write calls matched  FAIL"; fail=1; return; }
    local idx; idx=$(sample "$n" | tr '\n' ' ')
    for i in $idx; do
        local d=$base.$i
        mkdir -p "$d"
        sqlite3 "$W/sweep/ref/faults_tiny.db" ".backup '$d/before.db'"
        post_run "$d" with_shim "$glob" "$i" "$d" 2>"$d.err"; st=$?
        why=""
        [ "$(failed_of "$d")" -eq 1 ] || why="call $i not reached ($(calls_of "$d") calls); "
        why+=$(bad_exit $st "$d.err" "$(failed_file "$d")")
        local ic; ic=$(q "$d/faults_tiny.db" "PRAGMA integrity_check")
        [ "$ic" = ok ] || why+=" integrity_check: $ic"
        # the database is as before, or as after a whole run: never half written
        local now; now=$(post_dump "$d/faults_tiny.db")
        if [ "$now" = "$(post_dump "$d/before.db")" ]; then was="database as before"
        elif [ "$now" = "$(post_dump "$W/post/ref/faults_tiny.db")" ]; then was="database as after a whole run"
        else why+=" the database is neither as before nor as after a whole run"; fi
        "$POST" "$d/faults_tiny.db" --root / --tables "$d/tables" --reports "$d/reports" --no-figures --quiet \
            2>"$d.rerun" || why+=" the rerun failed: $(tail -1 "$d.rerun")"
        cmp -s "$W/post/ref/tables/table2.csv" "$d/tables/table2.csv" && cmp -s "$W/post/ref/tables/table2.md" "$d/tables/table2.md" ||
            why+=" table2 differs after the rerun"
        [ "$(post_dump "$d/faults_tiny.db")" = "$(post_dump "$W/post/ref/faults_tiny.db")" ] || why+=" database differs after the rerun"
        ls "$d"/tables/*.tmp >/dev/null 2>&1 && why+=" left a .tmp"
        msg=$(grep -m1 -E "^dfsph-post: " "$d.err" | sed 's/^dfsph-post: //' | sed "s|$W/||g" | cut -c1-150)
        if [ -z "$why" ]; then
            say "post $site call $i ($(failed_call "$d")): exit 1 \"$msg\"; integrity ok, $was; rerun: same tables and database  ok"
        else
            say "post $site call $i ($(failed_call "$d")): exit $st \"$msg\": $why  FAIL"; ok=1
        fi
        nf=$((nf + 1))
    done
    say "== post $site: $n calls ($(kinds "$base.count")), $nf failed in turn (calls $idx)$([ $ok -eq 0 ] && echo "  ok" || echo "  FAIL")"
    [ $ok -eq 0 ] || fail=1
}

# dfsph-sweep import: the undisturbed sweep's runs adopted by a second database of the
# same study; every write of the import (the copies, their `imported` files, the
# renames, the database) fails in turn. Left: exit 1 naming the file, integrity ok, no
# case but done or pending, no RUN_DIR.import once a rerun of the import (without the
# fault) has exited 0; then every case done with the bytes of the undisturbed sweep.
sweep_import_site() {
    local S; S=$(STUDY_FILE)
    local src=$W/sweep/ref/faults_tiny.db base=$W/sweep/import r i n st why msg ok=0 nf=0
    [ -f "$src" ] || { say "import: needs the sweep part's reference  FAIL"; fail=1; return; }
    rm -rf "$base"*
    "$SWEEP" init "$S" --results "$base.count" >/dev/null 2>&1 || { say "import: init failed  FAIL"; fail=1; return; }
    with_shim "*/sweep/import.count/*" 0 "$base.count" "$SWEEP" import "$base.count/faults_tiny.db" "$src" \
        >"$base.count.out" 2>&1 || { say "import: the counting run failed: $(tail -2 "$base.count.out")  FAIL"; fail=1; return; }
    n=$(calls_of "$base.count")
    local idx; idx=$(sample "$n" | tr '\n' ' ')
    for i in $idx; do
        r=$base.$i
        "$SWEEP" init "$S" --results "$r" >/dev/null 2>&1 || { say "import: init failed  FAIL"; fail=1; return; }
        with_shim "*/sweep/import.$i/*" "$i" "$r" "$SWEEP" import "$r/faults_tiny.db" "$src" >"$r.out" 2>"$r.err"; st=$?
        why=""
        [ "$(failed_of "$r")" -eq 1 ] || why="call $i not reached ($(calls_of "$r") calls); "
        why+=$(bad_exit $st "$r.err" "$(failed_file "$r")")
        local db=$r/faults_tiny.db ic left
        ic=$(q "$db" "PRAGMA integrity_check")
        [ "$ic" = ok ] || why+=" integrity_check: $ic"
        left=$(q "$db" "SELECT group_concat(id || ' ' || status, ', ') FROM (SELECT id, status FROM cases ORDER BY seq)")
        [ -z "$(q "$db" "SELECT id FROM cases WHERE status NOT IN ('done', 'pending')")" ] || why+=" a case neither done nor pending;"
        "$SWEEP" import "$db" "$src" >"$r.rerun" 2>&1 || why+=" import again: $(tail -1 "$r.rerun")"
        [ "$(q "$db" "SELECT count(*) FROM cases WHERE status = 'done'")" = 3 ] || why+=" not every case done after the rerun;"
        ls -d "$r"/faults_tiny/*.import >/dev/null 2>&1 && why+=" a RUN_DIR.import left;"
        local c
        for c in F H0 H2; do
            cmp -s "$W/sweep/ref/faults_tiny/$c/final.h5" "$r/faults_tiny/$c/final.h5" || why+=" $c/final.h5 differs;"
        done
        msg=$(grep -m1 -E "^dfsph-sweep: " "$r.err" | sed 's/^dfsph-sweep: //' | sed "s|$W/||g" | cut -c1-150)
        if [ -z "$why" ]; then
            say "import call $i ($(failed_call "$r")): exit 1 \"$msg\"; left: $left; import again: all done, the same bytes  ok"
        else
            say "import call $i ($(failed_call "$r")): exit $st \"$msg\": $why  FAIL"; ok=1
        fi
        nf=$((nf + 1))
    done
    say "== sweep import: $n calls ($(kinds "$base.count")), $nf failed in turn (calls $idx)$([ $ok -eq 0 ] && echo "  ok" || echo "  FAIL")"
    [ $ok -eq 0 ] || fail=1
}

post_part() {
    [ -f "$W/sweep/ref/faults_tiny.db" ] || { say "post: needs the sweep part's reference  FAIL"; fail=1; return; }
    mkdir -p "$W/post"; rm -rf "$W/post/"*
    post_run "$W/post/ref" 2>"$W/post/ref.err" || { say "post: the undisturbed run failed: $(tail -1 "$W/post/ref.err")  FAIL"; fail=1; return; }
    post_site database '*/faults_tiny.db*'
    post_site tables '*/tables/table2.*'
}

for p in "${PARTS[@]}"; do
    case $p in
    solver) solver_part ;;
    stem) stem_part ;;
    sweep) sweep_part; sweep_init_site; sweep_import_site; sweep_files ;;
    sweep_init) mkdir -p "$W/sweep"; write_study; sweep_init_site ;;
    sweep_import)
        mkdir -p "$W/sweep"; write_study
        [ -f "$W/sweep/ref/faults_tiny/H2/final.h5" ] ||
            { "$SWEEP" init "$(STUDY_FILE)" --results "$W/sweep/ref" && "$SWEEP" run "$(STUDY_FILE)" --results "$W/sweep/ref" \
                -j 1 --threads 1; } >"$W/sweep/ref.out" 2>&1 || { say "reference sweep failed  FAIL"; exit 1; }
        sweep_import_site ;;
    post) post_part ;;
    *) say "unknown part $p"; exit 2 ;;
    esac
done
exit $fail
