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

# reference_provenance STUDY FILE [RUNS]: for a set of runs committed in docs/reference/,
# the commit of the table, the code version of the runs, the machine, how they ran
# (RUNS; default one at a time on 2 threads), and each case's status, wall time and
# attempts with their sum as `wall_s = N` (the study's database in RESULTS).
reference_provenance() {
    local db=$RESULTS/$1.db rev
    rev=$(git rev-parse --short HEAD 2>/dev/null || echo '?')
    {
        echo "commit = $rev (this table); solver = $(cat "$RESULTS/$1"/*/status 2>/dev/null |
            awk '$1 == "code_version" { print $2 }' | sort -u | paste -sd ' ') (the runs' code_version)"
        echo "machine = $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //')"
        echo "runs = ${3:-one at a time, 2 threads (dfsph-sweep run -j 1 --threads 2)}"
        sqlite3 -separator ' ' "$db" "SELECT 'case ' || id || ' ' || status || ' wall_s = ' || printf('%.0f', wall_s) ||
            ' attempts = ' || attempts FROM cases WHERE in_study = 1 ORDER BY seq"
        echo "wall_s = $(sqlite3 "$db" "SELECT printf('%.0f', sum(wall_s)) FROM cases WHERE in_study = 1")"
    } >"$2"
}

# reference_study STUDY RUN_OPTIONS...: a study committed in docs/reference/ ($REF): run
# it (unless VALIDATE_NO_RUN=1) with dfsph-sweep run RUN_OPTIONS, post-process it, copy
# its table2.csv and .md to $REF/table2_NAME.* and write $REF/NAME.txt
# (reference_provenance). NAME is REF_NAME, default STUDY. REF_PRESET: the preset of
# init (default: the study's own); REF_IMPORT: studies whose done runs are adopted
# first (dfsph-sweep import, those with a database in RESULTS); REF_UNCERTAINTY:
# dfsph-post's --uncertainty (default none).
reference_study() {
    local study=$1 st=0 name=${REF_NAME:-$1} src
    shift
    if [ "${VALIDATE_NO_RUN:-0}" != 1 ]; then
        "$BIN/dfsph-sweep" init "$study" ${REF_PRESET:+"$REF_PRESET"} --results "$RESULTS"
        for src in ${REF_IMPORT:-}; do
            if [ -f "$RESULTS/$src.db" ]; then
                "$BIN/dfsph-sweep" import "$study" "$src" --results "$RESULTS"
            fi
        done
        "$BIN/dfsph-sweep" run "$study" --results "$RESULTS" "$@" || st=$?
        [ $st -eq 0 ] || { echo "$study: dfsph-sweep run ended with $st (75: interrupted, run again)"; exit $st; }
    fi
    "$BIN/dfsph-post" "$RESULTS/$study.db" --uncertainty "${REF_UNCERTAINTY:-none}" --no-figures \
        --tables "$RESULTS/$study"
    cp "$RESULTS/$study/table2.csv" "$REF/table2_$name.csv"
    cp "$RESULTS/$study/table2.md" "$REF/table2_$name.md"
    reference_provenance "$study" "$REF/$name.txt" "dfsph-sweep run $*"
}

