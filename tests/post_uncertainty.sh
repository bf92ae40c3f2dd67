#!/usr/bin/env bash
# tests/post_uncertainty.sh BIN OUT -- dfsph-post --uncertainty: the numerical
# uncertainty band of each metric from a table gci (the one scripts/validate_flume.sh
# writes), scaled to each case's dx. Called by tests/run.sh (t_post_uncertainty).
#
# The study: three very short runs of the flume (0.05 s; the dam, both sections and
# the retention abscissa moved next to the block so that every metric has a value):
# I25 (free flow, dx = 0.02 m), I25-H0 (closed, dx = 0.015 m), I25-H2 (open, Hc =
# 2 cm, dx = 0.01 m), and I25-H4 (pending: no results, no band). The database is built
# as dfsph-sweep builds it (tests/post_fixture.sh). A table gci with known numbers
# (fine level dx = 6.67 mm, so the cases are 3, 2.25 and 1.5 times coarser) gives
# bands that this script computes again in awk:
#   band_rel = gci_fine_rel (dx/dx_fine)^min(p, 2) (monotone, p set), gci_fine_rel otherwise
#   band     = band_rel |value|
# both stored to 2 significant digits (pipeline/post/post_util.c, post_round), the band
# rounded from the unrounded band_rel.
# It checks the table uncertainty, "value ± band" in table2.md, the columns
# <metric>_band of table2.csv, the report's paragraph, the default database
# (ROOT/results/conv_flume.db), bad databases (exit 2, nothing written), and that
# --uncertainty none gives the outputs of a run without any gci, byte for byte.
set -u
BIN=$1
OUT=$2
SOLVE="$BIN/dfsph-solve"
POST="$BIN/dfsph-post"
. tests/post_fixture.sh
mkdir -p "$OUT"
fail=0

S=$OUT/study
rm -rf "$S"
mkdir -p "$S/results/unc" "$S/cfg"
DB=$S/results/unc.db
R=results/unc
GEOM=(solids.barrier.x0=0.60 solids.barrier.x1=0.65 monitors.sections.I.x0=0.45 monitors.sections.I.x1=0.48
      monitors.sections.II.x0=0.65 monitors.sections.II.x1=0.67 monitors.upstream_x=0.60 time.end=0.05
      output.interval=0 gravity.theta_deg=25)
# case ID DX KIND HC STATUS EXTRA...: its files, its run (status done), its row
case_add() {
    local id=$1 dx=$2 kind=$3 hc=$4 status=$5
    shift 5
    printf '%s\n' "${GEOM[@]}" "resolution.dx=$dx" "$@" >"$S/cfg/$id.ov"
    local args=() kv
    while read -r kv; do args+=(--set "$kv"); done <"$S/cfg/$id.ov"
    "$SOLVE" flume --print-config "${args[@]}" >"$S/cfg/$id.cfg" || return 1
    if [ "$status" = done ]; then
        "$SOLVE" flume --out "$S/$R/$id" --threads 1 --quiet "${args[@]}" || return 1
    fi
    post_db_add_case "$DB" "$id" 25 "$hc" "$kind" "$status" "$R/$id" "$S/cfg/$id.ov" "$S/cfg/$id.cfg" NULL
}
post_db_create "$DB" unc
t0=$SECONDS
case_add I25 0.02 free NULL done solids.barrier.enabled=false || { echo "  the solver failed  FAIL"; exit 1; }
case_add I25-H0 0.015 closed 0 done solids.barrier.y0=0 || { echo "  the solver failed  FAIL"; exit 1; }
case_add I25-H2 0.01 open 0.02 done solids.barrier.y0=0.02 || { echo "  the solver failed  FAIL"; exit 1; }
case_add I25-H4 0.01 open 0.04 pending solids.barrier.y0=0.04 || exit 1
echo "  3 runs of 0.05 s at dx = 0.02, 0.015, 0.01 m: $((SECONDS - t0)) s"
DX_OF="I25=0.02 I25-H0=0.015 I25-H2=0.01"

