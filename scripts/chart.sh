#!/usr/bin/env bash
# scripts/chart.sh -- `make chart`: wall time on this machine against error, for the
# flume case I25-H2 and for the Bingham dam break, with the Pareto front marked.
#
#   flume: the four resolutions of configs/studies/conv_flume.cfg (split integrator, cfl 1.5)
#          and the variants of configs/studies/chart_flume.cfg at dx = 1 cm (RK4, cfl 1, h/dx
#          1.5, gamma_c 1 and 0.01 1/s), configs/studies/chart_leapfrog.cfg (the leapfrog
#          split integrator at cfl 1, 10 and 6.67 mm: plain, merged, merged with RKL1),
#          the I25-H2 runs of configs/studies/refine_theta25.cfg (the fast path at 1 cm
#          and 5 mm, uniform and with a refinement zone at half the spacing around the
#          dam) and configs/studies/chart_paper.cfg (2.5 mm: the paper preset, the same
#          with numerics.viscous_every = 2, and paper_rk4), all with the default scheme; error of Hj, Qp and RE relative to
#          the finest and most accurate run, chart_paper's I25-H2-paper_rk4 (2.5 mm,
#          rk4_rkl2); the point's error is the largest of the three. (EB needs a
#          free-flow run with the same settings: only some runs have one, so EB is
#          listed, not charted.) chart_paper adopts test_program's, every_theta25's and
#          paper_theta25's runs where they are done (dfsph-sweep import: the same
#          resolved configurations), else runs them (~15, ~14 and ~50 min, 1 thread each).
#   dam break: the cases of configs/studies/val_dambreak_bingham.cfg; error = the largest
#          |X(T) - X_ref(T)| over the snapshots, relative to X_ref at the end, against
#          the finest run with the smallest cut-off (g0.001: H/dx = 20, gamma_c = 0.001).
#
# It runs what it needs first (scripts/validate_dambreak.sh, validate_flume.sh and the
# chart_flume study; all resumable, no-ops when done), writes the points into the
# databases (table chart_points of results/chart_flume.db) and the section "Speed
# against accuracy" of reports/validation/report.md with the figure speed_accuracy.png.
#
# Pareto front: a point is on it when no other point is both faster and more accurate.
set -eu
cd "$(dirname "$0")/.."
. scripts/validation_lib.sh

./scripts/validate_dambreak.sh >/dev/null
./scripts/validate_flume.sh conv_flume >/dev/null
run_study chart_flume 4   # 4: a variant that fails (a blow-up) is listed, not charted
run_study chart_leapfrog 4
run_study refine_theta25 4
if [ "${VALIDATE_NO_RUN:-0}" != 1 ]; then
    "$BIN/dfsph-sweep" init configs/studies/chart_paper.cfg --results "$RESULTS"
    for src in test_program every_theta25 paper_theta25; do   # the same runs, where they are done
        if [ -f "$RESULTS/$src.db" ]; then
            "$BIN/dfsph-sweep" import chart_paper "$src" --results "$RESULTS"
        fi
    done
fi
run_study chart_paper 4
for st in chart_flume chart_leapfrog refine_theta25 chart_paper; do
    "$BIN/dfsph-post" "$RESULTS/$st.db" --no-figures --quiet --reports "$REPORT/$st" --tables "$RESULTS/$st" \
        --uncertainty none
done

T=$(mktemp -d /tmp/dfsph-chart.XXXXXX)
trap 'rm -rf "$T"' EXIT
Q="SELECT pc.case_id, printf('%.1f', pc.wall_s), pc.dx_m, COALESCE(m.hj_m, 'nan'), COALESCE(m.qp_m2_s, 'nan'),
   COALESCE(m.re_pct, 'nan'), COALESCE(m.eb, 'nan') FROM post_cases pc JOIN metrics m ON m.case_id = pc.case_id
   WHERE pc.status = 'done'"