# study_comparison TABLE2_CSV: one markdown row per theta = 25 deg case of TABLE2_CSV
# (dfsph-post's table2.csv, columns by name) with the study's row of
# tests/data/paper_table2_theta25.tsv: each cell dfsph's value and its difference from
# the study's, "out" beyond the tolerance issue 24 sets (h_max, u_max, Hj 10 %; Qp 20 %
# where the study's Qp > 0.01 m^2/s; RE 5 points; EB 0.05). Cases the study has no row
# for are left out.
study_comparison() {
    local study
    study=$(mktemp)
    # the study's values in its units (cm into m below)
    awk -F'\t' -v OFS='\t' '!/^#/ && $1 != "id" { print $1, $4, $5, $7, $9, $10, $11, $12 }' \
        tests/data/paper_table2_theta25.tsv >"$study"
    awk -F, -v study="$study" '
        BEGIN { while ((getline l < study) > 0) { split(l, a, "\t"); id = a[1]; S[id] = 1; S[id, "hmax"] = a[2];
                S[id, "umax"] = a[3]; S[id, "hj"] = a[4]; S[id, "qp"] = a[5]; S[id, "qr"] = a[6];
                S[id, "re"] = a[7]; S[id, "eb"] = a[8] } }
        NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
        function num(x) { return x != "" && x != "-" && x != "nan" }
        function rel(sim, pub, tol,   d) { if (!num(sim) || !num(pub)) return "-"; d = 100 * (sim - pub) / pub;
            return sprintf("%.4g (%+.0f %%%s)", sim, d, (d < 0 ? -d : d) <= tol ? "" : ", out") }
        function pts(sim, pub, tol,   d) { if (!num(sim) || !num(pub)) return "-"; d = sim - pub;
            return sprintf("%.1f (%+.1f%s)", sim, d, (d < 0 ? -d : d) <= tol ? "" : ", out") }
        function hm(sim, pubcm) { return num(pubcm) ? rel(sim, pubcm / 100, 10) : "-" }
        !(($c["run"]) in S) { next }
        {
            id = $c["run"]
            qp = $c["qp_m2_s"]; pq = S[id, "qp"]
            qtxt = num(pq) && pq > 0.01 ? rel(qp, pq, 20) : (num(qp) ? sprintf("%.4g (study %s)", qp, pq) : "-")
            eb = $c["eb"]; pe = S[id, "eb"]
            etxt = num(eb) && num(pe) ? sprintf("%.3f (%+.3f%s)", eb, eb - pe, (eb - pe < 0 ? pe - eb : eb - pe) <= 0.05 ? "" : ", out") : "-"
            printf "| %s | %s | %s | %s | %s | %s | %s | %s |\n", id, hm($c["hmax_m"], S[id, "hmax"]),
                rel($c["umax_m_s"], S[id, "umax"], 10), hm($c["hj_m"], S[id, "hj"]), qtxt,
                num($c["qr_m2_s"]) ? sprintf("%.4g (study %s)", $c["qr_m2_s"], S[id, "qr"]) : "-",
                pts($c["re_pct"], S[id, "re"], 5), etxt
        }' "$1"
    rm -f "$study"
}

# study_comparison_md TABLE2_CSV OUT TARGET WHAT SOURCE [NOTE]: OUT, a markdown page of
# study_comparison's rows under a title and the legend, written by `make TARGET`
# (scripts/TARGET.sh with - as _); WHAT names dfsph's side in the title, SOURCE in the
# legend; NOTE (optional) is one more line of the legend.
study_comparison_md() {
    local csv=$1 out=$2 target=$3 what=$4 source=$5 note=${6:-} rev
    rev=$(git rev-parse --short HEAD 2>/dev/null || echo '?')
    {
        echo "# The theta = 25 deg rows at 2.5 mm ($what) against the study"
        echo
        echo "Written by \`make $target\` (scripts/${target//-/_}.sh) at $rev on $(date -u +%F)."
        echo "dfsph: $source; the study: tests/data/paper_table2_theta25.tsv."
        echo "Each cell: dfsph's value (its difference from the study's; \"out\": beyond issue 24's tolerance:"
        echo "h_max, u_max, Hj 10 %; Qp 20 % where the study's Qp > 0.01 m^2/s; RE 5 points; EB 0.05)."
        echo "Qp of the free flow I25 is its Qpf. Lengths in m, discharges in m^2/s, RE in %."
        [ -z "$note" ] || echo "$note"
        echo
        echo "| case | h_max (m) | u_max (m/s) | Hj (m) | Qp (m^2/s) | Qr (m^2/s) | RE (%) | EB |"
        echo "|---|---:|---:|---:|---:|---:|---:|---:|"
        study_comparison "$csv"
    } >"$out"
}

