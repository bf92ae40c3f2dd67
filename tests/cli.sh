#!/usr/bin/env bash
# The command-line convention of dfsph-solve, dfsph-sweep and dfsph-post
# (solver/cli.c): a value given as "--opt VALUE" and as "--opt=VALUE" gives the same
# result, an unknown option is exit 2 naming it, --version prints "PROG VERSION",
# no arguments print exactly the usage line and "(see PROG --help)" on stderr (exit
# 2); and dfsph-solve's answers to a missing scene (the scenes of configs/ listed)
# and to a study given as a scene. Nothing here runs a simulation: each call is a
# fraction of a second.
# usage: cli.sh BIN_DIR WORK_DIR
set -u
BIN=$1; W=$2
mkdir -p "$W"
fail=0; n=0

# result NAME OK [DETAIL]: one line per check
result() {
    n=$((n + 1))
    if [ "$2" -eq 1 ]; then
        printf '  %-62s ok\n' "$1"
    else
        printf '  %-62s FAIL%s\n' "$1" "${3:+ ($3)}"
        fail=$((fail + 1))
    fi
}
# run PROG ARGS...: stdout, stderr into $W/out, $W/err; status into $rc
run() { local p=$1; shift; "$BIN/$p" "$@" >"$W/out" 2>"$W/err"; rc=$?; }

# both forms of a value option: PROG with each of the two argument lists (separated
# by ::); the same exit status (WANT_RC), the same stdout and stderr, and PATTERN in
# them (the value was used, not dropped by both)
same_both_forms() { # NAME PROG WANT_RC PATTERN ARGS_SPACE... :: ARGS_EQUALS...
    local name=$1 p=$2 want=$3 pat=$4; shift 4
    local a=() b=()
    while [ "$1" != "::" ]; do a+=("$1"); shift; done
    shift; b=("$@")
    run "$p" "${a[@]}"; local rc1=$rc; cat "$W/out" "$W/err" >"$W/space"
    run "$p" "${b[@]}"; local rc2=$rc; cat "$W/out" "$W/err" >"$W/equals"
    local ok=1 why=""
    [ $rc1 -eq "$want" ] && [ $rc2 -eq "$want" ] || { ok=0; why="exit $rc1 and $rc2, wanted $want"; }
    cmp -s "$W/space" "$W/equals" || { ok=0; why="${why:+$why; }the outputs differ"; }
    grep -qF -- "$pat" "$W/equals" || { ok=0; why="${why:+$why; }no '$pat' in: $(head -c 300 "$W/equals")"; }
    result "$name: exit $rc1 / $rc2, same output, shows '$pat'" $ok "$why"
}

unknown_option() { # PROG ARGS...: the last argument is an unknown option
    local p=$1; shift
    run "$p" "$@"
    local opt=${*: -1} ok=0
    [ $rc -eq 2 ] && grep -qF -- "$opt" "$W/err" && ok=1
    result "$p ... $opt: exit $rc, message names $opt" $ok "$(head -n 1 "$W/err")"
}

version() { # PROG: one line "PROG VERSION" on stdout, exit 0; the version into $ver
    run "$1" --version
    local ok=0
    [ $rc -eq 0 ] && [ "$(wc -l <"$W/out")" -eq 1 ] && grep -qE "^$1 [^ ]+$" "$W/out" && [ ! -s "$W/err" ] && ok=1
    ver=$(cut -d' ' -f2 "$W/out")
    result "$1 --version: exit $rc, '$(head -c 60 "$W/out" | head -n 1)'" $ok
}

no_arguments() { # PROG: exactly two lines on stderr, the usage line and the pointer to --help
    run "$1"
    local ok=0 lines
    lines=$(wc -l <"$W/err")
    [ $rc -eq 2 ] && [ "$lines" -eq 2 ] && [ ! -s "$W/out" ] &&
        sed -n 1p "$W/err" | grep -qE "^usage: $1 " && [ "$(sed -n 2p "$W/err")" = "(see $1 --help)" ] && ok=1
    result "$1 (no arguments): exit $rc, $lines lines on stderr" $ok "$(tr '\n' '|' <"$W/err" | head -c 200)"
}

echo "dfsph-solve"
same_both_forms "--print-config --dx 0.02 / --dx=0.02" dfsph-solve 0 "dx = 0.02;" \
    flume --print-config --dx 0.02 :: flume --print-config --dx=0.02
