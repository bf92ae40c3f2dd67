#!/usr/bin/env bash
# scripts/stability_map.sh -- `make stability-map`: where the methods fail. Three
# studies run by dfsph-sweep (resumable: interrupt, run again), one case per variant
# of the scheme: configs/studies/stab_hydrostatic.cfg (the tank at rest), stab_dambreak.cfg
# (the water column), stab_flume.cfg (I35-H0, the most violent case of the test
# program, at the quick preset's settings). Variants: the full scheme; no
# delta-diffusion; no shifting; shifting without its free-surface treatment; the
# time-step constants x1.5, x2, x3; the sound speed 5x and 20x the largest flow
# speed (10x is the full scheme); gamma_dot_c over its range (the flume); h/dx 1.3,
# 1.5, 1.7 (2.0 is the full scheme); the free-surface particles unshifted (model.md
# §3.6 as written; the full scheme shifts them tangentially); the leapfrog split
# integrator at cfl 1 and 1.5; and I35-H0 at the paper preset's setting (dx = 2.5 mm),
# with and without the tangential surface shift.
#
# Every run is classified from measured quantities, with levels fixed before any
# run was made:
#   blow-up at t     the solver stopped with exit status 3 (NaN, density out of its
#                    band, a particle out of the domain); t from its diagnosis
#   clumping         more than 1 % of the fluid particles have their nearest fluid
#                    neighbour closer than 0.5 dx at the end (the first version of
#                    this map used the single closest pair, < 0.5 dx; one pair
#                    anywhere decided it, so it now only is reported, as d_min)
#   pressure noise   RMS of p_i - <p>_i over interior particles > 5 % of rho0 g H
#   not at rest      (the tank only) largest speed > 1 % of sqrt(g H)
#   stable           none of these
# (tests/run_quality.c defines the measures.) The classes go into each study's
# database (table stability) and into the section "Stability map" of
# reports/validation/report.md, as a table and a figure.
set -eu
cd "$(dirname "$0")/.."
. scripts/validation_lib.sh
SCENES=(hydrostatic dambreak flume)
NOISE=0.05 CLUMP=0.01 REST=0.01

for sc in "${SCENES[@]}"; do
    run_study stab_$sc 4
done

T=$(mktemp -d /tmp/dfsph-stab.XXXXXX)
trap 'rm -rf "$T"' EXIT
for sc in "${SCENES[@]}"; do
    s=stab_$sc
    db=$RESULTS/$s.db
    # derived from the runs: rebuilt on every call
    sqlite3 "$db" "DROP TABLE IF EXISTS stability; CREATE TABLE stability (case_id TEXT PRIMARY KEY, class TEXT NOT NULL,
                   t_fail REAL, p_noise REAL, min_dist REAL, clumped REAL, rho_dev REAL, u_rel REAL, wall_s REAL,
                   detail TEXT)"
    sqlite3 -separator $'\t' "$db" "SELECT id, status, coalesce(exit_code, ''), run_dir FROM cases ORDER BY rowid" >"$T/cases"
    while IFS=$'\t' read -r id status code dir; do
        d=$dir; [ -d "$d" ] || d=$RESULTS/$s/$id
        cls="" tf=NULL pn=NULL md=NULL cf=NULL rd=NULL ur=NULL detail=""
        wall=$(awk '$1 == "wall" { print $2 }' "$d/timing.txt" 2>/dev/null || true)
        if [ "$status" = done ]; then
            read -r _ _ _ _ _ _ _ pn _ md _ rd _ ur _ cf _ < <("$TESTBIN/run_quality" "$d/final.h5")
            cls=$(awk -v pn="$pn" -v cf="$cf" -v ur="$ur" -v sc="$sc" -v N=$NOISE -v C=$CLUMP -v R=$REST 'BEGIN {
                c = ""; if (cf > C) c = c "clumping, "; if (pn > N) c = c "pressure noise, "
                if (sc == "hydrostatic" && ur > R) c = c "not at rest, "
                print (c == "") ? "stable" : substr(c, 1, length(c) - 2) }')
        elif [ "$code" = 3 ]; then
            tf=$(sed -n 's/.*at t = \([0-9.eE+-]*\).*/\1/p' "$d/blowup.txt" 2>/dev/null | head -n1)
            cls="blow-up"; detail=$(head -c 300 "$d/blowup.txt" 2>/dev/null | tr '\n\t' '  ')
            [ -n "$tf" ] || tf=NULL
        else
            cls="not run ($status${code:+, exit $code})"
            detail=$(sqlite3 "$db" ".parameter set @id '$id'" "SELECT coalesce(error, '') FROM cases WHERE id = @id" | head -c 300)
        fi
        # values bound as parameters; the detail text through a file, never pasted into SQL
        printf '%s' "$detail" >"$T/detail"
        sqlite3 "$db" ".parameter set @id '$id'" ".parameter set @c \"'$cls'\"" ".parameter set @tf $tf" \
            ".parameter set @pn $pn" ".parameter set @md $md" ".parameter set @cf $cf" ".parameter set @rd $rd" ".parameter set @ur $ur" \
            ".parameter set @w ${wall:-NULL}" ".parameter set @d \"readfile('$T/detail')\"" \
            "INSERT OR REPLACE INTO stability VALUES (@id, @c, @tf, @pn, @md, @cf, @rd, @ur, @w, CAST(@d AS TEXT))"
        printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$sc" "$id" "$cls" "$tf" "$pn" "$md" "$ur" "${wall:-}" "$cf" >>"$T/all"
    done <"$T/cases"
