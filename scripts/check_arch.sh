#!/bin/bash
# scripts/check_arch.sh -- `make check-arch`: the instruction-set choice of the build
# (ARCH, scripts/arch-flags.sh) must not change a result. Builds dfsph-solve portable
# (build/arch-portable/) beside the default build (bin/), runs the flume I25-H2 at
# 1 cm to t = 0.5 s with each of the three integrators in both, and compares the
# particles of final.h5 and the monitor series bit for bit (h5diff, no tolerance).
# Exit 0 when every pair is identical, 1 otherwise. ~1 min on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
make -s ARCH=portable BUILD=build/arch-portable BIN=build/arch-portable/bin build/arch-portable/bin/dfsph-solve
fast=bin/dfsph-solve portable=build/arch-portable/bin/dfsph-solve
echo "default build: $(grep -o -- '-march=[^ ]*' build/cflags || echo 'no -march (portable)')"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail=0
for integ in rk4 rk4_rkl2 leapfrog_rkl2; do
    for b in fast portable; do
        "${!b}" configs/flume.cfg --out "$out/$integ.$b" --dx 0.01 --until 0.5 --threads 2 --quiet --force \
            --set gravity.theta_deg=25 --set solids.barrier.y0=0.02 --set "numerics.integrator=\"$integ\"" \
            >"$out/$integ.$b.log" 2>&1
    done
    for f in final.h5:/particles monitors.h5:/time monitors.h5:/energy monitors.h5:/mass; do
        file=${f%%:*} obj=${f#*:}
        if h5diff "$out/$integ.fast/$file" "$out/$integ.portable/$file" "$obj" "$obj" >"$out/diff" 2>&1; then
            echo "  $integ $file $obj: identical"
        else
            echo "  $integ $file $obj: DIFFERENT"; head -5 "$out/diff"; fail=1
        fi
    done
done
[ $fail = 0 ] && echo "check-arch: the same bits" || echo "check-arch: FAILED"
exit $fail