# the known numbers: metric kind convergence order_p gci_fine_rel safety ("" = NULL)
DXF=0.0066666666666666667
GCI_ROWS="hmax_m free monotone 1.5 0.04 1.25
umax_m_s free oscillatory - 0.1 3
fr free monotone 2.6 0.02 1.25
re_pct free monotone 1.1 - 1.25
hj_m free monotone 1.0 0.5 1.25
hmax_m closed monotone 1.0 0.05 1.25
hj_m closed divergent - 0.08 3
eb closed monotone - 0 1.25
hj_m open monotone 1.2 0.03 1.25
cj open oscillatory - 0.5 3
qp_m2_s open monotone 0.8 0.07 1.25"
# gci_db FILE: the table as scripts/validate_flume.sh declares it, with GCI_ROWS
gci_db() {
    rm -f "$1"
    sqlite3 "$1" "CREATE TABLE gci (metric TEXT NOT NULL, kind TEXT NOT NULL, case_fine TEXT NOT NULL,
      dx_fine_m REAL NOT NULL, ratio REAL NOT NULL, f1 REAL, f2 REAL, f3 REAL,
      convergence TEXT NOT NULL, order_p REAL, f_extrap REAL, gci_fine_rel REAL, safety REAL NOT NULL,
      PRIMARY KEY (metric, kind));"
    local m k c p g fs fine
    while read -r m k c p g fs; do
        case $k in free) fine=I25-dx6.7 ;; closed) fine=I25-H0-dx6.7 ;; *) fine=I25-H2-dx6.7 ;; esac
        [ "$p" = - ] && p=NULL
        [ "$g" = - ] && g=NULL
        sqlite3 "$1" "INSERT INTO gci VALUES ('$m', '$k', '$fine', $DXF, 1.5, 1.0, 1.1, 1.3, '$c', $p, NULL, $g, $fs)"
    done <<<"$GCI_ROWS"
}
G=$S/gci.db
gci_db "$G"

q() { sqlite3 "$DB" "$1"; }
# snapshot NAME: what dfsph-post writes (its tables, the view, table uncertainty, the files)
snapshot() {
    mkdir -p "$S/snap/$1"
    post_dump "$DB" >"$S/snap/$1/dump"
    sqlite3 "$DB" ".dump uncertainty" >"$S/snap/$1/unc" 2>&1
    cp "$S/results/unc/table2.csv" "$S/results/unc/table2.md" "$S/reports/unc/report.md" "$S/snap/$1/" 2>/dev/null
}
same() { cmp -s "$S/snap/$1/dump" "$S/snap/$2/dump" && cmp -s "$S/snap/$1/table2.csv" "$S/snap/$2/table2.csv" &&
         cmp -s "$S/snap/$1/table2.md" "$S/snap/$2/table2.md" && cmp -s "$S/snap/$1/report.md" "$S/snap/$2/report.md"; }

echo "  --- without any table gci (no ROOT/results/conv_flume.db)"
"$POST" "$DB" --no-figures 2>"$S/post0.err"
expect "exit status" $? 0
grep -q "no uncertainty bands (no $S/results/conv_flume.db)" "$S/post0.err"
expect "summary: no bands, and why" $? 0
expect "table uncertainty: rows" "$(q "SELECT count(*) FROM uncertainty")" 0
grep -h '^| I' "$S/results/unc/table2.md" "$S/reports/unc/report.md" | grep -q "±"
expect "no ± in the rows of table2.md and report.md" $? 1
expect "report.md says it has no uncertainty bands" "$(grep -c '^\*\*No uncertainty bands.\*\*' "$S/reports/unc/report.md")" 1
snapshot base

