#!/usr/bin/env bash
# scripts/validate_slot.sh -- `make validate-slot`: the bottom outlet as a slot. The
# flume's debris driven through a 1 cm gap between no-slip plates (the H1 outlet's
# height) by a steady pressure gradient, at 4, 8, 16 and 32 particles across, for
# three plug shares 2 tau_y / (G d) = 0.2, 0.4, 0.6 (configs/studies/conv_slot.cfg; and at
# h/dx = 1.5 instead of 2, to 16 across, configs/studies/conv_slot_h15.cfg),
# against the closed form of plane Herschel-Bulkley Poiseuille flow (model.md §5,
# tests/check_poiseuille.c). What it measures is what an outlet Hc/dx particles high
# passes under a given head, whatever the flume upstream does: the resolution a
# designer's Qp needs. Interrupt it at any time; run it again to resume.
#
# For every finished case: the discharge per unit width q against the closed form's
# (its error in %), the L2 error of u_x, into table validation_slot of
# RESULTS/conv_slot.db and the section "The outlet as a slot" of
# reports/validation/report.md, with the observed order of |error| between
# neighbouring resolutions, p = ln(e1/e2) / ln 2.
#
# Environment: RESULTS (default results), REPORT (default reports/validation).
set -eu
cd "$(dirname "$0")/.."
. scripts/validation_lib.sh

run_study conv_slot
run_study conv_slot_h15 4   # exit 4: its thin-plug 4-across case blows up, a result here

T=$(mktemp -d /tmp/dfsph-val.XXXXXX)
trap 'rm -rf "$T"' EXIT
: >"$T/all"; : >"$T/failed"
for st in conv_slot conv_slot_h15; do
    db=$RESULTS/$st.db
    sqlite3 "$db" "CREATE TABLE IF NOT EXISTS validation_slot (case_id TEXT PRIMARY KEY, plug REAL NOT NULL,
                   across INTEGER NOT NULL, dx_m REAL NOT NULL, q_m2_s REAL NOT NULL, q_exact_m2_s REAL NOT NULL,
                   q_err_pct REAL NOT NULL, l2 REAL NOT NULL, wall_s REAL)"
    for id in $(sqlite3 "$db" "SELECT id FROM cases WHERE status = 'done' ORDER BY seq"); do
        d=$RESULTS/$st/$id
        "$TESTBIN/check_poiseuille" "$d/final.h5" 1 >"$T/out" || true
        across=$(sed -n 's/.* particles, \([0-9]*\) across.*/\1/p' "$T/out")
        read -r q qe err < <(sed -n 's/.*discharge q = \([^ ]*\) m^2\/s (closed form \([^)]*\)): error \([^ ]*\) %.*/\1 \2 \3/p' "$T/out")
        l2=$(awk '/L2 error of u_x/ { for (i = 1; i <= NF; i++) if ($i == "(tolerance") print $(i - 1) }' "$T/out")
        wall=$(awk '$1 == "wall" { print $2 }' "$d/timing.txt" 2>/dev/null || true)
        plug=$(awk -v id="$id" 'BEGIN { sub(/^p/, "", id); sub(/-.*/, "", id); printf "%.2f", id / 100 }')
        hdx=$(sqlite3 "$db" "SELECT config FROM cases WHERE id = '$id'" | sed -n 's/.*h_over_dx = \([0-9.]*\).*/\1/p' | head -n 1)
        [ -n "$err" ] && [ -n "$l2" ] && [ -n "$across" ] && [ -n "$hdx" ] ||
            { cat "$T/out"; echo "validate_slot: no discharge for $st/$id"; exit 1; }
        dx=$(awk -v a="$across" 'BEGIN { printf "%.17g", 0.01 / a }')
        sqlite3 "$db" ".parameter set @id '$id'" ".parameter set @p $plug" ".parameter set @n $across" \
            ".parameter set @dx $dx" ".parameter set @q $q" ".parameter set @qe $qe" ".parameter set @e $err" \
            ".parameter set @l2 $l2" ".parameter set @w ${wall:-NULL}" \
            "INSERT OR REPLACE INTO validation_slot VALUES (@id, @p, @n, @dx, @q, @qe, @e, @l2, @w)"
        echo "$hdx $plug $across $dx $q $qe $err $l2 ${wall:-0}" >>"$T/all"
    done
    # runs that ended in a failure (a blow-up is a result here: where the scheme stops working)
    sqlite3 -separator ' ' "$db" "SELECT '$st', id, exit_code, replace(substr(error, 1, 160), char(10), ' ')
                                  FROM cases WHERE status = 'failed' ORDER BY seq" >>"$T/failed"
