#!/usr/bin/env bash
# Tests of dfsph-sweep (issue 4), on the tiny study configs/studies/test_tiny.cfg: the
# flume with 3 cases (F: free flow at dx = 2 cm; H0, H2: dx = 1 cm), end time
# 0.15 s, checkpoints every 0.02 s of simulated time.
#
#   sweep.sh BIN WORKDIR input       bad study files, presets, command lines: exit 2 naming file, line,
#                                    key, nothing written; the test program's 21 cases; init is
#                                    idempotent, a changed preset is refused unless --force, a changed
#                                    matrix adds cases and keeps (never deletes) the removed ones
#   sweep.sh BIN WORKDIR kill        SIGKILL the driver (and at times its solvers too) at random moments,
#                                    rerun, repeat: every case done exactly once, the same bytes as an
#                                    uninterrupted sweep, PRAGMA integrity_check ok
#   sweep.sh BIN WORKDIR term        SIGTERM / SIGINT to the driver: forwarded, the runs checkpoint,
#                                    exit 75, cases interrupted; the next run resumes them
#   sweep.sh BIN WORKDIR concurrent  two drivers on one database at once: no case runs twice
#   sweep.sh BIN WORKDIR failed      a case the solver refuses (bad override) and one that blows up are
#                                    failed with the solver's message, the others finish; --retries
#   sweep.sh BIN WORKDIR stale       a 'running' case whose driver pid now names another process is
#                                    resumed; one whose directory a solver still holds is waited for
#   sweep.sh BIN WORKDIR import      the done runs of one study adopted by another (import): the cases
#                                    of the same resolved configuration done with the same bytes and
#                                    attempts, the others pending and run by `run`; a second import
#                                    changes nothing; a killed import's leftovers recovered; a foreign
#                                    run directory left alone; bad arguments exit 2
#   sweep.sh BIN WORKDIR stem        a study with a stem box: the free flow publishes the approach flow,
#                                    the dams start from it and end in the bytes of their runs from
#                                    t = 0; init stores the box
#   sweep.sh BIN WORKDIR widen       nothing left to start and a core idle: the last run checkpoints and
#                                    resumes with 2 threads, in the bytes of a 1-thread run from t = 0;
#                                    --no-widen keeps it at 1, and so do steps shorter than DFSPH_SWEEP_WIDEN_STEP
#   sweep.sh BIN WORKDIR slurm       --launcher slurm against a real single-node Slurm started for the
#                                    test (tests/slurm_local.sh): bad options; a sweep as a job array,
#                                    one task scancelled mid-run, resubmitted: every case done exactly
#                                    once, the same bytes as the local sweep. Exit 77 (skip) if Slurm
#                                    cannot start here.
set -u
BIN=$1; W=$2; WHAT=$3
SWEEP="$BIN/dfsph-sweep"
STUDY=configs/studies/test_tiny.cfg
CASES="F H0 H2"
END=0.15
mkdir -p "$W"

say() { echo "  $*"; }
check() { # check DESCRIPTION COMMAND...: run the command, print ok/FAIL, count failures
    local what=$1; shift
    if "$@"; then say "$what  ok"; else say "$what  FAIL"; fail=$((fail + 1)); fi
}
fail=0

# a sweep of the tiny study that nothing interrupts
reference() {
    [ -f "$W/ref/test_tiny/H2/final.h5" ] && return 0
    rm -rf "$W/ref"
    "$SWEEP" init "$STUDY" --results "$W/ref" >/dev/null &&
        "$SWEEP" run "$STUDY" --results "$W/ref" -j 2 >"$W/ref.out" 2>&1 ||
        { say "reference sweep failed:"; cat "$W/ref.out"; exit 1; }
}

same_as_reference() { # results directory
    local r=$1 ok=0
    for c in $CASES; do
        if h5diff -q "$W/ref/test_tiny/$c/final.h5" "$r/test_tiny/$c/final.h5" /particles /particles &&
            h5diff -q "$W/ref/test_tiny/$c/monitors.h5" "$r/test_tiny/$c/monitors.h5"; then :; else
            say "$c: final.h5 /particles or monitors.h5 differ from the uninterrupted sweep  FAIL"; ok=1
        fi
    done
    [ $ok -eq 0 ] && say "final.h5 /particles and monitors.h5 of $CASES identical to the uninterrupted sweep  ok"
    return $ok
}

integrity() { # database
    local r; r=$(sqlite3 "$1" "PRAGMA integrity_check")
    say "PRAGMA integrity_check: $r"
    [ "$r" = ok ]
}

# Per case: starts of the solver and how they began, and how many of them ran to
# the end: a run that reached t = END prints its forced last progress line
# "t = END / END s" immediately before its summary line ("N steps, ...").
completions() { # solver.log
    awk -v e="$(printf 't = %.5f / %g s' $END $END)" \
        'index(prev, e) == 1 && / steps, .* evaluations/ { n++ } { prev = $0 } END { print n + 0 }' "$1"
}
count() { grep -c -- "$1" "$2"; } # count PATTERN FILE (0 if none)

# every case of results directory r is done, exactly once; the log agrees with the database
done_once() {
    local r=$1 db=$1/test_tiny.db ok=0 c log att rows heads comp
    for c in $CASES; do
        log=$r/test_tiny/$c/solver.log
        att=$(sqlite3 "$db" "SELECT attempts FROM cases WHERE id = '$c' AND status = 'done'")
        rows=$(sqlite3 "$db" "SELECT count(*) FROM attempts WHERE case_id = '$c'")
        # attempts the log names: by the start line, or, for a driver killed between its
        # claim in the database and that line, by the next driver's "is gone" line
        heads=$(sed -n "s/^=== dfsph-sweep: case $c attempt \([0-9]*\)[ :].*/\1/p" "$log" | sort -u | wc -l)
        comp=$(completions "$log")
        say "$c: status $(sqlite3 "$db" "SELECT status FROM cases WHERE id = '$c'"), $heads attempts in the log" \
            "($(count 'starting from t = 0' "$log") from t = 0, $(count 'resuming from' "$log") resumed," \
            "$(count 'nothing to do' "$log") finding it finished), $comp ran to t = $END"
        if [ -z "$att" ] || [ "$att" != "$heads" ] || [ "$rows" != "$heads" ] || [ "$comp" != 1 ]; then
            say "$c: wanted done, attempts ($att) = attempts rows ($rows) = attempts in the log ($heads), 1 run to the end  FAIL"
            ok=1
        fi
    done
    return $ok
}

# the driver in the background, in its own process group (so that the group can be
# killed: a power cut); its pid in DRIVER
start_driver() { # results-dir output-file [args]
    local r=$1 out=$2; shift 2
    setsid "$SWEEP" run "$STUDY" --results "$r" "$@" >>"$out" 2>&1 &
    DRIVER=$!
}

