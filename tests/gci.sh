#!/usr/bin/env bash
# tests/gci.sh -- the arithmetic of the validation studies against closed forms:
#  1. scripts/lubrication.awk (arrested front of a yield-stress slump): on a level bed
#     X = rho g H / (6 tau_y); on a slope the closed-form integrals
#       xi* = -H/t - (B/t^2) ln(1 - t H/B),  V = -H^2/(2t) - B H/t^2 - (B^2/t^3) ln(1 - t H/B)
#     (t = tan theta, B = tau_y / (rho g cos theta)); tolerance 1e-4 relative.
#  2. scripts/gci.awk (Roache's GCI) on manufactured sequences f(dx) = f0 + C dx^p over
#     dx = 15, 10, 6.67 mm: the observed order, the Richardson value (= f0) to 1e-6, the
#     band 1.25 |f1 - f0| / |f1| in the asymptotic range; p above 2 is capped (band
#     wider than 1.25 x the true error); oscillatory and divergent sequences flagged
#     with safety factor 3.
#  3. scripts/gci_long.awk (docs/reference/gci.csv's long form) on a manufactured
#     first-order sequence over 5, 2.5, 1.25 mm: each level's row, its label, and the
#     closed-form GCI repeated on each row.
set -u
cd "$(dirname "$0")/.."
fail=0
# a finite decimal number (awk's m == m + 0 takes "nan" and "-nan" for numbers, and
# -nan <= t holds in mawk: rel of two empty values gives -nan)
NUM='^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$'
check() { # check NAME MEASURED TOLERANCE (|measured| <= tolerance)
    if [[ $2 =~ $NUM ]] && awk -v m="$2" -v t="$3" 'BEGIN { exit !((m < 0 ? -m : m) <= t) }'; then
        printf '  %-60s %12.4g  (tolerance %g)  ok\n' "$1" "$2" "$3"
    else
        printf '  %-60s %12s  (tolerance %g)  FAIL\n' "$1" "$2" "$3"; fail=1
    fi
}
lub() { awk -v L=2 -v H="$1" -v g=9.81 -v ty="$2" -v rho=1223 -v th="$3" -f scripts/lubrication.awk; }
closed() { awk -v H="$1" -v ty="$2" -v th="$3" 'BEGIN { pi = atan2(0, -1); c = cos(th * pi / 180); t = sin(th * pi / 180) / c
    B = ty / (1223 * 9.81 * c)
    if (t == 0) { print 1223 * 9.81 * H / (6 * ty); exit }
    l = log(1 - t * H / B); xi = -H / t - B / t^2 * l; V = -H^2 / (2 * t) - B * H / t^2 - B^2 / t^3 * l
    printf "%.10g\n", (xi - V / H) / H }'; }
rel() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3g", (a - b) / b }'; }

echo "lubrication theory: X_lub against the closed forms"
for spec in "0.1 25 0" "0.1 25 0.0572958" "0.1 25 1.0" "0.05 10 0.5"; do
    set -- $spec
    a=$(lub "$1" "$2" "$3"); b=$(closed "$1" "$2" "$3")
    check "H = $1 m, tau_y = $2 Pa, slope $3 deg: X_lub $a vs $b" "$(rel "$a" "$b")" 1e-4
done
r=$(lub 0.1 25 3.0)
[ "$r" = nan ] && echo "  slope 3 deg, tau_y 25 Pa: no layer of 0.1 m at rest: nan  ok" ||
    { echo "  slope 3 deg: expected nan (rho g H sin 3deg = 63 Pa > tau_y), got $r  FAIL"; fail=1; }