# the reference: the slow path at the reference resolution (chart_paper.cfg)
REF=I25-H2-paper_rk4
# flume_points STUDY PREFIX [WHERE]: "prefix+id wall dx Hj Qp RE EB threads" per done case
# (threads: the run's timing.txt; walls of 2-thread runs are marked in the tables)
flume_points() {
    sqlite3 -separator ' ' "$RESULTS/$1.db" "$Q ${3:-}" | while read -r id rest; do
        thr=$(awk '$1 == "threads" { print $2 }' "$RESULTS/$1/$id/timing.txt" 2>/dev/null)
        echo "$2$id $rest ${thr:-1}"
    done
}
{
    flume_points conv_flume split_cfl1.5_ "AND pc.case_id LIKE 'I25-H2-%'"
    flume_points chart_flume dx10_
    flume_points chart_leapfrog leapfrog_cfl1_
    flume_points refine_theta25 fast_cfl1_ "AND pc.case_id LIKE '%I25-H2'"
    flume_points chart_paper ""
} >"$T/flume"
grep -q "^$REF " "$T/flume" || { echo "chart: no finished $REF in $RESULTS/chart_paper.db"; exit 1; }
awk -v ref="$REF" '
    NR == FNR { if ($1 == ref) { h = $4; q = $5; r = $6; e = $7 } next }
    { eh = ($4 - h) / h; eq = ($5 - q) / q; er = ($6 - r) / r
      ee = ($7 == "nan" || e == "nan") ? "nan" : sprintf("%.4f", ($7 - e) / e)
      m = (eh < 0 ? -eh : eh); if ((eq < 0 ? -eq : eq) > m) m = (eq < 0 ? -eq : eq); if ((er < 0 ? -er : er) > m) m = (er < 0 ? -er : er)
      printf "%s %s %.4f %.4f %.4f %s %.4f %d\n", $1, $2, eh, eq, er, ee, m, $8 }' "$T/flume" "$T/flume" >"$T/flume_err"

B=$RESULTS/val_dambreak_bingham.db
BREF=g0.001
sqlite3 -separator ' ' "$B" "SELECT v.case_id, v.t_s, v.x_bulk_m FROM validation_front v JOIN cases c ON c.id = v.case_id
                             WHERE c.status = 'done' ORDER BY v.case_id, v.t_s" >"$T/fronts"
sqlite3 -separator ' ' "$B" "SELECT id, printf('%.1f', wall_s) FROM cases WHERE status = 'done'" >"$T/bwall"
awk -v ref="$BREF" '
    FILENAME == ARGV[1] { W[$1] = $2; next }
    { id = $1; if (!(id in n)) ids[++ni] = id; n[id]++; t[id, n[id]] = $2; x[id, n[id]] = $3 }
    END {
      if (!(ref in n)) { print "no reference" > "/dev/stderr"; exit 1 }
      # X_ref at the end: the front from the block back, L taken out by differences
      xe = x[ref, n[ref]] ; x0 = x[ref, 1]
      for (a = 1; a <= ni; a++) { id = ids[a]; e = 0
        for (i = 1; i <= n[id]; i++) {        # the reference interpolated at this case s times
          tv = t[id, i]; k = 2; while (k < n[ref] && t[ref, k] < tv) k++
          xr = x[ref, k - 1] + (x[ref, k] - x[ref, k - 1]) * (tv - t[ref, k - 1]) / (t[ref, k] - t[ref, k - 1])
          if (tv > t[ref, n[ref]]) xr = x[ref, n[ref]]
          d = x[id, i] - xr; if (d < 0) d = -d; if (d > e) e = d }
        printf "%s %s %.4f\n", id, W[id], e / (xe - x0) } }' "$T/bwall" "$T/fronts" >"$T/bingham_err"

# the Pareto front of "name wall ... err ..." (err in column COL)
pareto() { sort -k2,2g "$1" | awk -v c="$2" '{ if (NR == 1 || $c < best) { best = $c; print $0, "yes" } else print $0, "no" }'; }
pareto "$T/flume_err" 7 >"$T/flume_p"
pareto "$T/bingham_err" 3 >"$T/bingham_p"

