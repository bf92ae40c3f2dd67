# scripts/validation_lib.sh -- sourced by the validation scripts (validate_poiseuille.sh,
# stability_map.sh), from the project root: their settings, the studies run through
# dfsph-sweep, and their section of reports/validation/report.md.
BIN=${BIN:-bin}
TESTBIN=${TESTBIN:-build/tests}
RESULTS=${RESULTS:-results}
REPORT=${REPORT:-reports/validation}
mkdir -p "$REPORT"

# run_study STUDY [OK_STATUS]: dfsph-sweep init and run of configs/studies/STUDY.cfg into
# RESULTS (resumable); exits the script unless run ends with 0 or OK_STATUS (the
# stability map accepts 4, some cases failed: blow-ups are what it looks for).
#
# VALIDATE_NO_RUN=1: start no run, measure and report what the database holds (e.g.
# while the study's own dfsph-sweep run is still going elsewhere).
run_study() {
    if [ "${VALIDATE_NO_RUN:-0}" = 1 ]; then
        [ -f "$RESULTS/$1.db" ] || { echo "$(basename "$0"): no $RESULTS/$1.db (VALIDATE_NO_RUN=1)"; exit 1; }
        return 0
    fi
    "$BIN/dfsph-sweep" init "configs/studies/$1.cfg" --results "$RESULTS"
    local st=0
    "$BIN/dfsph-sweep" run "$1" --results "$RESULTS" || st=$?
    [ $st -eq 0 ] || [ $st -eq "${2:-0}" ] ||
        { echo "$(basename "$0"): dfsph-sweep run $1 ended with $st (75: interrupted, run again)"; exit $st; }
}

# Each script writes one section of the report between "<!-- NAME:begin" and
# "<!-- NAME:end -->" lines and leaves the other sections alone.
#
# report_section NAME SECTION_FILE REPORT_MD: put SECTION_FILE (which holds its own
# begin and end markers) in place of the section NAME of REPORT_MD, or append it.
report_section() {
    local name=$1 section=$2 rep=$3 tmp=$3.tmp
    [ -f "$rep" ] || printf '# Validation report\n\nEach section is written by its study'"'"'s make target.\n\n' >"$rep"
    if grep -q "<!-- $name:begin" "$rep"; then
        awk -v f="$section" -v b="<!-- $name:begin" -v e="<!-- $name:end -->" '
            index($0, b) == 1 { while ((getline l < f) > 0) print l; skip = 1 }
            !skip { print }
            index($0, e) == 1 { skip = 0 }' "$rep" >"$tmp"
    else
        { cat "$rep"; echo; cat "$section"; } >"$tmp"
    fi
    mv "$tmp" "$rep"
}

# render_figure BASE W,H: the gnuplot commands on stdin (no terminal, no output) drawn
# into BASE.png and BASE.svg; nothing without gnuplot.
render_figure() {
    local cmds
    cmds=$(cat)
    command -v gnuplot >/dev/null || return 0
    printf 'set terminal pngcairo size %s\nset output "%s.png"\n%s\n' "$2" "$1" "$cmds" | gnuplot
    printf 'set terminal svg size %s\nset output "%s.svg"\n%s\n' "$2" "$1" "$cmds" | gnuplot
}
