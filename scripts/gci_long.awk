# scripts/gci_long.awk -- scripts/gci.awk's rows (one per metric and kind, the finest
# three levels) in the long form of docs/reference/gci.csv (scripts/reference_gci.sh):
#   case,metric,level,dx_m,value,order,gci_pct
# one row per case (gci.awk's kind), metric and level, finest first; order and gci_pct
# (per cent) repeated on each row of their case and metric, order empty where the
# sequence shows none (oscillatory, divergent). Two inputs, comma-separated: first the
# levels, "kind,label,dx" per case and level (dx as in gci.awk's input), then gci.awk's
# CSV. tests/gci.sh checks it.
BEGIN { FS = "," }
NR == FNR { if ($1 != "") lvl[$1 SUBSEP $3] = $2; next }
FNR == 1 { print "case,metric,level,dx_m,value,order,gci_pct"; next }
{
    m = $1; k = $2; d = $4; r = $5; o = $10
    g = ($12 == "") ? "" : sprintf("%.4g", 100 * $12)
    for (i = 0; i < 3; i++) {
        dd = d * r ^ i; v = $(6 + i); lab = ""
        for (key in lvl) {   # the label of this case's level at this spacing
            split(key, a, SUBSEP)
            if (a[1] == k && (a[2] - dd) ^ 2 < 1e-18 * dd * dd) lab = lvl[key]
        }
        printf "%s,%s,%s,%.6g,%.6g,%s,%s\n", k, m, lab, dd, v, (o == "" ? "" : sprintf("%.3g", o)), g
    }
}