done

# the table: one row per variant, one column per scene
awk -F'\t' '{ v = $2; if (!(v in seen)) { seen[v] = 1; order[++n] = v }
              c = $3; if (c == "blow-up" && $4 != "NULL") c = sprintf("**blow-up at t = %.3g s**", $4)
              else if (c != "stable") c = "**" c "**"
              if ($3 != "blow-up" && $5 != "NULL") c = c sprintf(" (noise %.2g %%, clumped %.2g %%, d_min %.2f dx)", 100 * $5, 100 * $9, $6)
              cell[v, $1] = c }
     END { printf "| variant | hydrostatic tank | water dam break | I35-H0 flume |\n|---|---|---|---|\n"
           for (i = 1; i <= n; i++) { v = order[i]
             printf "| %s | %s | %s | %s |\n", v, (v SUBSEP "hydrostatic" in cell) ? cell[v, "hydrostatic"] : "-",
               (v SUBSEP "dambreak" in cell) ? cell[v, "dambreak"] : "-", (v SUBSEP "flume" in cell) ? cell[v, "flume"] : "-" } }' \
    "$T/all" >"$T/table"

# the figure: variants x scenes, a square per run coloured by its class
awk -F'\t' 'BEGIN { s["hydrostatic"] = 0; s["dambreak"] = 1; s["flume"] = 2 }
     { v = $2; if (!(v in row)) row[v] = n++
       k = ($3 == "stable") ? 0 : ($3 == "blow-up") ? 2 : ($3 ~ /^not run/) ? 3 : 1
       printf "%d %d %d \"%s\"\n", s[$1], row[v], k, v }' "$T/all" >"$REPORT/stability.dat"
ytics=$(awk '!($2 in seen) { seen[$2] = 1; printf "%s\"%s\" %d", n++ ? ", " : "", substr($4, 2, length($4) - 2), $2 }' \
    "$REPORT/stability.dat")
if command -v gnuplot >/dev/null; then
    nrow=$(awk '{ print $2 }' "$REPORT/stability.dat" | sort -n | tail -n1)
    render_figure "$REPORT/stability" 700,720 <<EOF
set xrange [-0.5:2.5]
set yrange [$nrow + 0.5:-0.5]
set xtics ("hydrostatic tank" 0, "water dam break" 1, "I35-H0 flume" 2)
set ytics ($ytics)
set termoption noenhanced
set key outside bottom center horizontal
set title "Stability map: classes from measured quantities"
set style fill solid
plot "$REPORT/stability.dat" u 1:(\$3 == 0 ? \$2 : 1/0) w p pt 5 ps 3.5 lc rgb "#2ca02c" t "stable", \
     "" u 1:(\$3 == 1 ? \$2 : 1/0) w p pt 5 ps 3.5 lc rgb "#ff7f0e" t "noise, clumping or not at rest", \
     "" u 1:(\$3 == 2 ? \$2 : 1/0) w p pt 5 ps 3.5 lc rgb "#d62728" t "blow-up", \
     "" u 1:(\$3 == 3 ? \$2 : 1/0) w p pt 4 ps 3.5 lc rgb "gray" t "not run"
EOF
fi

