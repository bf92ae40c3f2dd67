#!/usr/bin/env bash
# tests/valgrind.sh [TEST...] -- `make test-valgrind`: the fast tests of tests/run.sh
# with every program of the project (dfsph-solve, dfsph-sweep, dfsph-post and the
# test binaries) run under valgrind's memcheck, children included (dfsph-sweep
# starts dfsph-solve). Fails if any process reports an invalid read or write, a use
# of uninitialised memory, or a definite or indirect leak; memory still reachable at
# exit (HDF5's and libgomp's global state) is not a leak.
#
# How: a folder of wrappers, one per program, each `exec valgrind ... REAL "$@"`,
# is given to tests/run.sh as BIN and TESTBIN. Valgrind writes one log per process
# into LOGS; after the tests, every log must say "ERROR SUMMARY: 0 errors".
# The tests themselves must pass as well (valgrind only makes them slower).
set -u
cd "$(dirname "$0")/.."
BIN=${BIN:-bin}
TESTBIN=${TESTBIN:-build/tests}
command -v valgrind >/dev/null || { echo "valgrind is not installed (make deps)"; exit 2; }
[ -z "${SANITIZE:-}" ] || { echo "test-valgrind needs a build without SANITIZE (make clean first)"; exit 2; }
# the fast tests: each runs in about a minute or less under valgrind on 2 cores (viscous_startup:
# the merged viscous sub-steps, their output synchronisation)
[ $# -gt 0 ] && SEL=("$@") || SEL=(kernel neighbour metrics input_errors viscous_startup restart_config sweep_input post_errors)

W=$(mktemp -d /tmp/dfsph-valgrind.XXXXXX)
LOGS=$W/logs
mkdir -p "$W/bin" "$W/tests" "$LOGS"
VG=(valgrind --tool=memcheck --error-exitcode=99 --leak-check=full --show-leak-kinds=definite,indirect
    --errors-for-leak-kinds=definite,indirect --track-origins=yes --trace-children=yes
    "--trace-children-skip=*/sh,*/bash,*/dash,*/sqlite3,*/gnuplot,*/env"
    "--log-file=$LOGS/%q{VG_NAME}.%p.log")
wrap() { # wrap REAL_PROGRAM WRAPPER
    { printf '#!/bin/sh\nVG_NAME=%s; export VG_NAME\nexec' "$(basename "$1")"
      printf ' %q' "${VG[@]}" "$(realpath "$1")"; printf ' "$@"\n'; } >"$2"
    chmod +x "$2"
}
for p in "$BIN"/dfsph-*; do wrap "$p" "$W/bin/$(basename "$p")"; done
for p in "$TESTBIN"/*; do [ -x "$p" ] && [ -f "$p" ] && case $p in *.o|*.so) ;; *) wrap "$p" "$W/tests/$(basename "$p")" ;; esac; done

# tests/run.sh removes its outputs when all pass; the logs are ours
BIN=$W/bin TESTBIN=$W/tests OMP_NUM_THREADS=${OMP_NUM_THREADS:-1} ./tests/run.sh "${SEL[@]}"
st=$?

nlog=0; nbad=0
for f in "$LOGS"/*.log; do
    [ -e "$f" ] || continue
    nlog=$((nlog + 1))
    if ! grep -q "ERROR SUMMARY: 0 errors" "$f"; then
        nbad=$((nbad + 1))
        echo "--- $(basename "$f"): $(grep -m1 'Command:' "$f" | sed 's/.*Command: //' | cut -c1-160)"
        grep -E "Invalid|uninitialised|definitely lost|indirectly lost|ERROR SUMMARY" "$f" | head -8
    fi
done
echo
echo "valgrind: $nlog processes checked, $nbad with errors (invalid reads/writes, uninitialised values, leaks)"
if [ $st -ne 0 ] || [ $nbad -ne 0 ] || [ $nlog -eq 0 ]; then
    echo "test-valgrind FAILED (logs kept in $LOGS)"
    exit 1
fi
rm -rf "$W"
echo "test-valgrind passed"