echo "  --- --uncertainty $G"
"$POST" "$DB" --no-figures --uncertainty "$G" 2>"$S/post1.err"
expect "exit status" $? 0
sed -n 's/.*; \([0-9]* uncertainty bands .*\)/    summary: \1/p' "$S/post1.err"
# the expected bands, computed here: case metric value band band_rel
vals=""
for id in I25 I25-H0 I25-H2; do
    for m in hmax_m umax_m_s fr hj_m qp_m2_s re_pct eb cj; do
        vals="$vals$id $m $(q "SELECT iif($m IS NULL, '-', printf('%.17g', $m)) FROM metrics WHERE case_id = '$id'")
"
    done
done
awk -v dxf=$DXF -v dxs="$DX_OF" -v rows="$GCI_ROWS" '
    BEGIN { n = split(dxs, a, " "); for (i = 1; i <= n; i++) { split(a[i], b, "="); DX[b[1]] = b[2] }
            kind["I25"] = "free"; kind["I25-H0"] = "closed"; kind["I25-H2"] = "open"
            n = split(rows, L, "\n")
            for (i = 1; i <= n; i++) { split(L[i], f, " "); C[f[1], f[2]] = f[3]; P[f[1], f[2]] = f[4]
                                       GG[f[1], f[2]] = f[5]; has[f[1], f[2]] = 1 } }
    NF == 3 && $3 != "-" { k = kind[$1]; if (!has[$2, k] || GG[$2, k] == "-") next
        rel = GG[$2, k]
        if (C[$2, k] == "monotone" && P[$2, k] != "-") { p = P[$2, k] + 0; if (p > 2) p = 2; rel = rel * (DX[$1] / dxf) ^ p }
        v = $3 + 0; printf "%s %s %.17g %.17g %.17g\n", $1, $2, v, sprintf("%.1e", rel * (v < 0 ? -v : v)) + 0,
                           sprintf("%.1e", rel) + 0 }' \
    <<<"$vals" >"$S/expected"
sqlite3 -separator ' ' "$DB" "SELECT case_id, metric, printf('%.17g', value), printf('%.17g', band),
    printf('%.17g', band_rel), dx_case_m, convergence, COALESCE(order_p, '-') FROM uncertainty ORDER BY rowid" \
    >"$S/measured"
echo "    case metric value band band_rel (table uncertainty) | band band_rel (computed here)"
join -j1 <(awk '{ print $1 ":" $2, $3, $4, $5 }' "$S/expected" | sort) \
    <(awk '{ print $1 ":" $2, $3, $4, $5 }' "$S/measured" | sort) >"$S/joined"
