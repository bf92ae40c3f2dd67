#!/usr/bin/env bash
# tests/fuzz/seeds.sh [BIN] -- (re)write the seed corpora of the fuzz targets from
# real files: the scenes of configs/ (with and without --set lines) for `config`;
# a checkpoint and a monitors.h5 that dfsph-solve writes for tests/fuzz/scene.cfg
# for `checkpoint` and `monitors`; and the key dictionary of `config` (every
# documented key, from --help-keys). Run from anywhere; commit what it writes.
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${1:-bin}
F=tests/fuzz
work=$(mktemp -d /tmp/dfsph-seeds.XXXXXX)
trap 'rm -rf "$work"' EXIT

mkdir -p $F/config/corpus $F/checkpoint/corpus $F/monitors/corpus
rm -f $F/config/corpus/* $F/checkpoint/corpus/* $F/monitors/corpus/*

# config: each scene file, and two with override lines after "%%"
for c in configs/*.cfg; do
    grep -q '^scene' "$c" || continue   # study files are not scenes
    cp "$c" "$F/config/corpus/$(basename "$c" .cfg).cfg"
done
cp $F/scene.cfg $F/config/corpus/fuzz_scene.cfg
{ cat configs/flume.cfg; printf '%%%%\nsolids.barrier.y0=0\ngravity.theta_deg=35\nresolution.dx=0.02\n'; } \
    > $F/config/corpus/flume_sets.cfg
{ cat $F/scene.cfg; printf '%%%%\nsolids.barrier.enabled=false\nmonitors.sections.II.x1=0.5\nnumerics.integrator=rk4_rkl2\n'; } \
    > $F/config/corpus/fuzz_scene_sets.cfg
{ cat $F/scene.cfg; printf '%%%%\nresolution.refine_x0=0.0\nresolution.refine_x1=0.2\nresolution.refine_y0=-0.05\nresolution.refine_y1=0.15\n'; } \
    > $F/config/corpus/fuzz_scene_refine.cfg
"$BIN/dfsph-solve" $F/scene.cfg --print-config > $F/config/corpus/fuzz_scene_resolved.cfg

# checkpoint, monitors: a short run of the fuzz scene (checkpoints every 5 ms)
"$BIN/dfsph-solve" $F/scene.cfg --out "$work/run" --quiet
ck=$(ls "$work"/run/checkpoint_*.h5 | head -1)
cp "$ck" $F/checkpoint/corpus/checkpoint_t0.005.h5
cp "$work/run/monitors.h5" $F/monitors/corpus/monitors_t0.01.h5

# the dictionary of `config`: the key names (each path and each of its parts)
"$BIN/dfsph-solve" --help-keys | sed -n 's/^| `\([^`]*\)`.*/\1/p' | sed 's/\[\]//g' |
    tr '.' '\n' | sort -u | sed 's/.*/"&"/' > $F/config.dict
printf '"%s"\n' '%%' '=' ';' '{' '}' '(' ')' '"' 'true' 'false' '1e308' 'nan' '0x' >> $F/config.dict
du -ch $F/*/corpus | tail -1