# ensemble_cases STUDY REF: an ensemble study (acc_ensemble, acc_every) post-processed
# (dfsph-post) and its done members, one line each: case, Hj, Qp, RE, EB ('nan' unless
# dfsph-post compared the member with a free flow of its own scheme, label
# <scheme>free_*), the free flow used. Exits unless scheme REF has a done member.
ensemble_cases() {
    local db=$RESULTS/$1.db out
    "$BIN/dfsph-post" "$db" --no-figures --quiet --reports "$REPORT/$1" --tables "$RESULTS/$1" \
        --uncertainty none
    out=$(sqlite3 -separator ' ' "$db" "SELECT m.case_id, m.hj_m, m.qp_m2_s, m.re_pct,
        CASE WHEN m.eb IS NOT NULL AND substr(pc.free_ref, 1, instr(pc.free_ref, '_') - 1)
             = substr(m.case_id, 1, instr(m.case_id, '_') - 1) || 'free' THEN m.eb ELSE 'nan' END,
        COALESCE(pc.free_ref, '-')
        FROM metrics m JOIN post_cases pc ON pc.case_id = m.case_id WHERE pc.status = 'done' AND m.hj_m IS NOT NULL
        AND m.qp_m2_s IS NOT NULL AND m.re_pct IS NOT NULL ORDER BY pc.rowid")
    grep -q "^$2_" <<<"$out" || { echo "$1: no finished $2 member in $db" >&2; exit 1; }
    echo "$out"
}

# ensemble_members < CASES: one markdown list line per member of ensemble_cases' output.
ensemble_members() {
    awk '{ printf "- %s: Hj %.5f m, Qp %.6f m²/s, RE %.3f %%", $1, $2, $3, $4
           if ($5 != "nan") printf ", EB %.4f (free flow %s)", $5, $6
           printf "\n" }'
}

