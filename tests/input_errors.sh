#!/usr/bin/env bash
# Every class of bad input is refused before anything runs: exit status 2, a
# message that names the key (and file:line for keys in a file), and an existing
# run directory is left as it was.
# usage: input_errors.sh BIN_DIR WORK_DIR
set -u
BIN=$1; W=$2
mkdir -p "$W"
fail=0; n=0

# expect_error NAME EXPECTED_SUBSTRING... -- ARGS...
expect_error() {
    local name=$1; shift
    local pats=()
    while [ "$1" != "--" ]; do pats+=("$1"); shift; done
    shift
    n=$((n+1))
    local out rc
    out=$("$BIN/dfsph-solve" "$@" 2>&1); rc=$?
    local ok=1
    [ $rc -eq 2 ] || ok=0
    for p in "${pats[@]}"; do grep -qF -- "$p" <<<"$out" || ok=0; done
    if [ $ok -eq 1 ]; then
        printf '  %-44s exit %d  ok\n' "$name" $rc
    else
        printf '  %-44s exit %d  FAIL (wanted exit 2 and: %s)\n      got: %s\n' "$name" $rc "${pats[*]}" "$out"
        fail=$((fail+1))
    fi
    printf '%s\t%s\t%s\n' "$name" "$rc" "$(head -n1 <<<"$out")" >> "$W/catalogue.tsv"
}