awk '{ printf "    %-18s %11.5g %11.5g %9.5g | %11.5g %9.5g\n", $1, $5, $6, $7, $3, $4 }' "$S/joined"
# I25: hmax_m, umax_m_s, fr (re_pct: NULL GCI; hj_m: NULL for a free flow); I25-H0: hmax_m, hj_m
# (eb: NULL here, the free flow's Ek at section II is 0); I25-H2: hj_m, qp_m2_s (0), cj (< 0)
NB=8
expect "bands expected (a value and a GCI for the case's kind)" "$(wc -l <"$S/expected")" $NB
expect "rows of table uncertainty" "$(wc -l <"$S/measured")" $NB
expect "rows matched with the expected ones" "$(wc -l <"$S/joined")" $NB
# relative difference of value, band, band_rel (zero bands exactly zero)
worst=$(awk 'function rd(a, b) { d = a - b; if (d < 0) d = -d; s = (a < 0 ? -a : a); return s > 0 ? d / s : d }
    { for (j = 0; j < 3; j++) { e = rd($(2 + j), $(5 + j)); if (e > w) w = e } } END { if (NR) printf "%.3g", w + 0 }' "$S/joined")
NUM='^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$'  # a finite number: empty means no rows compared
if [[ $worst =~ $NUM ]] && awk -v w="$worst" 'BEGIN { exit !(w <= 1e-12) }'; then pass "value, band, band_rel: worst relative difference $worst (tolerance 1e-12)"
else flunk "value, band, band_rel: worst relative difference $worst (tolerance 1e-12)"; fi
expect "dx_case_m of each row" "$(awk '{ print $1 "=" $6 }' "$S/measured" | sort -u | tr '\n' ' ')" \
    "I25-H0=0.015 I25-H2=0.01 I25=0.02 "
expect "convergence, order_p of I25 fr (stored as given; the band uses p = 2)" \
    "$(q "SELECT convergence || ' ' || order_p FROM uncertainty WHERE case_id = 'I25' AND metric = 'fr'")" "monotone 2.6"
expect "source" "$(q "SELECT source FROM uncertainty WHERE case_id = 'I25-H2' AND metric = 'cj'")" \
    "$G (table gci, case_fine I25-H2-dx6.7)"
expect "no band for the pending case" "$(q "SELECT count(*) FROM uncertainty WHERE case_id = 'I25-H4'")" 0
grep -q "; $NB uncertainty bands from $G (table gci)" "$S/post1.err"
expect "summary: $NB bands and their database" $? 0

# table2.md: "value ± band", both as stored (value to 4 significant digits or 4
# decimals, band to 2 significant digits: %.6g prints them in full)
nmd=0
while read -r id m v b rel; do
    want=$(awk -v v="$v" -v b="$b" 'BEGIN { printf "%.6g ± %.6g", v, b }')
    if grep "^| $id |" "$S/results/unc/table2.md" | grep -qF "| $want |"; then nmd=$((nmd + 1))
    else flunk "table2.md: $id $m should show '$want'"; grep "^| $id |" "$S/results/unc/table2.md"; fi
done <"$S/expected"
expect "table2.md: the bands shown as value ± band" $nmd $NB
expect "table2.md: ± in the rows" "$(grep '^| I' "$S/results/unc/table2.md" | grep -o '±' | wc -l)" $NB
echo "    $(grep '^| I25-H0 |' "$S/results/unc/table2.md")"
expect "table2.md: the header unchanged" "$(sed -n 3p "$S/results/unc/table2.md")" "$(sed -n 3p "$S/snap/base/table2.md")"

# table2.csv: the previous columns unchanged, then one <metric>_band per metric with a band
n0=$(head -1 "$S/snap/base/table2.csv" | tr ',' '\n' | wc -l)
expect "table2.csv: the header" "$(head -1 "$S/results/unc/table2.csv")" \
    "$(head -1 "$S/snap/base/table2.csv"),hmax_m_band,umax_m_s_band,fr_band,hj_m_band,qp_m2_s_band,cj_band"
cut -d, -f1-"$n0" "$S/results/unc/table2.csv" | cmp -s - "$S/snap/base/table2.csv"
expect "table2.csv: the first $n0 columns as without bands" $? 0
hdr=$(head -1 "$S/results/unc/table2.csv")
ncsv=0
while read -r id m v b rel; do
    col=$(tr ',' '\n' <<<"$hdr" | grep -nx "${m}_band" | cut -d: -f1)
    got=$(awk -F, -v id="$id" -v c="${col:-0}" '$1 == id { print $c }' "$S/results/unc/table2.csv")
    if [[ $got =~ $NUM && $b =~ $NUM ]] &&
        awk -v a="$got" -v b="$b" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-12 * (b < 0 ? -b : b)) }'; then
        ncsv=$((ncsv + 1))
    else flunk "table2.csv: $id ${m}_band = '$got' (expected $b)"; fi
done <"$S/expected"
expect "table2.csv: the band values" $ncsv $NB
expect "table2.csv: I25-H4 (pending) band fields empty" \
    "$(awk -F, -v n="$n0" '$1 == "I25-H4" { s = ""; for (j = n + 1; j <= NF; j++) s = s $j; print "[" s "]" }' \
        "$S/results/unc/table2.csv")" "[]"