checkpoints() { ls "$1"/test_tiny/*/checkpoint_*.h5 2>/dev/null | sort; }

wait_checkpoints() { # results-dir driver-pid n: wait until the runs wrote n new checkpoints
    # (progress, not wall time: how long the runs take differs severalfold between machines)
    local r=$1 pid=$2 n=$3 before seen i
    before=$(checkpoints "$r"); seen=$before
    for i in $(seq 1200); do
        # the union of what each look saw: the solver keeps only the newest few
        seen=$(printf '%s\n%s\n' "$seen" "$(checkpoints "$r")" | sort -u)
        [ "$(comm -13 <(echo "$before") <(echo "$seen") | grep -c .)" -ge "$n" ] && return 0
        kill -0 "$pid" 2>/dev/null || return 1
        sleep 0.05
    done
    return 1
}

no_solvers_left() { # results directory: no dfsph-solve runs in it any more
    local n; n=$(pgrep -f -- "--out $1/" | wc -l)
    [ "$n" -eq 0 ] || { say "$n solvers still running in $1"; return 1; }
}

case $WHAT in
input)
    d=$W/input; rm -rf "$d"; mkdir -p "$d/bad"
    : >"$d/catalogue.tsv"  # name, exit status, first line of the message (docs/bad-inputs.md)
    # expect_error NAME PATTERN... -- ARGS: exit 2 and every pattern in the message
    expect_error() {
        local name=$1; shift
        local pats=()
        while [ "$1" != "--" ]; do pats+=("$1"); shift; done
        shift
        local out rc ok=1
        out=$("$SWEEP" "$@" 2>&1); rc=$?
        [ $rc -eq 2 ] || ok=0
        for p in "${pats[@]}"; do grep -qF -- "$p" <<<"$out" || ok=0; done
        printf 'dfsph-sweep %s\t%s\t%s\n' "$name" "$rc" "$(head -n1 <<<"$out")" >>"$d/catalogue.tsv"
        if [ $ok -eq 1 ]; then
            printf '  %-40s exit %d: %s\n' "$name" $rc "$(head -n1 <<<"$out" | cut -c1-150)"
        else
            printf '  %-40s exit %d  FAIL (wanted exit 2 and: %s)\n      got: %s\n' "$name" $rc "${pats[*]}" "$out"
            fail=$((fail + 1))
        fi
    }
    # variants of the tiny study with one mistake each; L: the line of the mistake
    bad() { # name sed-expression: writes $d/bad/NAME.cfg, sets L to the first changed line
        sed "$2" $STUDY >"$d/bad/$1.cfg"
        L=$(diff <(cat $STUDY) "$d/bad/$1.cfg" | grep -m1 -o '^[0-9]*' )
    }
    bad syntax 's/scene = "flume";/scene = = "flume";/'
    expect_error "syntax error" "bad/syntax.cfg:" "syntax error" -- init "$d/bad/syntax.cfg" --results "$d/r"
    bad unknown 's/^scene = /scenery = /'
    expect_error "unknown top-level key" "bad/unknown.cfg:$L" "key 'scenery'" "unknown key" -- init "$d/bad/unknown.cfg" --results "$d/r"
    bad lable 's/{ label = "H0"/{ lable = "H0"/'
    expect_error "unknown key in a level" "bad/lable.cfg:$L" "key 'axes[0].levels[1].lable'" -- init "$d/bad/lable.cfg" --results "$d/r"
    bad report 's/^scene = "flume";/scene = "flume"; report = { snapshot_cases = [ 1 ]; };/'
    expect_error "report.snapshot_cases not case ids" "bad/report.cfg:$L" "key 'report.snapshot_cases'" "not a string" -- init "$d/bad/report.cfg" --results "$d/r"
    bad stembox 's/^scene = "flume";/scene = "flume"; stem = { box = [ 1.65, 1.6, 0.0, 1.0 ]; };/'
    expect_error "stem.box with x0 > x1" "bad/stembox.cfg:$L" "key 'stem.box'" "x0 < x1" -- init "$d/bad/stembox.cfg" --results "$d/r"
    bad stem3 's/^scene = "flume";/scene = "flume"; stem = { box = [ 1.6, 1.65, 0.0 ]; };/'
    expect_error "stem.box of three numbers" "bad/stem3.cfg:$L" "key 'stem.box'" "four numbers" -- init "$d/bad/stem3.cfg" --results "$d/r"
    bad stemkey 's/^scene = "flume";/scene = "flume"; stem = { boxes = [ 1.6, 1.65, 0.0, 1.0 ]; };/'
    expect_error "stem without box" "bad/stemkey.cfg:$L" "key 'stem.boxes'" -- init "$d/bad/stemkey.cfg" --results "$d/r"
    bad kind 's/kind = "closed"/kind = "shut"/'
    expect_error "kind not one of the three" "bad/kind.cfg:$L" "key 'axes[0].levels[1].kind'" "not one of" -- init "$d/bad/kind.cfg" --results "$d/r"
    bad noeq 's/"time.end=0.15"/"time.end 0.15"/'
    expect_error "override without =" "bad/noeq.cfg:$L" "key 'set[0]'" "key=value" -- init "$d/bad/noeq.cfg" --results "$d/r"
    bad dup 's/label = "H2"/label = "H0"/'
    expect_error "two levels with one label" "bad/dup.cfg:$L" "label 'H0'" -- init "$d/bad/dup.cfg" --results "$d/r"
    bad novalue 's/key = "solids.barrier.y0"; //'
    expect_error "a level value without a key" "bad/novalue.cfg:" "key 'axes[0].levels[1].value'" -- init "$d/bad/novalue.cfg" --results "$d/r"
    bad noscene 's/^scene = "flume";//'
    expect_error "no scene" "bad/noscene.cfg" "key 'scene'" "missing" -- init "$d/bad/noscene.cfg" --results "$d/r"
    bad column 's/column = "hc_m"/column = "height"/'
    expect_error "unknown column" "bad/column.cfg:$L" "key 'axes[0].column'" -- init "$d/bad/column.cfg" --results "$d/r"
    bad scene 's/scene = "flume";/scene = "flumee";/'
    expect_error "no such scene" "bad/scene.cfg:$L" "key 'scene'" "no scene 'flumee'" -- init "$d/bad/scene.cfg" --results "$d/r"
    bad allbad 's/"time.end=0.15"/"time.ending=0.15"/'
    expect_error "the solver refuses every case" "refuses every case" "key 'time.ending'" -- init "$d/bad/allbad.cfg" --results "$d/r"
    printf 'cases = ( { id = "H7"; set = ["time.end=1"]; } );\n' | cat $STUDY - >"$d/bad/case.cfg"
    L=$(wc -l <"$d/bad/case.cfg")
    expect_error "amendment of no case" "bad/case.cfg:$L" "key 'cases[0].id'" "'H7'" -- init "$d/bad/case.cfg" --results "$d/r"
    expect_error "no such study file" "no_such_study.cfg" "cannot open" -- init configs/studies/no_such_study.cfg --results "$d/r"
    expect_error "no such preset" "configs/studies/test_program.cfg:" "key 'presets'" "no preset 'fast'" "quick, paper" -- \
        init test_program fast --results "$d/r"
    sed 's/"resolution.dx=0.01"/"resolution.dx 0.01"/' configs/studies/test_program.cfg >"$d/bad/test_program.cfg"
    L=$(grep -n 'resolution.dx 0.01' "$d/bad/test_program.cfg" | cut -d: -f1)
    expect_error "a bad override in a preset" "bad/test_program.cfg:$L" "key 'presets.quick[0]'" -- \
        init "$d/bad/test_program.cfg" quick --results "$d/r"
    sed 's/^  quick = .*/  quick = "dx";/' configs/studies/test_program.cfg >"$d/bad/test_program.cfg"
    L=$(grep -n 'quick = "dx"' "$d/bad/test_program.cfg" | cut -d: -f1)
    expect_error "a preset that is not a list" "bad/test_program.cfg:$L" "key 'presets.quick'" "list" -- \
        init "$d/bad/test_program.cfg" quick --results "$d/r"
    expect_error "a preset for a study without" "key 'presets'" "no preset 'quick'" -- init "$STUDY" quick --results "$d/r"
    # hostile case ids and labels: nothing may name a directory outside RESULTS/<study>/
    # (issue 9); refused at init with the line and key of the label or id
    bad up 's/{ label = "H0"/{ label = "..\/..\/H0"/'
    expect_error "label escaping results/ (../../H0)" "bad/up.cfg:$L" "key 'axes[0].levels[1].label'" "'../../H0'" -- init "$d/bad/up.cfg" --results "$d/r"
    bad abs 's/{ label = "H0"/{ label = "\/tmp\/H0"/'
    expect_error "absolute label (/tmp/H0)" "bad/abs.cfg:$L" "key 'axes[0].levels[1].label'" -- init "$d/bad/abs.cfg" --results "$d/r"
    bad space 's/{ label = "H0"/{ label = "H 0;rm"/'
    expect_error "label with space and ;" "bad/space.cfg:$L" "key 'axes[0].levels[1].label'" -- init "$d/bad/space.cfg" --results "$d/r"
    bad dots 's/{ label = "F"; /{ label = ".."; /'
    expect_error "label '..' (the id '..')" "bad/dots.cfg:" "key 'axes'" "'..'" "not a case id" -- init "$d/bad/dots.cfg" --results "$d/r"
    bad caseids 's/{ label = "H2"/{ label = "h0"/'
    expect_error "ids differing only in case (H0, h0)" "bad/caseids.cfg:" "key 'axes'" "differ only in case" -- init "$d/bad/caseids.cfg" --results "$d/r"
    bad ctrl 's/"time.end=0.15"/"time.end=0.15\\n--out=\/tmp"/'
    expect_error "override with a newline" "bad/ctrl.cfg:$L" "key 'set[0]'" "control character" -- init "$d/bad/ctrl.cfg" --results "$d/r"
    printf 'scene = "flume";\ncases = ( { id = "../escape"; } );\n' >"$d/bad/idup.cfg"
    expect_error "case id ../escape" "bad/idup.cfg:2" "key 'cases[0].id'" "'../escape'" -- init "$d/bad/idup.cfg" --results "$d/r"
    printf 'scene = "flume";\ncases = ( { id = "/etc"; } );\n' >"$d/bad/idabs.cfg"
    expect_error "case id /etc" "bad/idabs.cfg:2" "key 'cases[0].id'" -- init "$d/bad/idabs.cfg" --results "$d/r"
    printf 'scene = "flume";\ncases = ( { id = "A1"; },\n { id = "a1"; } );\n' >"$d/bad/idcase.cfg"
    expect_error "case ids A1, a1" "bad/idcase.cfg:3" "key 'cases[1].id'" "differ only in case" -- init "$d/bad/idcase.cfg" --results "$d/r"
    printf 'scene = "flume";\ncases = ( { id = "x\\$(id)"; } );\n' >"$d/bad/idshell.cfg"
    expect_error "case id with \$( )" "bad/idshell.cfg:2" "key 'cases[0].id'" -- init "$d/bad/idshell.cfg" --results "$d/r"
    sed 's/H0/..\/x/g' configs/studies/test_tiny.cfg >"$d/bad/up2.cfg"
    mkdir -p "$d/bad/odd name's dir" && cp "$d/bad/up2.cfg" "$d/bad/odd name's dir/"
    expect_error "study in a folder with spaces and quotes" "odd name's dir/up2.cfg:" "label" -- init "$d/bad/odd name's dir/up2.cfg" --results "$d/r"
    expect_error "unknown option" "--bogus" -- run test_tiny --bogus
    expect_error "unknown command" "unknown command" -- rerun test_tiny
    expect_error "-j 0" "-j needs" -- run test_tiny -j 0
    expect_error "run without a database" "no such database" "init" -- run test_tiny --results "$d/r"
    check "nothing written by the refused commands (no $d/r)" test ! -e "$d/r"

    # the test program: 21 cases I15, I15-H0 ... I35-H5 with their overrides and columns
    plan=$("$SWEEP" plan test_program quick)
    ids=$(awk 'NR > 2 { printf "%s ", $1 }' <<<"$plan")
    want="I15 I15-H0 I15-H1 I15-H2 I15-H3 I15-H4 I15-H5 I25 I25-H0 I25-H1 I25-H2 I25-H3 I25-H4 I25-H5 I35 I35-H0 I35-H1 I35-H2 I35-H3 I35-H4 I35-H5 "
    say "test program cases: $ids"
    check "the 21 ids of model.md §6" test "$ids" = "$want"
    line=$(grep '^I25-H2 ' <<<"$plan")
    say "$line"
    check "I25-H2: theta 25, Hc 0.02, open, the quick preset (dx 0.01, rk4_rkl2, cfl 1.5)" \
        grep -qE '^I25-H2 +25 +0.02 +open +resolution.dx=0.01 numerics.integrator="rk4_rkl2" numerics.cfl=1.5 gravity.theta_deg=25 solids.barrier.y0=0.02$' <<<"$line"
    check "I35: free flow (no barrier), no Hc" grep -qE '^I35 +35 +- +free .*solids.barrier.enabled=false$' <<<"$plan"
    check "I15-H0: closed dam, ends once settled" grep -qE '^I15-H0 +15 +0 +closed .*solids.barrier.y0=0 monitors.stop_when_settled=true monitors.settle_ek=1.0e-5$' <<<"$plan"

    # init: idempotent
    db=$d/tp/test_program.db
    out=$("$SWEEP" init test_program quick --results "$d/tp"); rc=$?
    say "init: $out"
    [ $rc -eq 0 ] || { say "init failed  FAIL"; exit 1; }
    check "21 cases, pending, each with its resolved configuration and end time" test \
        "$(sqlite3 "$db" "SELECT count(*) FROM cases WHERE status = 'pending' AND config LIKE '%dx = 0.01;%' AND end_time = 5")" = 21
    check "columns: I25-H2 25|0.02|open, I35 35||free" test \
        "$(sqlite3 "$db" "SELECT theta_deg, hc_m, kind FROM cases WHERE id IN ('I25-H2', 'I35') ORDER BY id")" = $'25.0|0.02|open\n35.0||free'
    sqlite3 "$db" .dump >"$d/dump1"
    out=$("$SWEEP" init test_program quick --results "$d/tp"); rc=$?
    say "again: $out"
    sqlite3 "$db" .dump >"$d/dump2"
    check "init again: exit 0, 21 unchanged, the database byte for byte the same (.dump)" \
        bash -c "[ $rc -eq 0 ] && grep -q '21 unchanged' <<<'$out' && cmp -s '$d/dump1' '$d/dump2'"
    out=$("$SWEEP" init test_program --results "$d/tp"); rc=$?
    check "init without a preset keeps the database's (quick): exit $rc" bash -c "[ $rc -eq 0 ] && grep -q 'preset quick' <<<'$out'"
    # another preset: refused, nothing written
    out=$("$SWEEP" init test_program paper --results "$d/tp" 2>&1); rc=$?
    say "init with preset paper: exit $rc: $(head -n1 <<<"$out")"
    sqlite3 "$db" .dump >"$d/dump3"
    check "another preset: exit 2, names both presets and --force; database unchanged" \
        bash -c "[ $rc -eq 2 ] && grep -q \"preset 'quick'\" <<<\"\$0\" && grep -q -- --force <<<\"\$0\" && cmp -s '$d/dump1' '$d/dump3'" "$out"
    # a changed matrix: H5 removed, H6 added
    mkdir -p "$d/m"
    sed 's/{ label = "H5"; kind = "open";   value = 0.05; }/{ label = "H6"; kind = "open"; value = 0.06; }/' \
        configs/studies/test_program.cfg >"$d/m/test_program.cfg"
    out=$("$SWEEP" init "$d/m/test_program.cfg" quick --results "$d/tp"); rc=$?
    say "changed matrix: $(tr '\n' ' ' <<<"$out")"
    check "3 new (H6), the 3 H5 cases reported and kept (24 rows, 3 with in_study = 0)" bash -c \
        "[ $rc -eq 0 ] && grep -q '3 new' <<<'$out' && grep -q 'I25-H5 (pending)' <<<'$out' &&
         [ \"\$(sqlite3 '$db' 'SELECT count(*), sum(in_study = 0) FROM cases')\" = '24|3' ]"
    # a default written out in the study file (shift_r = 0.2 is numerics.shift_r's default):
    # other overrides, the same resolved configuration, so the same runs: kept, the overrides
    # column updated; a value that changes the configuration is still refused
    mkdir -p "$d/m2" "$d/m3"
    sed 's/quick = \[ "resolution.dx=0.01",/quick = [ "resolution.dx=0.01", "numerics.shift_r=0.2",/' \
        "$d/m/test_program.cfg" >"$d/m2/test_program.cfg"
    sed 's/quick = \[ "resolution.dx=0.01",/quick = [ "resolution.dx=0.01", "numerics.shift_r=0.3",/' \
        "$d/m/test_program.cfg" >"$d/m3/test_program.cfg"
    sqlite3 "$db" "UPDATE cases SET status = 'done', attempts = 1 WHERE id = 'I25-H2'"
    sqlite3 "$db" "SELECT id, config, status, attempts FROM cases ORDER BY id" >"$d/cfg1"
    out=$("$SWEEP" init "$d/m2/test_program.cfg" quick --results "$d/tp"); rc=$?
    say "a default written out: $(tr '\n' ' ' <<<"$out")"
    sqlite3 "$db" "SELECT id, config, status, attempts FROM cases ORDER BY id" >"$d/cfg2"
    check "a default written out: exit 0, 21 cases kept (I25-H2 still done), configurations unchanged, overrides updated" \
        bash -c "[ $rc -eq 0 ] && grep -q '21 cases with new overrides' <<<'$out' && cmp -s '$d/cfg1' '$d/cfg2' &&
                 [ \"\$(sqlite3 '$db' \"SELECT count(*) FROM cases WHERE in_study = 1 AND overrides LIKE '%numerics.shift_r=0.2%'\")\" = 21 ]"
    out=$("$SWEEP" init "$d/m3/test_program.cfg" quick --results "$d/tp" 2>&1); rc=$?
    check "another value (shift_r = 0.3): exit 2, names I25-H2 (done), nothing changed" \
        bash -c "[ $rc -eq 2 ] && grep -q 'I25-H2.*done' <<<\"\$0\" &&
                 [ \"\$(sqlite3 '$db' \"SELECT status FROM cases WHERE id = 'I25-H2'\")\" = done ]" "$out"
    # --force: another preset resets the cases; a run directory is moved aside, not deleted
    mkdir -p "$d/tp/test_program/I25-H2" && echo "an earlier run" >"$d/tp/test_program/I25-H2/solver.log"
    sqlite3 "$db" "UPDATE cases SET status = 'done', attempts = 1 WHERE id = 'I25-H2'"
    out=$("$SWEEP" init test_program paper --force --results "$d/tp"); rc=$?
    say "--force paper: $(head -n2 <<<"$out" | tr '\n' ' ')"
    check "--force: 21 cases reset to pending with dx = 0.0025; I25-H2's directory moved aside" bash -c \
        "[ $rc -eq 0 ] && [ \"\$(sqlite3 '$db' \"SELECT count(*) FROM cases WHERE in_study = 1 AND status = 'pending' AND preset = 'paper' AND config LIKE '%dx = 0.0025;%'\")\" = 21 ] &&
         grep -q 'an earlier run' '$d/tp/test_program/I25-H2.superseded.1/solver.log' && [ ! -e '$d/tp/test_program/I25-H2' ]"
    integrity "$db" || fail=$((fail + 1))
    exit $fail
    ;;
kill)
    reference
    r=$W/kill; rm -rf "$r"
    "$SWEEP" init "$STUDY" --results "$r" >/dev/null || exit 1
    RANDOM=${SWEEP_SEED:-4711}
    kills=0
    # the longest delay: 0.5 s, or a quarter of a case's wall in the uninterrupted sweep
    # where that is shorter (on an idle machine the study ended before the third kill)
    dmax=$(cat "$W"/ref/test_tiny/*/timing.txt 2>/dev/null |
        awk '$1 == "wall" { s += $2; n++ } END { w = n ? s / n / 4 : 0.5; printf "%.3f", w < 0.5 ? w : 0.5 }')
    for round in 1 2 3 4 5 6; do
        # after 1 or 2 new checkpoints and a random 0 ... dmax s more
        ncp=$((1 + RANDOM % 2))
        delay=$(awk -v x=$RANDOM -v m="$dmax" 'BEGIN { printf "%.2f", m * x / 32767 }')
        start_driver "$r" "$r/driver.out" -j 2; pid=$DRIVER
        wait_checkpoints "$r" "$pid" "$ncp"
        sleep "$delay"
        if [ $((round % 2)) -eq 0 ]; then
            how="the driver and its solvers (process group)"; kill -KILL -- -"$pid" 2>/dev/null
        else
            how="the driver"; kill -KILL "$pid" 2>/dev/null
        fi
        { wait "$pid"; } 2>/dev/null; st=$?
        [ $st -eq 137 ] && kills=$((kills + 1))
        say "round $round: SIGKILL to $how $delay s after $ncp new checkpoints -> exit $st;" \
            "$(sqlite3 "$r/test_tiny.db" "SELECT group_concat(id || ' ' || status || ' t=' || ifnull(round(sim_time, 3), '-'), ', ') FROM cases")"
    done
    "$SWEEP" run "$STUDY" --results "$r" -j 2 >>"$r/driver.out" 2>&1; st=$?
    say "$kills drivers killed while running; final run -> exit $st;" \
        "$(grep -c 'recovered' "$r/driver.out") cases recovered from killed drivers," \
        "$(grep -c ' wait ' "$r/driver.out") waits for a solver still exiting"
    check "final run exit 0" test $st -eq 0
    check "at least 3 kills landed on a running driver" test $kills -ge 3
    done_once "$r" || fail=$((fail + 1))
    # done cases are never rerun
    "$SWEEP" run "$STUDY" --results "$r" >"$r/again.out" 2>&1; st=$?
    check "one more run: exit $st, starts nothing ($(grep -c ' start ' "$r/again.out") starts)" \
        bash -c "[ $st -eq 0 ] && ! grep -q ' start ' '$r/again.out'"
    total=$(sqlite3 "$r/test_tiny.db" "SELECT sum(attempts) FROM cases")
    check "solver starts in the database ($total) = attempt rows" test \
        "$total" = "$(sqlite3 "$r/test_tiny.db" "SELECT count(*) FROM attempts")"
    integrity "$r/test_tiny.db" || fail=$((fail + 1))
    no_solvers_left "$r" || fail=$((fail + 1))
    same_as_reference "$r" || fail=$((fail + 1))
    exit $fail
    ;;
term)
    reference
    r=$W/term; rm -rf "$r"
    "$SWEEP" init "$STUDY" --results "$r" >/dev/null || exit 1
    for sig in TERM INT; do
        start_driver "$r" "$r/driver.out" -j 2; pid=$DRIVER
        wait_checkpoints "$r" "$pid" 1
        kill -$sig "$pid"
        { wait "$pid"; } 2>/dev/null; st=$?
        db=$r/test_tiny.db
        say "SIG$sig to the driver after its runs' first new checkpoint -> exit $st (75: interrupted);" \
            "$(sqlite3 "$db" "SELECT group_concat(id || ' ' || status || ' exit ' || ifnull(exit_code, '-'), ', ') FROM cases")"
        check "exit 75, no case left running, interrupted ones with exit 75 and a checkpoint message" bash -c \
            "[ $st -eq 75 ] && [ \"\$(sqlite3 '$db' \"SELECT count(*) FROM cases WHERE status = 'running'\")\" = 0 ] &&
             [ \"\$(sqlite3 '$db' \"SELECT count(*) FROM cases WHERE status = 'interrupted' AND exit_code = 75\")\" -ge 1 ] &&
             cat '$r'/test_tiny/*/solver.log | grep -q 'interrupted at t = '"
        no_solvers_left "$r" || fail=$((fail + 1))
    done
    "$SWEEP" run "$STUDY" --results "$r" -j 2 >>"$r/driver.out" 2>&1; st=$?
    # every run the signal interrupted (it checkpointed) went on from its checkpoint
    n_int=0; n_res=0
    for c in $CASES; do
        log=$r/test_tiny/$c/solver.log
        if grep -q 'interrupted at t = ' "$log"; then
            n_int=$((n_int + 1)); grep -q 'resuming from' "$log" && n_res=$((n_res + 1))
        fi
    done
    check "the next run: exit $st; the $n_int cases interrupted with a checkpoint resumed from it: $n_res" \
        bash -c "[ $st -eq 0 ] && [ $n_int -ge 1 ] && [ $n_res -eq $n_int ]"
    done_once "$r" || fail=$((fail + 1))
    same_as_reference "$r" || fail=$((fail + 1))
    exit $fail
    ;;
concurrent)
    reference
    r=$W/concurrent; rm -rf "$r"
    "$SWEEP" init "$STUDY" --results "$r" >/dev/null || exit 1
    # each claim holds the database's write lock 0.3 s: the drivers' claims overlap
    DFSPH_SWEEP_CLAIM_DELAY=0.3 "$SWEEP" run "$STUDY" --results "$r" -j 1 --threads 1 >"$r/a.out" 2>&1 &
    a=$!
    DFSPH_SWEEP_CLAIM_DELAY=0.3 "$SWEEP" run "$STUDY" --results "$r" -j 1 --threads 1 >"$r/b.out" 2>&1 &
    b=$!
    wait $a; sa=$?
    wait $b; sb=$?
    na=$(grep -c ' start ' "$r/a.out"); nb=$(grep -c ' start ' "$r/b.out")
    say "driver A: exit $sa, started $(grep ' start ' "$r/a.out" | awk '{print $3}' | tr '\n' ' ')"
    say "driver B: exit $sb, started $(grep ' start ' "$r/b.out" | awk '{print $3}' | tr '\n' ' ')"
    check "both exit 0, each started at least one case, 3 starts in all" \
        bash -c "[ $sa -eq 0 ] && [ $sb -eq 0 ] && [ $na -ge 1 ] && [ $nb -ge 1 ] && [ $((na + nb)) -eq 3 ]"
    check "no case started twice (attempts = 1 for each)" test \
        "$(sqlite3 "$r/test_tiny.db" "SELECT count(*) FROM cases WHERE attempts = 1 AND status = 'done'")" = 3
    done_once "$r" || fail=$((fail + 1))
    integrity "$r/test_tiny.db" || fail=$((fail + 1))
    same_as_reference "$r" || fail=$((fail + 1))
    exit $fail
    ;;
failed)
    r=$W/failed; rm -rf "$r"; mkdir -p "$r"
    # the free-flow case, one the solver refuses (an outlet of half a dx) and one that blows up (cs = 2 m/s)
    cat >"$r/test_failing.cfg" <<EOF
scene = "flume";
set = [ "time.end=0.15", "resolution.dx=0.02", "numerics.integrator=\"rk4_rkl2\"" ];
axes = ( { name = "case"; levels = (
  { label = "F";  set = [ "solids.barrier.enabled=false" ]; },
  { label = "H1"; set = [ "solids.barrier.y0=0.01" ]; },
  { label = "B";  set = [ "solids.barrier.enabled=false", "eos.cs=2" ]; } ); } );
EOF
    db=$r/test_failing.db
    out=$("$SWEEP" init "$r/test_failing.cfg" --results "$r" 2>&1); rc=$?
    say "init: exit $rc: $(tr '\n' ' ' <<<"$out" | cut -c1-400)"
    check "init: exit 0; H1 refused by the solver and marked failed (exit_code 2, its message)" bash -c \
        "[ $rc -eq 0 ] && [ \"\$(sqlite3 '$db' \"SELECT status, exit_code, attempts FROM cases WHERE id = 'H1' AND error LIKE '%solids.barrier.y0%too coarse%'\")\" = 'failed|2|0' ]"
    "$SWEEP" run "$r/test_failing.db" --results "$r" -j 2 >"$r/run1.out" 2>&1; rc=$?
    say "run: exit $rc (4: some cases failed)"
    sqlite3 "$db" "SELECT id, status, exit_code, substr(error, 1, 120) FROM cases" | sed 's/^/    /'
    check "run: exit 4; F done; B failed with exit 3 and the blow-up message; H1 never started" bash -c \
        "[ $rc -eq 4 ] && [ \"\$(sqlite3 '$db' \"SELECT status FROM cases WHERE id = 'F'\")\" = done ] &&
         [ \"\$(sqlite3 '$db' \"SELECT status, exit_code, attempts FROM cases WHERE id = 'B' AND error LIKE '%blew up%'\")\" = 'failed|3|1' ] &&
         [ \"\$(sqlite3 '$db' \"SELECT attempts FROM cases WHERE id = 'H1'\")\" = 0 ]"
    st=$("$SWEEP" status "$db" 2>&1)
    check "status shows both failures with exit status and message" bash -c \
        "grep -E '^B +failed .*exit 3: .*blew up' <<<\"\$0\" >/dev/null && grep -E '^H1 +failed .*exit 2: .*too coarse' <<<\"\$0\" >/dev/null" "$st"
    "$SWEEP" run "$db" >"$r/run2.out" 2>&1; rc=$?
    check "run again (no retries): exit $rc, nothing started" bash -c "[ $rc -eq 4 ] && ! grep -q ' start ' '$r/run2.out'"
    "$SWEEP" run "$db" --retries 1 >"$r/run3.out" 2>&1; rc=$?
    check "--retries 1: B rerun once more (attempts 2, failures 2), H1 (bad input) not: exit $rc" bash -c \
        "[ $rc -eq 4 ] && [ \"\$(sqlite3 '$db' \"SELECT attempts, failures FROM cases WHERE id = 'B'\")\" = '2|2' ] &&
         [ \"\$(sqlite3 '$db' \"SELECT attempts FROM cases WHERE id = 'H1'\")\" = 0 ]"
    exit $fail
    ;;
stale)
    r=$W/stale; rm -rf "$r"; mkdir -p "$r"
    # a study without axes: one listed case
    cat >"$r/test_one.cfg" <<EOF
scene = "flume";
cases = ( { id = "F"; kind = "free";
            set = [ "time.end=0.1", "resolution.dx=0.02", "solids.barrier.enabled=false" ]; } );
EOF
    db=$r/test_one.db
    "$SWEEP" init "$r/test_one.cfg" --results "$r" >/dev/null || exit 1
    host=$(hostname); boot=$(cat /proc/sys/kernel/random/boot_id)
    sleep 600 & other=$!   # a live process that is not a driver
    real_start=$(awk '{ sub(/.*\) /, ""); print $20 }' /proc/$other/stat)
    mark_running() { # driver-pid driver-start: F recorded as running under that driver
        sqlite3 "$db" "UPDATE cases SET status = 'running', attempts = attempts + 1, driver_pid = $1, driver_start = $2,
                       host = '$host', boot_id = '$boot', started_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') WHERE id = 'F';
                       INSERT INTO attempts (case_id, n, driver_pid, host, started_at, outcome)
                       SELECT id, attempts, $1, host, started_at, 'running' FROM cases WHERE id = 'F'"
    }
    # its driver pid names a live process, the right start time: the case is left alone
    mark_running $other "$real_start"
    "$SWEEP" run "$db" >"$r/run1.out" 2>&1; rc=$?
    check "driver pid alive with its start time: the case is not taken (exit $rc, status $(sqlite3 "$db" "SELECT status FROM cases"))" \
        bash -c "! grep -q ' start ' '$r/run1.out' && [ \"\$(sqlite3 '$db' 'SELECT status FROM cases')\" = running ]"
    # the same pid with another start time: the pid was reused, the driver is gone
    sqlite3 "$db" "UPDATE cases SET driver_start = $((real_start + 1))"
    "$SWEEP" run "$db" >"$r/run2.out" 2>&1; rc=$?
    check "the same pid with another start time (pid reused): recovered and run to the end (exit $rc)" bash -c \
        "[ $rc -eq 0 ] && grep -q recovered '$r/run2.out' && [ \"\$(sqlite3 '$db' 'SELECT status, attempts FROM cases')\" = 'done|2' ]"
    kill $other; wait $other 2>/dev/null
    # a dead driver, but its solver still holds the run directory: waited for
    sqlite3 "$db" "UPDATE cases SET status = 'pending'"   # (done is never rerun; pretend it was not)
    mark_running 999999999 1
    exec 9>"$r/test_one/F/sweep.lock"
    flock -x 9                       # this shell holds the lock, as a solver would
    "$SWEEP" run "$db" >"$r/run3.out" 2>&1 9>&- &
    drv=$!
    for _ in $(seq 600); do grep -q ' wait ' "$r/run3.out" && break; sleep 0.1; done
    before=$(grep -c ' start ' "$r/run3.out")
    flock -u 9; exec 9>&-            # the solver has exited
    wait $drv; rc=$?
    say "$(grep -E ' wait | recovered | start ' "$r/run3.out" | cut -c1-110 | tr '\n' ';')"
    check "run directory locked by a solver of a gone driver: waited for ($before starts while locked), then recovered, exit $rc, done" \
        bash -c "grep -q ' wait ' '$r/run3.out' && [ $before -eq 0 ] && [ $rc -eq 0 ] && grep -q ' recovered ' '$r/run3.out' &&
                 [ \"\$(sqlite3 '$db' 'SELECT status FROM cases')\" = done ]"
    exit $fail
    ;;
slurm)
    r=$W/slurm; rm -rf "$r"
    # options: bad input is refused (exit 2), nothing written, before Slurm is needed
    for args in "--launcher foo" "--launcher slurm -j 2" "--time-limit 10" "--launcher slurm --time-limit 1:2:3:4" \
                "--launcher slurm --time-limit 0:30" "--launcher slurm --array-max 0"; do
        out=$("$SWEEP" run "$STUDY" --results "$r" $args 2>&1); rc=$?
        check "run $args: exit $rc: $(head -n1 <<<"$out" | cut -c1-110)" test $rc -eq 2
    done
    "$SWEEP" init "$STUDY" --results "$r" >/dev/null || { say "init failed"; exit 1; }
    PATH=/nonexistent "$SWEEP" run "$STUDY" --results "$r" --launcher slurm >"$r/nosbatch.out" 2>&1; rc=$?
    check "no sbatch in PATH: exit $rc: $(head -n1 "$r/nosbatch.out" | cut -c1-120)" \
        bash -c "[ $rc -eq 2 ] && grep -q sbatch '$r/nosbatch.out' && [ \"\$(sqlite3 '$r/test_tiny.db' \"SELECT count(*) FROM cases WHERE status <> 'pending'\")\" = 0 ]"

    . tests/slurm_local.sh
    t0=$(date +%s.%N)
    if ! slurm_start "$W/slurm-daemons"; then
        say "skip: a single-node Slurm cannot start on this machine: $SLURM_WHY"
        exit 77
    fi
    trap slurm_stop EXIT
    say "Slurm $(sinfo -V | cut -d' ' -f2) up on localhost in $(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN{printf "%.1f", b-a}') s" \
        "($(sinfo -h -o '%c CPUs, partition %P'), no accounting: sacct $(sacct -n >/dev/null 2>&1 && echo works || echo 'does not work'))"
    reference

    # the sweep as a job array; one task scancelled while its solver runs
    start_driver "$r" "$r/run1.out" --launcher slurm --time-limit 5
    wait_checkpoints "$r" $DRIVER 2 || { say "no progress:"; cat "$r/run1.out"; tail -n 5 "$W"/slurm-daemons/log/*.log; exit 1; }
    # the victim: a running task of the slow cases (dx 1 cm, H0 and H2; F at 2 cm ends too soon)
    victim=""
    for _ in $(seq 600); do
        for c in H0 H2; do
            f=$r/test_tiny/$c/task.status
            if [ -f "$f" ] && grep -qx 'state running' "$f" && [ ! -e "$r/test_tiny/$c/final.h5" ]; then
                victim=$c; job=$(awk '$1 == "job" { print $2 }' "$f"); break 2
            fi
        done
        sleep 0.05
    done
    [ -n "$victim" ] || { say "no running task to cancel (all finished already?)  FAIL"; cat "$r/run1.out"; exit 1; }
    say "queue before scancel: $(squeue -h -r -o '%i %T' | tr '\n' ';')"
    scancel "$job"
    wait $DRIVER; rc=$?
    say "first run: $(grep -cE ' submitted ' "$r/run1.out") tasks submitted, exit $rc; scancel $job ($victim):" \
        "$(grep -E "^\[.*(interrupted|done) +$victim " "$r/run1.out" | cut -c1-130)"
    check "first run: $victim interrupted by the scancel (left for the next run), exit 4, the others done" bash -c \
        "[ $rc -eq 4 ] && [ \"\$(sqlite3 '$r/test_tiny.db' \"SELECT status FROM cases WHERE id = '$victim'\")\" = interrupted ] &&
         [ \"\$(sqlite3 '$r/test_tiny.db' \"SELECT count(*) FROM cases WHERE status = 'done'\")\" = 2 ]"
    say "$victim: task.status after the scancel: $(tr '\n' ' ' <"$r/test_tiny/$victim/task.status" | cut -c1-200)"
    # resubmitted: it resumes from its checkpoint
    "$SWEEP" run "$STUDY" --results "$r" --launcher slurm --time-limit 5 >"$r/run2.out" 2>&1; rc=$?
    say "second run: exit $rc: $(grep -E ' (submitted|done|interrupted|failed) ' "$r/run2.out" | cut -c12-80 | tr '\n' ';')"
    check "second run: exit 0, $victim resubmitted and resumed from its checkpoint" bash -c \
        "[ $rc -eq 0 ] && grep -q 'submitted.*$victim' '$r/run2.out' && [ \$(grep -c 'resuming from' '$r/test_tiny/$victim/solver.log') -ge 1 ]"
    say "attempts: $(sqlite3 "$r/test_tiny.db" "SELECT case_id || ' ' || n || ' ' || outcome || ' ' || coalesce(exit_code, '-') || ' ' || host FROM attempts ORDER BY case_id, n" | tr '\n' ';')"
    done_once "$r" || fail=$((fail + 1))
    same_as_reference "$r" || fail=$((fail + 1))
    integrity "$r/test_tiny.db" || fail=$((fail + 1))
    out=$("$SWEEP" sync "$STUDY" --results "$r"); say "$out"
    check "sync: nothing left on Slurm, no task in the queue" bash -c \
        "grep -q '0 still on Slurm' <<<'$out' && [ -z \"\$(squeue -h)\" ]"
    check "the database was only written here: the tasks wrote task.status and status files" \
        test "$(ls "$r"/test_tiny/*/task.status | wc -l)" = 3
    no_solvers_left "$r" || fail=$((fail + 1))
    exit $fail
    ;;
import)
    reference
    r=$W/import; rm -rf "$r"; mkdir -p "$r"
    # another study: F and H0 as test_tiny's (the same resolved configurations), H2's outlet moved
    sed -e 's/value = 0.02;/value = 0.03;/' "$STUDY" >"$r/tiny2.cfg"
    "$SWEEP" init "$r/tiny2.cfg" --results "$r" >/dev/null || { say "init tiny2 failed"; exit 1; }
    db=$r/tiny2.db
    out=$("$SWEEP" import "$db" "$W/ref/test_tiny.db" 2>&1); rc=$?
    say "$(tail -n 1 <<<"$out")"
    check "import: exit 0, F and H0 imported, H2 (another outlet) not" bash -c \
        "[ $rc -eq 0 ] && grep -q '2 imported, 1 without' <<<'$out'"
    st=$(sqlite3 "$db" "SELECT group_concat(id || '=' || status, ' ') FROM (SELECT id, status FROM cases ORDER BY seq)")
    say "states: $st"
    check "F, H0 done; H2 pending" test "$st" = "F=done H0=done H2=pending"
    ok=0
    for c in F H0; do
        cmp -s "$W/ref/test_tiny/$c/final.h5" "$r/tiny2/$c/final.h5" &&
            cmp -s "$W/ref/test_tiny/$c/monitors.h5" "$r/tiny2/$c/monitors.h5" || ok=1
    done
    check "F, H0: final.h5 and monitors.h5 the bytes of test_tiny's" test $ok -eq 0
    check "the source named in RUN_DIR/imported" grep -qx "case H0" "$r/tiny2/H0/imported"
    a=$(sqlite3 "$W/ref/test_tiny.db" "SELECT group_concat(n || outcome || coalesce(exit_code, ''), ' ') FROM attempts WHERE case_id = 'F'")
    b=$(sqlite3 "$db" "SELECT group_concat(n || outcome || coalesce(exit_code, ''), ' ') FROM attempts WHERE case_id = 'F'")
    w=$(sqlite3 "$db" "SELECT (SELECT wall_s FROM cases WHERE id = 'F') = (SELECT wall_s FROM ref.cases WHERE id = 'F')" \
        -cmd "ATTACH '$W/ref/test_tiny.db' AS ref")
    check "F's attempts ($b) and wall_s those of the source ($a)" bash -c "[ -n '$a' ] && [ '$a' = '$b' ] && [ '$w' = 1 ]"
    out=$("$SWEEP" import "$db" "$W/ref/test_tiny.db" 2>&1); rc=$?
    check "a second import: exit 0, nothing imported" bash -c "[ $rc -eq 0 ] && grep -q ' 0 imported' <<<'$out'"
    "$SWEEP" run "$db" -j 1 >"$r/run.out" 2>&1; rc=$?
    check "run: exit 0, only H2 started" bash -c \
        "[ $rc -eq 0 ] && [ \$(grep -c ' start ' '$r/run.out') -eq 1 ] && grep -q 'start  *H2 ' '$r/run.out'"
    integrity "$db" || fail=$((fail + 1))

    # a killed import: a half copy left in RUN_DIR.import, and a copy renamed into place
    # before its commit
    "$SWEEP" init "$r/tiny2.cfg" --results "$r/k" >/dev/null || { say "init failed"; exit 1; }
    mkdir -p "$r/k/tiny2/F.import"; echo partial >"$r/k/tiny2/F.import/final.h5"
    cp -r "$W/ref/test_tiny/H0" "$r/k/tiny2/H0"; rm -f "$r/k/tiny2/H0/sweep.lock"
    printf 'database %s\ncase H0\nrun_dir %s\n' "$W/ref/test_tiny.db" "$W/ref/test_tiny/H0" >"$r/k/tiny2/H0/imported"
    out=$("$SWEEP" import "$r/k/tiny2.db" "$W/ref/test_tiny.db" 2>&1); rc=$?
    say "$(tail -n 1 <<<"$out")"
    check "after a kill: F copied afresh over its half copy, H0 recorded in place" bash -c \
        "[ $rc -eq 0 ] && grep -q '2 imported' <<<'$out' && [ ! -e '$r/k/tiny2/F.import' ] &&
         cmp -s '$W/ref/test_tiny/F/final.h5' '$r/k/tiny2/F/final.h5' && cmp -s '$W/ref/test_tiny/H0/final.h5' '$r/k/tiny2/H0/final.h5'"
    # a run directory of another origin where a matching case would go
    "$SWEEP" init "$STUDY" --results "$r/f" >/dev/null || { say "init failed"; exit 1; }
    mkdir -p "$r/f/test_tiny/H2"; echo mine >"$r/f/test_tiny/H2/notes.txt"
    out=$("$SWEEP" import "$r/f/test_tiny.db" "$W/ref/test_tiny.db" 2>&1); rc=$?
    say "$(tail -n 1 <<<"$out")"
    check "a run directory of another origin: left alone, its file kept, the case pending" bash -c \
        "[ $rc -eq 0 ] && grep -q 'left alone' <<<'$out' && [ \"\$(cat '$r/f/test_tiny/H2/notes.txt')\" = mine ] &&
         [ \"\$(sqlite3 '$r/f/test_tiny.db' \"SELECT status FROM cases WHERE id = 'H2'\")\" = pending ]"

    # bad arguments: exit 2, nothing written
    before=$(sqlite3 "$db" "SELECT group_concat(id || status || attempts, ' ') FROM cases")
    for args in "import $db" "import $db $r/none.db" "import $db $db"; do
        out=$("$SWEEP" $args 2>&1); rc=$?
        check "dfsph-sweep $(sed "s|$r|W|g" <<<"$args"): exit 2 ($(head -n 1 <<<"$out" | sed "s|$r|W|g" | cut -c1-80))" test $rc -eq 2
    done
    check "the database unchanged by them" test "$(sqlite3 "$db" "SELECT group_concat(id || status || attempts, ' ') FROM cases")" = "$before"
    exit $fail
    ;;
stem)
    # a study with a stem box (solver/stem.h): the free flow, run first, publishes the
    # approach flow; the dams start from it; each ends in the bytes of its case run from t = 0
    S=$W/stem_study.cfg
    cat >"$S" <<'CFG'
scene = "flume";
description = "tiny stem study for the tests (1 cm, to 0.7 s)";
set = [ "time.end=0.7", "numerics.integrator=\"rk4_rkl2\"", "numerics.cfl=1.5", "resolution.dx=0.01",
        "output.interval=0.1" ];
stem = { box = [ 1.60, 1.65, 0.0, 1.0 ]; };
axes = (
  { name = "hc_m"; key = "solids.barrier.y0"; column = "hc_m";
    levels = (
      { label = "F";  kind = "free";   set = [ "solids.barrier.enabled=false" ]; },
      { label = "H0"; kind = "closed"; value = 0.0; set = [ "monitors.stop_when_settled=true" ]; },
      { label = "H2"; kind = "open";   value = 0.02; }
    ); }
);
CFG
    r=$W/stem
    rm -rf "$r"
    "$SWEEP" init "$S" --results "$r" >/dev/null && "$SWEEP" run "$S" --results "$r" -j 1 >"$W/stem.out" 2>&1 ||
        { say "the stem sweep failed:"; cat "$W/stem.out"; exit 1; }
    check "init stored the box (table study_stem)" \
        test "$(sqlite3 "$r/stem_study.db" "SELECT x0 || ',' || x1 || ',' || y0 || ',' || y1 FROM study_stem")" = "1.6,1.65,0.0,1.0"
    check "F published the stem into $(basename "$r")/stem_study.stems" grep -q "the stem of this run is in $r/stem_study.stems" "$r/stem_study/F/solver.log"
    for c in H0 H2; do
        check "$c started from it" grep -q "starting from the stem $r/stem_study.stems/" "$r/stem_study/$c/solver.log"
        rm -rf "$W/stem_$c.full"
        "$BIN/dfsph-solve" "$r/stem_study/$c/case.cfg" --out "$W/stem_$c.full" --quiet 2>/dev/null ||
            { say "$c from t = 0 failed"; exit 1; }
        check "$c: final.h5 /particles and monitors.h5 those of the run from t = 0" \
            eval "h5diff -q '$W/stem_$c.full/final.h5' '$r/stem_study/$c/final.h5' /particles /particles &&
                  h5diff -q '$W/stem_$c.full/monitors.h5' '$r/stem_study/$c/monitors.h5'"
    done
    check "all 3 done" test "$(sqlite3 "$r/stem_study.db" "SELECT count(*) FROM cases WHERE status = 'done'")" = 3
    exit $fail
    ;;
widen)
    # the last run alone on the cores: with -j 2 and nothing left to claim, the driver
    # stops it (SIGTERM: it checkpoints) and resumes it with 2 threads; its results are
    # the bytes of a 1-thread run from t = 0. DFSPH_SWEEP_WIDEN_MIN=2: widen a run with
    # 2 s or more left by its rate (the default, 60 s, is longer than these runs; the
    # estimate needs 3 s of the run's wall, so H2 runs ~13 s on one thread), and
    # DFSPH_SWEEP_WIDEN_STEP=0: whatever its steps take. Mode short: steps shorter than
    # DFSPH_SWEEP_WIDEN_STEP (1 s here; the default, 20 ms, is near H2's ~5 ms steps
    # under the sanitizers) are not widened
    S=$W/widen_study.cfg
    cat >"$S" <<'CFG'
scene = "flume";
description = "tiny widening study for the tests (F: 2 cm to 0.1 s; H2: 1 cm to 1 s)";
set = [ "numerics.integrator=\"rk4_rkl2\"", "checkpoint.interval=0.02", "output.interval=0.05",
        "resolution.dx=0.01", "time.end=1" ];
axes = (
  { name = "hc_m"; key = "solids.barrier.y0"; column = "hc_m";
    levels = (
      { label = "F";  kind = "free"; set = [ "solids.barrier.enabled=false", "resolution.dx=0.02", "time.end=0.1" ]; },
      { label = "H2"; kind = "open"; value = 0.02; }
    ); }
);
CFG
    for mode in widen fixed short; do
        r=$W/$mode; rm -rf "$r"
        opt=; [ $mode = fixed ] && opt=--no-widen
        step=0; [ $mode = short ] && step=1
        "$SWEEP" init "$S" --results "$r" >/dev/null &&
            DFSPH_SWEEP_WIDEN_MIN=2 DFSPH_SWEEP_WIDEN_STEP=$step "$SWEEP" run "$S" --results "$r" -j 2 $opt >"$r.out" 2>&1 ||
            { say "the $mode sweep failed:"; cat "$r.out"; exit 1; }
        log=$r/widen_study/H2/solver.log
        starts=$(grep -c '^=== dfsph-sweep: case H2 attempt [0-9]* (' "$log")
        two=$(grep -c '^=== dfsph-sweep: case H2 attempt 2 (.* --threads 2 ' "$log")
        say "$mode: $(grep -c ' widen ' "$r.out") widen lines; H2 started $starts times, attempt 2 with 2 threads: $two;" \
            "$(tail -2 "$r.out" | head -1)"
        if [ $mode = widen ]; then
            left=$(sed -n 's/.* widen .*H2 .*SIGTERM.*, ~\([0-9]*\) s left$/\1/p' "$r.out")
            check "widen: H2 stopped once nothing was left to start (~${left:-?} s left by its rate, >= 2), resumed from its checkpoint with 2 threads" \
                bash -c "[ '${left:-0}' -ge 2 ] && grep -q 'widen .*H2 .*resumes with 2 threads' '$r.out' &&
                         [ $starts -eq 2 ] && [ $two -eq 1 ] && grep -q 'resuming from' '$log'"
            check "widen: not counted as an interruption (0 interrupted), exit 0" \
                grep -q 'this driver started 3 runs: 2 done, 0 failed, 0 interrupted' "$r.out"
        else
            check "$mode: H2 started once, no widen line" bash -c "[ $starts -eq 1 ] && ! grep -q ' widen ' '$r.out'"
        fi
        check "$mode: both done" test "$(sqlite3 "$r/widen_study.db" "SELECT count(*) FROM cases WHERE status = 'done'")" = 2
    done
    rm -rf "$W/widen_H2.full"
    "$BIN/dfsph-solve" "$W/widen/widen_study/H2/case.cfg" --out "$W/widen_H2.full" --threads 1 --quiet 2>/dev/null ||
        { say "H2 from t = 0 failed"; exit 1; }
    check "widen: H2's final.h5 /particles and monitors.h5 those of a 1-thread run from t = 0" \
        eval "h5diff -q '$W/widen_H2.full/final.h5' '$W/widen/widen_study/H2/final.h5' /particles /particles &&
              h5diff -q '$W/widen_H2.full/monitors.h5' '$W/widen/widen_study/H2/monitors.h5'"
    exit $fail
    ;;
*) echo "unknown sweep test $WHAT"; exit 2 ;;
esac