sqlite3 "$RESULTS/chart_flume.db" "CREATE TABLE IF NOT EXISTS chart_points (scene TEXT NOT NULL, point TEXT NOT NULL,
    wall_s REAL, error REAL, pareto INTEGER NOT NULL, PRIMARY KEY (scene, point))"
{ echo "scene,point,wall_s,error,pareto"
  awk '{ printf "flume,%s,%s,%s,%d\n", $1, $2, $7, $9 == "yes" }' "$T/flume_p"
  awk '{ printf "dambreak,%s,%s,%s,%d\n", $1, $2, $3, $4 == "yes" }' "$T/bingham_p"; } >"$T/points.csv"
sqlite3 "$RESULTS/chart_flume.db" "DROP TABLE IF EXISTS temp.p" ".import --csv --schema temp $T/points.csv p" \
    "BEGIN; DELETE FROM chart_points; INSERT INTO chart_points SELECT scene, point, wall_s, error, pareto FROM temp.p; COMMIT;"

# labels without "_" (gnuplot reads it as a subscript)
awk '{ l = $1; gsub(/_/, " ", l); if ($8 > 1) l = l " (" $8 " thr)"
       printf "%s %s \"%s\" %d\n", $2, 100 * $7, l, ($9 == "yes") }' "$T/flume_p" >"$REPORT/chart_flume.dat"
awk '$9 == "yes" { print $2, 100 * $7 }' "$T/flume_p" >"$REPORT/chart_flume_front.dat"
awk '{ l = $1; gsub(/_/, " ", l); printf "%s %s \"%s\"\n", $2, 100 * $3, l }' "$T/bingham_p" >"$REPORT/chart_bingham.dat"
awk '$4 == "yes" { print $2, 100 * $3 }' "$T/bingham_p" >"$REPORT/chart_bingham_front.dat"
if command -v gnuplot >/dev/null; then
    render_figure "$REPORT/speed_accuracy" 1200,480 <<EOF
set multiplot layout 1,2
set logscale x
set grid
set xlabel "wall time on this machine, 1 thread (s)"
set key top right
set title "flume I25-H2 (reference: $REF)" noenhanced
set ylabel "largest relative error of Hj, Qp, RE (%)"
plot "$REPORT/chart_flume.dat" u 1:2 w p pt 7 ps 1.3 t "runs", "" u 1:2:3 w labels noenhanced offset 0,1 font ",8" notitle, \
     "$REPORT/chart_flume_front.dat" u 1:2 w l lw 2 lc rgb "red" t "Pareto front"
set title "Bingham dam break (reference: H/dx = 20, gamma_c = 0.001 1/s)"
set ylabel "largest |X - X_{ref}| / X_{ref}(end) (%)"
plot "$REPORT/chart_bingham.dat" u 1:2 w p pt 7 ps 1.3 t "runs", "" u 1:2:3 w labels noenhanced offset 0,1 font ",8" notitle, \
     "$REPORT/chart_bingham_front.dat" u 1:2 w l lw 2 lc rgb "red" t "Pareto front"
unset multiplot
EOF
fi