# report.md
grep -q "Numerical uncertainty (±).\*\* $NB values of Table 2 carry a band, from the table \`gci\` of \`$G\`" \
    "$S/reports/unc/report.md" && grep -q "Assumption, not verified" "$S/reports/unc/report.md" &&
    grep -q "free: I25-dx6.7, closed: I25-H0-dx6.7, open: I25-H2-dx6.7" "$S/reports/unc/report.md" &&
    grep -q "| fr | free | I25-dx6.7 | 0.006667 | monotone | 2.6 | 2 % | 1.25 |" "$S/reports/unc/report.md"
expect "report.md: the paragraph (source, assumption, the gci rows)" $? 0
expect "report.md: ± in Table 2" "$(grep '^| I' "$S/reports/unc/report.md" | grep -o '±' | wc -l)" $NB
expect "report.md: no 'No uncertainty bands' with bands" "$(grep -c 'No uncertainty bands' "$S/reports/unc/report.md")" 0
expect "post_info: the source" "$(q "SELECT value FROM post_info WHERE key = 'uncertainty_source'")" "$G"
snapshot bands

"$POST" "$DB" --no-figures --quiet --uncertainty "$G" 2>"$S/post2.err"
snapshot bands2
same bands bands2 && cmp -s "$S/snap/bands/unc" "$S/snap/bands2/unc"
expect "rerun with the same gci: the same rows and files" $? 0

echo "  --- --uncertainty none"
"$POST" "$DB" --no-figures --uncertainty none 2>"$S/post3.err"
expect "exit status" $? 0
grep -q "no uncertainty bands (--uncertainty none)" "$S/post3.err"
expect "summary: no bands (--uncertainty none)" $? 0
snapshot none
same none base
expect "--uncertainty none: the tables, the view, table2.csv, table2.md and report.md of a run without gci, byte for byte" $? 0
expect "--uncertainty none: table uncertainty emptied" "$(q "SELECT count(*) FROM uncertainty")" 0

echo "  --- the default: ROOT/results/conv_flume.db"
cp "$G" "$S/results/conv_flume.db"
"$POST" "$DB" --no-figures --quiet 2>"$S/post4.err"
expect "exit status" $? 0
expect "default database: bands" "$(q "SELECT count(*) || ' ' || min(source) FROM uncertainty")" \
    "$NB $S/results/conv_flume.db (table gci, case_fine I25-H0-dx6.7)"
sqlite3 "$S/results/conv_flume.db" "UPDATE gci SET gci_fine_rel = -0.04 WHERE metric = 'hmax_m' AND kind = 'free'"
"$POST" "$DB" --no-figures 2>"$S/post5.err"
expect "default database with a bad row: exit status" $? 0
echo "    warning: $(grep warning "$S/post5.err")"
grep -q "warning: $S/results/conv_flume.db: table gci, row 1 (metric 'hmax_m', kind 'free'): gci_fine_rel = -0.04.*the default uncertainty database is unusable, no bands" \
    "$S/post5.err"
expect "default database with a bad row: a warning naming it" $? 0
snapshot default_bad
same default_bad base
expect "default database with a bad row: no bands, outputs as without gci" $? 0
sqlite3 "$S/results/conv_flume.db" "DROP TABLE gci; CREATE TABLE other (x)"
"$POST" "$DB" --no-figures 2>"$S/post6.err"
expect "default database without a table gci: exit status, warnings" "$? $(grep -c warning "$S/post6.err")" "0 0"
grep -q "no uncertainty bands ($S/results/conv_flume.db holds no table gci)" "$S/post6.err"
expect "default database without a table gci: summary" $? 0
echo "junk" >"$S/results/conv_flume.db"
"$POST" "$DB" --no-figures --quiet 2>"$S/post7.err"
expect "default database not SQLite: exit status, warnings" "$? $(grep -c warning "$S/post7.err")" "0 1"
echo "    warning: $(grep warning "$S/post7.err")"
rm -f "$S/results/conv_flume.db"