# ensemble_table REF NAME < CASES: per scheme (the case label up to its first '_') the
# members' mean of Hj, Qp, RE and EB ± their sample standard deviation, and the mean's
# difference from scheme REF's (shown as NAME) with its standard error
# sqrt(sd_a^2/n_a + sd_ref^2/n_ref), as a markdown table.
ensemble_table() {
    awk -v ref="$1" -v rname="$2" '
{ g = $1; sub(/_.*/, "", g); if (!(g in seen)) { seen[g] = 1; order[++ng] = g }
  for (k = 1; k <= 4; k++) if ($(k + 1) != "nan") {
      n[g, k]++; s[g, k] += $(k + 1); q[g, k] += $(k + 1) * $(k + 1) } }
function mean(g, k) { return s[g, k] / n[g, k] }
function sd(g, k,   v) { if (n[g, k] < 2) return 0; v = (q[g, k] - s[g, k] * s[g, k] / n[g, k]) / (n[g, k] - 1); return v > 0 ? sqrt(v) : 0 }
END {
    printf "| scheme | members | Hj (m) | Qp (m²/s) | RE (%%) | EB (members) | Hj vs " rname " | Qp vs " rname " | RE vs " rname " (points) | EB vs " rname " |\n"
    printf "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n"
    for (i = 1; i <= ng; i++) {
        g = order[i]
        printf "| %s | %d |", g, n[g, 1]
        for (k = 1; k <= 3; k++) printf " %.5g ± %.2g |", mean(g, k), sd(g, k)
        if (n[g, 4] > 0) printf " %.4f ± %.2g (%d) |", mean(g, 4), sd(g, 4), n[g, 4]
        else printf " - |"
        if (g == ref) { printf " reference | | | |\n"; continue }
        for (k = 1; k <= 4; k++) {
            if (n[g, k] == 0 || n[ref, k] == 0) { printf " - |"; continue }
            d = mean(g, k) - mean(ref, k)
            se = sqrt(sd(g, k) ^ 2 / n[g, k] + sd(ref, k) ^ 2 / n[ref, k])
            if (k != 3) printf " %+.2f ± %.2f %% |", 100 * d / mean(ref, k), 100 * se / mean(ref, k)
            else printf " %+.3f ± %.3f |", d, se
        }
        printf "\n"
    }
}'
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

# ---- golden files (issue 27) ------------------------------------------------------
# Each validation script writes its headline numbers (the few its report section leads
# with and docs/validation.md cites) into a file, one per line,
#
#     key value kind tolerance      e.g.   open.hj_m 0.4261 rel 0.05
#
# kind rel: |measured - reference| <= tolerance x |reference| (a fraction: 0.05 is 5 %;
# a reference of 0 then passes only 0); kind abs: |measured - reference| <= tolerance,
# in the value's own unit. Keys are single words; '#' lines and blank lines are left out.
# The script chooses each tolerance (above the run-to-run round-off scatter of the
# metric, below the changes a default makes) and says why in a comment beside it.
GOLDEN=${GOLDEN:-tests/golden}

# golden_check NAME HEADLINES [TARGET]: HEADLINES against GOLDEN/validate_NAME.ref (lines
# "key value"; the tolerances stay the script's). Prints measured, reference, difference
# and tolerance of every key; a value outside its tolerance, a key missing on either side
# or a value that is not a finite number make the script exit 1 (call it after the report
# section is written). With GOLDEN_UPDATE=1, or when the reference does not exist yet, it
# writes the reference instead (every value must be a number) and says so; a missing
# reference is not written under VALIDATE_NO_RUN=1 (the study may be unfinished) unless
# GOLDEN_UPDATE=1. TARGET (default validate-NAME) is the make target named in the messages.
golden_check() {
    local name=$1 hl=$2 target=${3:-validate-${1//_/-}}
    local ref=$GOLDEN/validate_$name.ref who st=0 out
    who=$(basename "$0")
    # the headline file itself: four fields, kind rel or abs, a number >= 0 as tolerance,
    # each key once, at least one line (an error here is the calling script's)
    out=$(awk -v f="$hl" '
        function isnum(s) { return s ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ }
        /^[ \t]*(#|$)/ { next }
        { n++
          if (NF != 4) { printf "  %s:%d: %d fields, not 4 (key value kind tolerance): %s\n", f, FNR, NF, $0; bad++; next }
          if ($3 != "rel" && $3 != "abs") { printf "  %s:%d: kind %s, not rel or abs\n", f, FNR, $3; bad++ }
          if (!isnum($4) || $4 < 0) { printf "  %s:%d: tolerance %s is not a number >= 0\n", f, FNR, $4; bad++ }
          if ($1 in seen) { printf "  %s:%d: key %s given twice\n", f, FNR, $1; bad++ }
          seen[$1] = 1 }
        END { if (n == 0) { printf "  %s: no headline numbers\n", f; bad++ }
              exit bad > 0 }' "$hl") || st=$?
    if [ $st -ne 0 ]; then
        echo "$out"
        echo "$who: golden_check $name: bad headline file (above)" >&2
        exit 1
    fi
    if [ "${GOLDEN_UPDATE:-0}" = 1 ] || [ ! -f "$ref" ]; then
        if [ ! -f "$ref" ] && [ "${VALIDATE_NO_RUN:-0}" = 1 ] && [ "${GOLDEN_UPDATE:-0}" != 1 ]; then
            echo "golden: no reference $ref yet; not written under VALIDATE_NO_RUN=1 (the study may be unfinished): make $target writes it"
            return 0
        fi
        # a reference holds numbers only
        out=$(awk '/^[ \t]*(#|$)/ { next }
                   $2 !~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ { printf "  %s = %s is not a number\n", $1, $2; bad++ }
                   END { exit bad > 0 }' "$hl") || st=$?
        if [ $st -ne 0 ]; then
            echo "$out"
            echo "$who: golden_check $name: not written, a reference holds numbers only: $ref left as it was" >&2
            exit 1
        fi
        local what="rewritten (GOLDEN_UPDATE=1)"
        [ -f "$ref" ] || what="no reference yet: written, commit it"
        mkdir -p "$(dirname "$ref")"
        {
            echo "# $ref: the headline numbers of make $target ($who), one \"key value\" a line"
            echo "# written by golden_check (scripts/validation_lib.sh) at commit $(git describe --always --dirty 2>/dev/null || echo unknown), $(date -u +%Y-%m-%dT%H:%M:%SZ), from $RESULTS"
            echo "# regenerate with: GOLDEN_UPDATE=1 make $target, in a commit that says why; the tolerances are in $who"
            awk '/^[ \t]*(#|$)/ { next } { print $1, $2 }' "$hl"
        } >"$ref.tmp"
        mv "$ref.tmp" "$ref"
        echo "golden: $ref $what ($(grep -vc '^#' "$ref") values)"
        return 0
    fi
    awk -v refname="$ref" '
        function isnum(s) { return s ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ }
        function abs(x) { return x < 0 ? -x : x }
        function row(k, m, r, d, t, res) { printf "  %-36s %12s %12s %22s %14s  %s\n", k, m, r, d, t, res }
        /^[ \t]*(#|$)/ { next }
        FILENAME == ARGV[1] { if ($1 in ref) dup[$1] = 1; else rorder[++nr] = $1; ref[$1] = $2; next }
        { key[++nh] = $1; val[nh] = $2; kind[nh] = $3; tol[nh] = $4; have[$1] = 1 }
        END {
            printf "golden: %d headline numbers against %s\n", nh, refname
            row("key", "measured", "reference", "difference", "tolerance", "")
            for (i = 1; i <= nh; i++) {
                k = key[i]; m = val[i]; t = (kind[i] == "rel") ? sprintf("%g %% (rel)", 100 * tol[i]) : sprintf("%g (abs)", tol[i])
                if (k in dup) { row(k, m, ref[k], "-", t, "FAIL: twice in the reference"); bad++; continue }
                if (!(k in ref)) { row(k, m, "-", "-", t, "FAIL: not in the reference"); bad++; continue }
                r = ref[k]
                if (!isnum(m)) { row(k, m, r, "-", t, "FAIL: measured value not a number"); bad++; continue }
                if (!isnum(r)) { row(k, m, r, "-", t, "FAIL: reference not a number"); bad++; continue }
                d = m - r; lim = (kind[i] == "rel") ? tol[i] * abs(r) : tol[i]
                ds = (r != 0) ? sprintf("%+.4g (%+.2f %%)", d, 100 * d / abs(r)) : sprintf("%+.4g", d)
                if (abs(d) <= lim) row(k, m, r, ds, t, "ok")
                else { row(k, m, r, ds, t, "FAIL: outside the tolerance"); bad++ }
            }
            for (j = 1; j <= nr; j++) if (!(rorder[j] in have)) { row(rorder[j], "-", ref[rorder[j]], "-", "-", "FAIL: missing from the results"); bad++; miss++ }
            if (bad) printf "golden: %d of %d FAILED\n", bad, nh + miss
            else printf "golden: all %d within their tolerance\n", nh
            exit bad > 0 }' "$ref" "$hl" || st=$?
    if [ $st -ne 0 ]; then
        {
            echo "$who: headline numbers differ from $ref (above): a default or the code changed"
            echo "  the results. If the change is meant, the reference must be regenerated on purpose:"
            echo "  GOLDEN_UPDATE=1 make $target, in a commit that says why. (The report section is written.)"
        } >&2
        exit 1
    fi
}

# golden_pick VALUES: the headline file of the spec on stdin, lines "key kind tolerance"
# ('#' comments: the reasons for the tolerances), each key with its value from VALUES
# ("key value" lines); a key VALUES lacks gets "missing", which golden_check fails.
golden_pick() {
    awk 'FILENAME == ARGV[1] { v[$1] = $2; next }
         /^[ \t]*(#|$)/ { next }
         { print $1, ($1 in v) ? v[$1] : "missing", $2, $3 }' "$1" -
}
