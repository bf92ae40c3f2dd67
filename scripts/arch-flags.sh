#!/bin/sh
# scripts/arch-flags.sh CC -- the instruction-set flag for `make ARCH=auto` (the default):
# prints -march=x86-64-v3 (AVX2, BMI2, ...) when the compiler CC accepts it and this
# machine runs it, nothing otherwise (a portable x86-64 or non-x86 build).
# Why a probe that runs: -march=native would also follow CPUs newer than the ones
# measured, and a v3 binary on a CPU without AVX2 dies of SIGILL; the binary is built
# where it runs (`make sweep` builds first), so the build machine decides.
# The results are the same bits either way: the arithmetic is IEEE double in both, and
# -ffp-contract=off keeps the compiler from fusing multiply-adds (docs/performance.md #20).
cc=${1:-cc}
dir=$(mktemp -d 2>/dev/null) || exit 0
trap 'rm -rf "$dir"' EXIT
cat >"$dir/probe.c" <<'C'
int main(void)
{
#if defined(__x86_64__)
    __builtin_cpu_init();
    return !__builtin_cpu_supports("x86-64-v3");
#else
    return 1;
#endif
}
C
if "$cc" -march=x86-64-v3 -o "$dir/probe" "$dir/probe.c" >/dev/null 2>&1 && "$dir/probe"; then
    echo "-march=x86-64-v3"
fi
exit 0