echo "  --- bad databases given explicitly: exit 2, the message names the file, nothing written"
"$POST" "$DB" --no-figures --quiet --uncertainty "$G" 2>/dev/null
snapshot before
# the catalogue of bad inputs (docs/bad-inputs.md, tests/catalogue.sh)
: >"$OUT/catalogue.tsv"
bad() { # WHAT FILE: dfsph-post --uncertainty FILE must refuse it
    local what=$1 file=$2 rc
    "$POST" "$DB" --no-figures --quiet --uncertainty "$file" 2>"$S/err"
    rc=$?
    printf 'dfsph-post --uncertainty: %s\t%s\t%s\n' "$what" $rc "$(head -n1 "$S/err" | sed "s|$S/||g")" >>"$OUT/catalogue.tsv"
    snapshot after
    if [ $rc -eq 2 ] && grep -qF "$file" "$S/err" && same before after && cmp -s "$S/snap/before/unc" "$S/snap/after/unc"; then
        pass "$what: exit 2, names the file, nothing written"
    else
        flunk "$what: exit $rc, message or outputs wrong"
    fi
    echo "    message: $(head -n1 "$S/err")"
}
bad "a missing database" "$S/nope.db"
echo "not a database, but a text file long enough to look like one's header page" >"$S/junk.db"
bad "not an SQLite database" "$S/junk.db"
sqlite3 "$S/nogci.db" "CREATE TABLE other (x)"
bad "no table gci" "$S/nogci.db"
bad "the study database (no table gci)" "$DB"
# bad rows: each a copy of the good table with one change
badrow() { # WHAT SQL
    cp "$G" "$S/bad.db"
    sqlite3 "$S/bad.db" "$2"
    bad "$1" "$S/bad.db"
}
badrow "a negative gci_fine_rel" "UPDATE gci SET gci_fine_rel = -0.1 WHERE metric = 'cj'"
badrow "a negative order_p (monotone)" "UPDATE gci SET order_p = -1 WHERE metric = 'qp_m2_s'"
badrow "order_p set, convergence oscillatory" "UPDATE gci SET order_p = 1 WHERE metric = 'umax_m_s'"
badrow "an unknown convergence" "UPDATE gci SET convergence = 'converged' WHERE metric = 'eb'"
badrow "an unknown metric" "UPDATE gci SET metric = 'hmax' WHERE metric = 'fr'"
badrow "an unknown kind" "UPDATE gci SET kind = 'slit' WHERE metric = 'cj'"
badrow "text in dx_fine_m" "UPDATE gci SET dx_fine_m = 'fine' WHERE metric = 'cj'"
badrow "dx_fine_m = 0" "UPDATE gci SET dx_fine_m = 0 WHERE metric = 'cj'"
badrow "a NULL safety (table without NOT NULL)" "ALTER TABLE gci RENAME TO g0;
    CREATE TABLE gci (metric TEXT, kind TEXT, case_fine TEXT, dx_fine_m REAL, ratio REAL, f1 REAL, f2 REAL,
      f3 REAL, convergence TEXT, order_p REAL, f_extrap REAL, gci_fine_rel REAL, safety REAL);
    INSERT INTO gci SELECT * FROM g0; UPDATE gci SET safety = NULL WHERE metric = 'hj_m' AND kind = 'open'"
badrow "two rows for one metric and kind" "ALTER TABLE gci RENAME TO g0;
    CREATE TABLE gci AS SELECT * FROM g0; INSERT INTO gci SELECT * FROM g0 WHERE metric = 'eb'"
badrow "a column missing (order_p)" "ALTER TABLE gci DROP COLUMN order_p"
echo "    (the catalogue: $(wc -l <"$OUT/catalogue.tsv") bad databases)"