done

awk '{ k = $1 " " $2; n[k]++; H[k] = $1; P[k] = $2; A[k, n[k]] = $3; D[k, n[k]] = $4; Q[k, n[k]] = $5; QE[k, n[k]] = $6
       E[k, n[k]] = $7; L[k, n[k]] = $8; W[k, n[k]] = $9; if (!(k in seen)) { seen[k] = 1; order[++nk] = k } }
     function abs(x) { return x < 0 ? -x : x }
     END {
       printf "| h/dx | plug share | across (Hc/dx) | dx (mm) | q (m²/s) | closed form | q error | order of \\|q error\\| | L2 of u_x | wall s |\n"
       printf "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n"
       for (j = 1; j <= nk; j++) { k = order[j]
         for (i = 1; i <= n[k]; i++) {
           p = (i > 1 && E[k, i] != 0 && E[k, i - 1] != 0) ? sprintf("%.2f", log(abs(E[k, i - 1] / E[k, i])) / log(D[k, i - 1] / D[k, i])) : "-"
           printf "| %.1f | %.1f | %d | %.4g | %.4g | %.4g | %+.1f %% | %s | %.3g | %.1f |\n", H[k], P[k], A[k, i], 1000 * D[k, i], Q[k, i], QE[k, i], E[k, i], p, L[k, i], W[k, i] } } }' \
    "$T/all" >"$T/table"
if [ -s "$T/failed" ]; then
    { echo; awk '{ st = $1; id = $2; ex = $3; $1 = $2 = $3 = ""; sub(/^ +/, "")
                   printf "- %s %s: no result, exit %s: %s\n", st, id, ex, $0 }' "$T/failed"; } >>"$T/table"
fi

# The flume's small outlets read as slots (tests/outlet_head.c): the head across the
# outlet in the last snapshot (t = 5 s, the residual discharge's time) of the 2.5 mm
# runs of configs/studies/fast_theta25.cfg and fast_theta15_35.cfg where they have run,
# and what the closed form passes under it, beside the run's Qr (its table2.csv, by
# dfsph-post) and the study's (tests/data/paper_table2_theta25.tsv, theta = 25 only).
: >"$T/flume"
for st in fast_theta25 fast_theta15_35; do
    [ -f "$RESULTS/$st.db" ] || continue
    tab=$RESULTS/$st/table2.csv
    # always: a case may have finished since (the database's mtime does not say so in WAL mode)
    "$BIN/dfsph-post" "$RESULTS/$st.db" --uncertainty none --no-figures --tables "$RESULTS/$st" >/dev/null || true
    for id in $(sqlite3 "$RESULTS/$st.db" "SELECT id FROM cases WHERE status = 'done' AND hc_m > 0 AND hc_m < 0.035 ORDER BY seq"); do
        d=$RESULTS/$st/$id
        last=$(ls "$d"/snap_*.h5 2>/dev/null | sort | tail -n 1)
        [ -n "$last" ] || continue
        read -r t _ _ G plug _ qsim qslot hcdx < <("$TESTBIN/outlet_head" "$last" | tail -n 1)
        qr=$(awk -F, -v id="$id" 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next } $c["run"] == id { print $c["qr_m2_s"] }' "$tab" 2>/dev/null)
        pub=$(awk -F'\t' -v id="$id" '!/^#/ && $1 == id { print $10 }' tests/data/paper_table2_theta25.tsv)
        echo "$id $hcdx $t $G $plug $qsim $qslot ${qr:--} ${pub:--}" >>"$T/flume"
    done