{
    echo "<!-- chart:begin (scripts/chart.sh writes this section) -->"
    echo "## Speed against accuracy"
    echo
    echo "Wall time of each run on this 2-core machine (one thread per run where the threads column"
    echo "says 1, other runs beside it: walls are comparable within a study, roughly across)"
    echo "against its error relative to the reference run, the slow path at 2.5 mm (error 0 by"
    echo "definition, shown for its cost); points in the database"
    echo "\`$RESULTS/chart_flume.db\`, table \`chart_points\`. Regenerate: \`make chart\`."
    echo
    echo "### Flume I25-H2 (reference $REF)"
    echo
    echo "| run | wall s | threads | Hj | Qp | RE | EB | largest of Hj, Qp, RE | Pareto |"
    echo "|---|---:|---:|---:|---:|---:|---:|---:|---|"
    awk '{ printf "| %s | %s | %d | %+.1f %% | %+.1f %% | %+.1f %% | %s | %.1f %% | %s |\n", $1, $2, $8, 100 * $3,
           100 * $4, 100 * $5, ($6 == "nan" ? "-" : sprintf("%+.1f %%", 100 * $6)), 100 * $7, $9 }' "$T/flume_p"
    for st in chart_flume chart_leapfrog refine_theta25 chart_paper; do
        case $st in chart_flume) pre=dx10_ ;; chart_leapfrog) pre=leapfrog_cfl1_ ;; refine_theta25) pre=fast_cfl1_ ;; *) pre= ;; esac
        sqlite3 -separator ' ' "$RESULTS/$st.db" "SELECT id, printf('%.4g', sim_time), exit_code FROM cases
            WHERE status = 'failed' ORDER BY seq" | while read -r id t code; do
            echo
            echo "Failed, not charted: $pre$id, exit $code at t = $t s (\`dfsph-sweep status $st\`)."
        done
    done
    echo
    echo "### Bingham dam break (reference $BREF)"
    echo
    echo "| run | wall s | largest front error | Pareto |"
    echo "|---|---:|---:|---|"
    awk '{ printf "| %s | %s | %.1f %% | %s |\n", $1, $2, 100 * $3, $4 }' "$T/bingham_p"
    echo
    echo "![wall time against error](speed_accuracy.png)"
    echo
    echo "Recommendation and discussion: docs/validation.md."
    echo
    echo "(generated $(date -u +%Y-%m-%d) by $(git describe --always --dirty 2>/dev/null || echo unknown))"
    echo "<!-- chart:end -->"
} >"$T/section"
report_section chart "$T/section" "$REPORT/report.md"
sed -n '/^| run/,/^$/p' "$T/section"
echo "chart: $REPORT/speed_accuracy.png, $REPORT/report.md"

# Headline numbers against tests/golden/validate_chart.ref (golden_check,
# scripts/validation_lib.sh): how many points each chart holds, the Hj error of the
# leapfrog runs at 6.67 mm and the front error of four dam-break runs (in per cent
# points). No wall time (it is the machine's) and no Qp error (the outlet's scatter).
{
    printf 'flume.points %d\nbingham.points %d\n' "$(wc -l <"$T/flume_p")" "$(wc -l <"$T/bingham_p")"
    awk '{ n = $1; sub(/^leapfrog_cfl1_I25-H2-/, "leapfrog_", n); printf "flume.%s.hj_err_pct %.4g\n", n, 100 * $3 }' "$T/flume_p"
    awk '{ printf "bingham.%s.err_pct %.4g\n", $1, 100 * $3 }' "$T/bingham_p"
} >"$T/values"
golden_pick "$T/values" >"$T/headlines" <<'EOF'
# A point lost (a run that failed) or added changes the chart.
flume.points abs 0
bingham.points abs 0
# Hj of a run against the 2.5 mm slow-path reference: both carry Hj's round-off scatter
# (1.3-2.2 % a run at 5 mm, docs/performance.md), their difference ~sqrt(2) times:
# 6 points; the 10 mm runs (Hj scatters by 8 % at 1 cm) are left out. The paper
# preset's Hj was +1.8 % of the slow path's when it became the preset (2026-12-24).
flume.leapfrog_dx6.7.hj_err_pct abs 6
flume.leapfrog_dx6.7-merge.hj_err_pct abs 6
flume.leapfrog_dx6.7-merge-rkl1.hj_err_pct abs 6
flume.I25-H2-paper.hj_err_pct abs 6
flume.fast_cfl1_U-I25-H2.hj_err_pct abs 6
flume.fast_cfl1_Z-I25-H2.hj_err_pct abs 6
# The largest |X - X_ref| over the history, over X_ref's run-out (~9.5 H): the converged
# cut-offs end within 0.4 % of each other, ~0.4 points of this error for each of the run
# and the reference; the surface rule moved g0.1's and r10's by 2.5 and 2.4 points.
bingham.g0.1.err_pct abs 1.5
bingham.r10.err_pct abs 1.5
bingham.r15.err_pct abs 1.5
bingham.leapfrog_merge_rkl1.err_pct abs 1.5
EOF
golden_check chart "$T/headlines" chart