same_both_forms "--set time.end=2 --until 0.5 / --set=... --until=0.5 (last wins)" dfsph-solve 0 "end = 0.5;" \
    flume --print-config --set time.end=2 --until 0.5 :: flume --print-config --set=time.end=2 --until=0.5
unknown_option dfsph-solve flume --print-config --bogus
unknown_option dfsph-solve flume --print-config --th   # an abbreviation of --threads is not it
run dfsph-solve flume --print-config --dx
result "dfsph-solve flume --print-config --dx (no value): exit $rc, names --dx" \
    "$([ $rc -eq 2 ] && grep -q 'missing value: --dx' "$W/err" && echo 1 || echo 0)" "$(head -n 1 "$W/err")"
run dfsph-solve flume --print-config --quiet=1
result "dfsph-solve --quiet=1 (a flag given a value): exit $rc" \
    "$([ $rc -eq 2 ] && grep -q 'takes no value: --quiet=1' "$W/err" && echo 1 || echo 0)" "$(head -n 1 "$W/err")"
version dfsph-solve; solve_ver=$ver
no_arguments dfsph-solve
# a missing scene: the message lists the scenes of configs/, sorted: its .cfg files
# but any study (a presets, axes or cases setting; the studies are in configs/studies/)
scenes=$(cd configs && grep -LE '^\s*(presets|axes|cases)\s*=' *.cfg | sed 's/\.cfg$//' | LC_ALL=C sort | paste -sd, |
    sed 's/,/, /g')
run dfsph-solve flumee --print-config
ok=0
[ $rc -eq 2 ] && grep -qF "no scene 'flumee'" "$W/err" && grep -qF "the scenes in configs/: $scenes" "$W/err" &&
    ! grep -q "test_program" "$W/err" && ok=1
result "dfsph-solve flumee: exit $rc, lists the $(echo "$scenes" | tr ',' '\n' | wc -l) scenes, no study" $ok \
    "$(head -n 1 "$W/err")"
for study in configs/studies/test_program.cfg test_tiny; do
    run dfsph-solve $study --print-config --dx 0.02
    file=$study; [ -f "$file" ] || file=configs/studies/$study.cfg
    ok=0
    [ $rc -eq 2 ] && grep -qF "$file:" "$W/err" && grep -qF "this is a study: use dfsph-sweep" "$W/err" &&
        [ ! -s "$W/out" ] && ok=1
    result "dfsph-solve $study: exit $rc, 'this is a study', names $file" $ok "$(head -n 1 "$W/err")"
done

echo "dfsph-sweep"
same_both_forms "plan test_tiny --results DIR / --results=DIR" dfsph-sweep 0 "database $W/r/test_tiny.db" \
    plan test_tiny --results "$W/r" :: plan --results="$W/r" test_tiny
same_both_forms "run --retries x / --retries=x (the value reaches the check)" dfsph-sweep 2 \
    "--retries needs a whole number >= 0: x" run test_tiny --retries x :: run test_tiny --retries=x
unknown_option dfsph-sweep plan test_tiny --bogus
version dfsph-sweep
result "dfsph-sweep --version is dfsph-solve's ($ver, $solve_ver)" "$([ "$ver" = "$solve_ver" ] && echo 1 || echo 0)"
no_arguments dfsph-sweep
result "nothing written by plan and the refused commands (no $W/r)" "$([ ! -e "$W/r" ] && echo 1 || echo 0)"

echo "dfsph-post"
# a study that does not exist: both forms get as far as the missing database
same_both_forms "nosuch --smooth 0.1 / --smooth=0.1" dfsph-post 2 "unknown study 'nosuch': no $W/results/nosuch.db" \
    nosuch --root "$W" --smooth 0.1 :: nosuch --root="$W" --smooth=0.1
same_both_forms "--smooth abc / --smooth=abc (the value reaches the check)" dfsph-post 2 \
    "--smooth abc: a window in seconds > 0 is needed" nosuch --root "$W" --smooth abc :: nosuch --root="$W" --smooth=abc
unknown_option dfsph-post nosuch --frobnicate
version dfsph-post
no_arguments dfsph-post

echo "cli: $n checks, $fail failed"
[ $fail -eq 0 ]