done
if [ -s "$T/flume" ]; then
    awk 'function pct(a, b) { return (a == "-" || b == "-" || b == 0) ? "-" : sprintf("%+.0f %%", 100 * (a - b) / b) }
         BEGIN { printf "| case | Hc/dx | t (s) | G (kPa/m) | plug share | q in the slot (m²/s) | closed form under G | slot vs closed form | Qr (table2) | study Qr | closed form vs study |\n"
                 printf "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n" }
         { printf "| %s | %.0f | %.2f | %.1f | %.2f | %.3g | %.3g | %s | %s | %s | %s |\n", $1, $2, $3, $4 / 1000, $5, $6, $7,
                  pct($6, $7), $8, $9, pct($7, $9) }' "$T/flume" >"$T/flume_table"
else
    echo "(no 2.5 mm flume runs in $RESULTS: \`make reference-theta25\` makes the theta = 25 deg ones)" >"$T/flume_table"
fi

{
    echo "<!-- slot:begin (scripts/validate_slot.sh writes this section) -->"
    echo "## The outlet as a slot"
    echo
    echo "The flume's debris (ρ0 = 1157 kg/m³, τy = 90 Pa, K = 4.526 Pa sᴺ, N = 0.795, γ̇c = 0.1 s⁻¹;"
    echo "h/dx = 2) between no-slip plates 1 cm apart (the H1 outlet's height), periodic along the"
    echo "gap, driven from rest to the steady state (0.5 s) by a pressure gradient G = ρ0 g set by the"
    echo "share of the gap the unyielded plug takes, 2 τy / (G d); discharge per unit width q against"
    echo "the closed form's (configs/studies/conv_slot.cfg, database \`$RESULTS/conv_slot.db\`, table"
    echo "\`validation_slot\`). Hc/dx = 4 is the H1 outlet at the reference dx = 2.5 mm, 8 the H2"
    echo "outlet. The rows at h/dx = 1.5 are configs/studies/conv_slot_h15.cfg, the same to 16 across."
    echo "Regenerate: \`make validate-slot\`."
    echo
    cat "$T/table"
    echo
    echo "The flume's outlets up to 3 cm as slots, at t = 5 s (the residual discharge), in the 2.5 mm runs"
    echo "(tests/outlet_head.c: G from the mean pressures within the outlet's height 3 cm either side of"
    echo "the 5 cm thick barrier; q in the slot = the mean x-velocity of its particles times Hc):"
    echo
    cat "$T/flume_table"
    echo
    echo "Discussion: docs/validation.md, \"The outlet as a slot\"."
    echo
    echo "(generated $(date -u +%Y-%m-%d) by $(git describe --always --dirty 2>/dev/null || echo unknown))"
    echo "<!-- slot:end -->"
} >"$T/section"
rep=$REPORT/report.md
report_section slot "$T/section" "$rep"
cat "$T/table" "$T/flume_table"
echo "validate_slot: $rep"

# Headline numbers against tests/golden/validate_slot.ref (golden_check,
# scripts/validation_lib.sh): the discharge error at 4 and 16 across for the thinnest
# and the thickest plug, in percentage points (abs 1: a steady laminar flow, so a change
# of summation order moves it by round-off only, expected, not measured; the resolution
# moves it by 9 to 60 points between neighbouring levels, h/dx or the wall treatment
# would move it by several).
awk '$1 == 2 { printf "p%02d.n%d.q_err_pct %.6g\n", 100 * $2 + 0.5, $3, $7 }' "$T/all" >"$T/values"
printf 'p20.n4.q_err_pct abs 1\np20.n16.q_err_pct abs 1\np60.n4.q_err_pct abs 1\np60.n16.q_err_pct abs 1\n' |
    golden_pick "$T/values" >"$T/headlines"
golden_check slot "$T/headlines"