: > "$W/catalogue.tsv"
base=configs/flume.cfg
cp $base "$W/unknown.cfg";   printf '\nbarrier_height = 0.02;\n' >> "$W/unknown.cfg"
L=$(wc -l < "$W/unknown.cfg")
expect_error "unknown key in the file" "unknown.cfg:$L" "key 'barrier_height'" "unknown key" -- "$W/unknown.cfg" --out "$W/r1"
# an int for a real key (g = 10) is stored again as a real, after its siblings: the
# key after it must still be checked (it was skipped: found by the config fuzzer)
sed 's/g = 9.81; theta_deg = 25.0;/g = 10; thetadeg = 25.0;/' $base > "$W/int_then_typo.cfg"
expect_error "unknown key after an int for a real key" "key 'gravity.thetadeg'" "unknown key" -- "$W/int_then_typo.cfg" --print-config
sed 's/dx = 0.005;/dx = "fine";/' $base > "$W/type.cfg"
L=$(grep -n 'dx = "fine"' "$W/type.cfg" | cut -d: -f1)
expect_error "wrong type in the file" "type.cfg:$L" "key 'resolution.dx'" "must be a number" -- "$W/type.cfg" --out "$W/r2"
sed 's/theta_deg = 25.0;/theta_deg = 95.0;/' $base > "$W/range.cfg"
L=$(grep -n 'theta_deg = 95' "$W/range.cfg" | cut -d: -f1)
expect_error "out of range in the file" "range.cfg:$L" "key 'gravity.theta_deg'" "out of range" -- "$W/range.cfg" --out "$W/r3"
sed 's/  rheology = "herschel_bulkley";/  rheology = "bingham_plastic";/' $base > "$W/choice.cfg"
expect_error "not one of the choices" "choice.cfg:" "key 'material.rheology'" "not one of" -- "$W/choice.cfg" --out "$W/r4"
grep -v 'eos = ' $base > "$W/missing.cfg"
expect_error "missing required key" "missing.cfg" "eos.cs" "missing key" -- "$W/missing.cfg" --out "$W/r5"
sed 's/tau_y = 90.0;/tau_y = = 90.0;/' $base > "$W/syntax.cfg"
expect_error "syntax error" "syntax.cfg:" "syntax error" -- "$W/syntax.cfg" --out "$W/r6"
expect_error "missing scene file" "no_such_scene.cfg" "cannot open" -- "$W/no_such_scene.cfg" --out "$W/r7"
expect_error "unknown key in --set" "--set numerics.cfl_number=1" "key 'numerics.cfl_number'" -- $base --out "$W/r8" --set numerics.cfl_number=1
expect_error "no such list element in --set" "key 'solids.weir.y0'" -- $base --out "$W/r9" --set solids.weir.y0=0.02
expect_error "wrong type in --set" "--set time.end=soon" "key 'time.end'" -- $base --out "$W/r10" --set time.end=soon
expect_error "out of range in --set" "--set numerics.delta=2" "key 'numerics.delta'" "out of range" -- $base --out "$W/r11" --set numerics.delta=2
expect_error "barrier outside the flume" "--set solids.barrier.x0=1.9" "key 'solids.barrier'" "domain" -- $base --out "$W/r12" --set solids.barrier.x0=1.9 --set solids.barrier.x1=1.95
expect_error "barrier past the outflow" "key 'solids.barrier'" "outflow" -- $base --out "$W/r13" --set solids.barrier.x0=1.81 --set solids.barrier.x1=1.84
expect_error "fluid block overlapping a wall" "--set fluid.debris.x1=1.62" "key 'fluid.debris'" "overlaps the solid 'barrier'" -- $base --out "$W/r14" --set fluid.debris.x1=1.62
expect_error "dx too coarse for the outlet" "--set solids.barrier.y0=0.004" "key 'solids.barrier.y0'" "too coarse" -- $base --out "$W/r15" --set solids.barrier.y0=0.004
expect_error "dx too coarse (--dx)" "key 'solids.barrier.y0'" "too coarse" -- $base --out "$W/r16" --dx 0.025
expect_error "inconsistent values" "key 'domain.y1'" "must be larger" -- $base --out "$W/r17" --set domain.y1=-0.1
# the refinement zone (resolution.refine_*): all four keys, inside the domain, three
# coarse supports wide and high, not inside a solid
RZ=(--set resolution.refine_x0=1.4 --set resolution.refine_x1=1.8 --set resolution.refine_y0=-0.05)
expect_error "refinement zone: a key missing" "resolution.refine_y1" "all four" -- $base --out "$W/r30" "${RZ[@]}"
expect_error "refinement zone outside the domain" "key 'resolution.refine_x1'" "outside the domain" -- $base --out "$W/r31" "${RZ[@]}" --set resolution.refine_y1=0.2 --set resolution.refine_x1=1.9
expect_error "refinement zone too narrow" "key 'resolution.refine_x1'" "three kernel supports" -- $base --out "$W/r32" "${RZ[@]}" --set resolution.refine_y1=0.2 --set resolution.refine_x1=1.45
expect_error "refinement zone inside a solid" "key 'resolution.refine_x0'" "inside the solid 'bed'" -- $base --out "$W/r33" --set resolution.refine_x0=0.2 --set resolution.refine_x1=0.4 --set resolution.refine_y0=-0.05 --set resolution.refine_y1=0.0 --set resolution.h_over_dx=1.0 --dx 0.002
expect_error "merging without a refinement zone" "key 'resolution.refine_merge'" "needs a refinement zone" -- $base --out "$W/r34" --set resolution.refine_merge=true
expect_error "viscous_every without the merge" "key 'numerics.viscous_every'" "viscous_merge" -- $base --out "$W/r34" --set numerics.integrator=leapfrog_rkl2 --set numerics.viscous_every=2
expect_error "bad command-line value" "--threads" -- $base --out "$W/r18" --threads 0
expect_error "--stem-dir without --stem-box" "--stem-dir and --stem-box go together" -- $base --out "$W/r35" --stem-dir "$W/stems"
expect_error "--stem-box with x0 > x1" "--stem-box" "X0 < X1" -- $base --out "$W/r36" --stem-dir "$W/stems" --stem-box 1.65,1.6,0,1
expect_error "--stem-box of three numbers" "--stem-box" "X0,X1,Y0,Y1" -- $base --out "$W/r37" --stem-dir "$W/stems" --stem-box 1.6,1.65,0
expect_error "unknown option" "--speed" -- $base --out "$W/r19" --speed 2
# an outlet of 1 to 2 dx is run, with a warning naming the key
n=$((n+1))
out=$("$BIN/dfsph-solve" $base --print-config --set solids.barrier.y0=0.01 --dx 0.008 2>&1 >/dev/null); rc=$?
if [ $rc -eq 0 ] && grep -q "warning: .*key 'solids.barrier.y0'.*1.25 dx" <<<"$out"; then
    printf '  %-44s exit %d  ok (warning)\n' "narrow outlet (1.25 dx): warning" $rc
else
    printf '  %-44s exit %d  FAIL: %s\n' "narrow outlet (1.25 dx): warning" $rc "$out"; fail=$((fail+1))
fi
# an existing, non-empty run directory is refused and left untouched
mkdir -p "$W/existing"; echo "precious" > "$W/existing/final.h5"
before=$(sha256sum "$W/existing/final.h5")
expect_error "non-empty run directory" "existing" "--force" -- $base --out "$W/existing"
after=$(sha256sum "$W/existing/final.h5")
if [ "$before" != "$after" ] || [ "$(ls "$W/existing")" != "final.h5" ]; then
    echo "  non-empty run directory was modified  FAIL"; fail=$((fail+1))
fi
# none of the refused runs created a run directory
for d in "$W"/r[0-9]*; do
    [ -e "$d" ] && { echo "  refused run created $d  FAIL"; fail=$((fail+1)); }
done
echo "input_errors: $n cases, $fail failed"
[ $fail -eq 0 ]