echo "grid convergence index on manufactured sequences"
seq3() { # seq3 KIND F0 C P -> three lines "kind dx id wall f"
    for dx in 0.015 0.01 0.0066666666666666667; do
        awk -v k="$1" -v f0="$2" -v c="$3" -v p="$4" -v d="$dx" 'BEGIN { printf "%s %.17g %s-%g 1 %.17g\n", k, d, k, d, f0 + c * d ^ p }'
    done | sort -k2,2g; }
{ seq3 closed 0.43 5.0 1.5; seq3 free 2.0 -40.0 1.0; seq3 open 1.0 2000.0 3.0; } | sort -s -k1,1 -k2,2g >/tmp/gci.$$.in
awk -v metrics="m" -f scripts/gci.awk /tmp/gci.$$.in >/tmp/gci.$$.csv
field() { awk -F, -v k="$1" -v c="$2" '$2 == k { print $c }' /tmp/gci.$$.csv; }
for spec in "closed 0.43 5.0 1.5" "free 2.0 -40.0 1.0" "open 1.0 2000.0 3.0"; do
    set -- $spec
    f1=$(field "$1" 6)
    [[ $f1 =~ $NUM ]] || { echo "  $1: no f1 in gci.awk's row ('$f1')  FAIL"; fail=1; }
    true_rel=$(awk -v f1="$f1" -v f0="$2" 'BEGIN { e = (f1 - f0) / f1; printf "%.17g", (e < 0 ? -e : e) }')
    check "$1 (p = $4): observed order - $4" "$(awk -v p="$(field "$1" 10)" -v q="$4" 'BEGIN { print p - q }')" 1e-6
    check "$1: Richardson value - f0, relative" "$(rel "$(field "$1" 11)" "$2")" 1e-6
    [ "$(field "$1" 9)" = monotone ] || { echo "  $1: not classified monotone  FAIL"; fail=1; }
    if [ "$4" = 3.0 ]; then   # p capped at 2: the band exceeds 1.25 x the true error
        check "$1: 1.25 x true error / GCI (p capped at 2: below 1)" \
            "$(awk -v g="$(field "$1" 12)" -v e="$true_rel" 'BEGIN { r = 1.25 * e / g; print (r < 1) ? 0 : r }')" 0
    else
        check "$1: GCI / (1.25 x true error) - 1" \
            "$(awk -v g="$(field "$1" 12)" -v e="$true_rel" 'BEGIN { print g / (1.25 * e) - 1 }')" 1e-6
    fi
done
printf 'open 0.0066666666666666667 o1 1 1.00\nopen 0.01 o2 1 1.10\nopen 0.015 o3 1 1.05\n' |
    awk -v metrics="m" -f scripts/gci.awk | awk -F, 'NR == 2 { print $9, $13 }' >/tmp/gci.$$.o
printf 'open 0.0066666666666666667 o1 1 1.00\nopen 0.01 o2 1 1.10\nopen 0.015 o3 1 1.15\n' |
    awk -v metrics="m" -f scripts/gci.awk | awk -F, 'NR == 2 { print $9, $13 }' >>/tmp/gci.$$.o
if [ "$(tr '\n' ' ' </tmp/gci.$$.o)" = "oscillatory 3 divergent 3 " ]; then
    echo "  oscillatory (1.00, 1.10, 1.05) and divergent (1.00, 1.10, 1.15) flagged, safety 3  ok"
else
    echo "  oscillatory/divergent: got $(tr '\n' ' ' </tmp/gci.$$.o)  FAIL"; fail=1
fi

echo "gci_long.awk: gci.awk's rows in the long form of docs/reference/gci.csv"
# a manufactured sequence over the zone spacings 5, 2.5, 1.25 mm: q = 0.03 - 2 dx (p = 1)
for dx in 0.00125 0.0025 0.005; do
    awk -v d="$dx" 'BEGIN { printf "I25-H2 %s Z%g-I25-H2 1 %.17g\n", d, 2000 * d, 0.03 - 2 * d }'
done >/tmp/gci.$$.lin
awk -v metrics="qp_m2_s" -f scripts/gci.awk /tmp/gci.$$.lin >/tmp/gci.$$.lcsv
awk '{ l = $3; sub(/-.*/, "", l); printf "%s,%s,%s\n", $1, l, $2 }' /tmp/gci.$$.lin >/tmp/gci.$$.lev
awk -f scripts/gci_long.awk /tmp/gci.$$.lev /tmp/gci.$$.lcsv >/tmp/gci.$$.long
# GCI = 1.25 |f2 - f1| / |f1| / (r^p - 1) = 1.25 x 0.0025 / 0.0275 / 1 = 11.36 %
want="case,metric,level,dx_m,value,order,gci_pct
I25-H2,qp_m2_s,Z2.5,0.00125,0.0275,1,11.36
I25-H2,qp_m2_s,Z5,0.0025,0.025,1,11.36
I25-H2,qp_m2_s,Z10,0.005,0.02,1,11.36"
if [ "$(cat /tmp/gci.$$.long)" = "$want" ]; then
    echo "  three levels, labels, values, order 1 and the GCI repeated on each row  ok"
else
    echo "  long form: got"; sed 's/^/    /' /tmp/gci.$$.long; echo "  want"; printf '%s\n' "$want" | sed 's/^/    /'
    echo "  FAIL"; fail=1
fi
rm -f /tmp/gci.$$.*
[ $fail -eq 0 ] && echo "gci: passed" || echo "gci: FAILED"
exit $fail