# The references of a dam run: a study over resolutions (configs/studies/conv_flume.cfg) has a
# free run at every dx; a dam run is compared with the one of its own dx, with another
# dx only where its own is missing (I25-H0 here; the study above relies on that too).
echo "  --- references of the same dx first"
DB=$S/results/refs.db R=results/refs
post_db_create "$DB" refs
case_add I25 0.02 free NULL done solids.barrier.enabled=false || exit 1
case_add I25-dx10 0.01 free NULL done solids.barrier.enabled=false || exit 1
case_add I25-H2 0.01 open 0.02 done solids.barrier.y0=0.02 || exit 1
case_add I25-H0 0.015 closed 0 done solids.barrier.y0=0 || exit 1
"$POST" "$DB" --root "$S" --no-figures --quiet --uncertainty none >/dev/null 2>&1 ||
    flunk "dfsph-post on the study of references"
expect "free reference of I25-H2 (dx 0.01)" \
    "$(sqlite3 "$DB" "SELECT free_ref FROM post_cases WHERE case_id = 'I25-H2'")" I25-dx10
expect "free reference of I25-H0 (dx 0.015: none of its own)" \
    "$(sqlite3 "$DB" "SELECT free_ref FROM post_cases WHERE case_id = 'I25-H0'")" I25
# (no discharge by t = 0.05 s: the ratio's note names the run it was taken from)
expect "Qp/Qpf of I25-H2 taken from I25-dx10" \
    "$(sqlite3 "$DB" "SELECT note LIKE '% in I25-dx10:%' FROM metric_notes WHERE case_id = 'I25-H2' AND metric = 'qpf_ratio'")" 1

# A study over schemes (configs/studies/acc_ensemble.cfg) has a free run per integrator and per
# round-off member: a dam run is compared with the free run of its own numerics and
# sort_every first, then of its own numerics, then of its dx.
echo "  --- references of the same numerics first"
DB=$S/results/refs_num.db R=results/refs_num
post_db_create "$DB" refs_num
case_add F-default 0.02 free NULL done solids.barrier.enabled=false || exit 1
case_add F-lf 0.02 free NULL done solids.barrier.enabled=false 'numerics.integrator="leapfrog_rkl2"' || exit 1
case_add F-lf-s51 0.02 free NULL done solids.barrier.enabled=false 'numerics.integrator="leapfrog_rkl2"' \
    numerics.sort_every=51 || exit 1
case_add H2-lf 0.02 open 0.04 done solids.barrier.y0=0.04 'numerics.integrator="leapfrog_rkl2"' || exit 1
case_add H2-lf-s51 0.02 open 0.04 done solids.barrier.y0=0.04 'numerics.integrator="leapfrog_rkl2"' \
    numerics.sort_every=51 || exit 1
case_add H2-lf-s47 0.02 open 0.04 done solids.barrier.y0=0.04 'numerics.integrator="leapfrog_rkl2"' \
    numerics.sort_every=47 || exit 1
case_add H2-cfl09 0.02 open 0.04 done solids.barrier.y0=0.04 numerics.cfl=0.9 || exit 1
"$POST" "$DB" --root "$S" --no-figures --quiet --uncertainty none >/dev/null 2>&1 ||
    flunk "dfsph-post on the study of schemes"
ref_of() { sqlite3 "$DB" "SELECT free_ref FROM post_cases WHERE case_id = '$1'"; }
expect "free reference of H2-lf (its integrator)" "$(ref_of H2-lf)" F-lf
expect "free reference of H2-lf-s51 (its integrator and sort_every)" "$(ref_of H2-lf-s51)" F-lf-s51
expect "free reference of H2-lf-s47 (its integrator, no s47)" "$(ref_of H2-lf-s47)" F-lf
expect "free reference of H2-cfl09 (no run of its numerics: the first of its dx)" "$(ref_of H2-cfl09)" F-default
expect "EB of H2-cfl09 notes the reference's other numerics" \
    "$(sqlite3 "$DB" "SELECT count(*) FROM metric_notes WHERE case_id = 'H2-cfl09' AND metric = 'eb'
        AND note LIKE '%F-default, whose material or numerics differ%'")" 1
expect "EB of H2-lf has no such note" \
    "$(sqlite3 "$DB" "SELECT count(*) FROM metric_notes WHERE case_id = 'H2-lf' AND note LIKE '%differ%'")" 0
exit $fail