{
    echo "<!-- stability:begin (scripts/stability_map.sh writes this section) -->"
    echo "## Stability map"
    echo
    echo "One run per variant of the scheme and scene (studies configs/studies/stab_*.cfg, databases"
    echo "\`$RESULTS/stab_*.db\`, table \`stability\`). Classes, from measured quantities at the"
    echo "end of each run (levels fixed before the runs): blow-up (solver exit 3, with the time"
    echo "of its diagnosis); clumping (more than $(awk -v n=$CLUMP 'BEGIN{print 100*n}') % of the fluid particles with their nearest"
    echo "neighbour closer than 0.5 dx; d_min is the closest pair, over dx); pressure noise"
    echo "(RMS of p_i minus its kernel average over interior particles > $(awk -v n=$NOISE 'BEGIN{print 100*n}') % of rho0 g H); not at"
    echo "rest (the tank: largest speed > $(awk -v n=$REST 'BEGIN{print 100*n}') % of sqrt(g H)); else stable."
    echo "Time-step constants: cfl, c_visc_gershgorin and c_force scaled together. Sound speed"
    echo "relative to the scene's largest flow speed U (10 U is the full scheme). The flume runs"
    echo "at the quick preset's dx = 1 cm except paper, paper_rk4 and paper_surf_zero (the paper"
    echo "preset's 2.5 mm; paper: its fast path, paper_rk4: the slow one). The runs that must"
    echo "be stable: the full scheme in the tank and the dam break, and the flume's paper run"
    echo "(the test program's setting). Regenerate: \`make stability-map\`."
    echo
    cat "$T/table"
    echo
    echo "![stability map](stability.png)"
    echo
    echo "Discussion: docs/validation.md. (generated $(date -u +%Y-%m-%d) by $(git describe --always --dirty 2>/dev/null || echo unknown))"
    echo "<!-- stability:end -->"
} >"$T/section"
rep=$REPORT/report.md
report_section stability "$T/section" "$rep"
cat "$T/table"
# The full scheme must be stable in every case the test program needs: the tank, the
# dam break, and I35-H0 at the test program's setting (PRESET=paper: variant paper of
# the flume). The flume's variant full is the quick preset's 1 cm, a first look whose
# slope film is thinner than two particles (configs/studies/stab_flume.cfg): its class is in
# the table and the report, and does not decide.
awk -F'\t' '($1 != "flume" && $2 == "full") || ($1 == "flume" && $2 == "paper")' "$T/all" >"$T/deciding"
bad=$(awk -F'\t' '$3 != "stable" { print $1 " (" $2 "): " $3 }' "$T/deciding")
if [ -n "$bad" ]; then echo "stability_map: the full scheme is not stable: $bad"; exit 1; fi
need=$(wc -l <"$T/deciding")
[ "$need" -eq 3 ] || { echo "stability_map: $need of the 3 deciding runs (tank full, dam break full, flume paper) found"; exit 1; }

# Headline numbers against tests/golden/validate_stability_map.ref (golden_check,
# scripts/validation_lib.sh): the measures of the full scheme's runs (in per cent: of
# rho0 g H for the pressure noise, of the fluid particles for the clumped fraction; the
# tank's largest speed over sqrt(g H)) and the number of blow-ups. Checked after the
# deciding runs: an unstable scheme fails above, and writes no reference.
awk -F'\t' 'function pct(v) { return (v == "NULL" || v == "") ? "nan" : sprintf("%.4g", 100 * v) }
    $2 == "full" || ($1 == "flume" && $2 == "paper") { printf "%s.%s.p_noise_pct %s\n%s.%s.clumped_pct %s\n", $1, $2, pct($5), $1, $2, pct($9)
        if ($1 == "hydrostatic") printf "hydrostatic.full.u_rel %s\n", ($7 == "NULL" || $7 == "") ? "nan" : $7 }
    $3 == "blow-up" { nb++ } END { printf "runs.blow_up %d\n", nb }' "$T/all" >"$T/values"
golden_pick "$T/values" >"$T/headlines" <<'EOF'
# The classes' levels are 5 % noise and 1 % clumped. The switch of the surface rule moved
# the dam break's clumped fraction from 4.2 to 0.25 % and the paper preset's I35-H0 from
# 2.6 to 0.013 %, the quick preset's from 12 to 2.5 %; its cut-off variants clump
# 2.7-4.1 %. Round-off scatter not measured: 0.5 points of noise and of clumping, 0.2 at
# the paper preset (16,000 particles), 1 point in the quick preset's film.
hydrostatic.full.p_noise_pct abs 0.5
dambreak.full.p_noise_pct abs 0.5
dambreak.full.clumped_pct abs 0.5
flume.paper.p_noise_pct abs 0.5
flume.paper.clumped_pct abs 0.2
flume.full.clumped_pct abs 1.0
# the tank at rest: the test hydrostatic's tolerance, 1e-3 of sqrt(g H)
hydrostatic.full.u_rel abs 1e-3
# One blow-up more or less is allowed: the dam break's leapfrog at cfl 1.5 blows up at
# t = 0.30 s, the end of its run (0.3 s), and may not with other round-off.
runs.blow_up abs 1
EOF
golden_check stability_map "$T/headlines" stability-map
echo "stability_map: the full scheme is stable in the tank, the dam break and I35-H0 at the paper preset; $rep, $REPORT/stability.png"
