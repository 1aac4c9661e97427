#!/usr/bin/env bash
# nacre unwrap (issue 21's second path): a TEXCOORD_1 made by Blender's Smart UV Project, kept only
# where nacre takes it. The helical ribbon whose UV0 winds over itself (lm_folded, the duck's case)
# overlaps itself at Blender's default angle too, so the command halves the angle until it does
# not; the result's light maps are held to the 40 dB check of test_lightmap_uv. Then the refusals:
# an output that stays as it was on every failure, bad options, no Blender. Skips (77) without
# Blender. Ends with "N passed, N failed".
set -u
NACRE=$1 LMUV=$2
. "$(dirname "$0")/support/check.sh"
command -v "${NACRE_BLENDER:-blender}" >/dev/null || { echo "Blender not installed: skipping"; exit 77; }

mkdir -p "$T/a/gltf"
expect 0 "folded" -- "$NACRE" unwrap tests/data/lm_folded.gltf -o "$T/a/gltf/folded.glb"
has "$T/err" "overlap" "folded: the first angle's overlap said"
has "$T/out" "0.00% of its texels shared" "folded: unique"
expect 0 "check" -- "$NACRE" check materials/heart.json --mesh "$T/a/gltf/folded.glb"
has "$T/out" "lightmap_uv: uv1" "folded: the light maps take TEXCOORD_1"
# Two meshes drawn by one file, and a .gltf output (buffers embedded: one file).
expect 0 "stacked" -- "$NACRE" unwrap tests/data/lm_stacked.gltf -o "$T/a/gltf/stacked.gltf" --lightmap-size 256
expect 0 "check gltf" -- "$NACRE" check materials/heart.json --mesh "$T/a/gltf/stacked.gltf"
has "$T/out" "lightmap_uv: uv1" "stacked: the light maps take TEXCOORD_1"
[ "$(ls "$T/a/gltf" | wc -l)" = 2 ] && ok || bad "outputs: $(ls "$T/a/gltf")"
# Light-map mode within 40 dB of normal-taps on what Blender made, in four views on both paths.
expect 0 "40 dB" -- env NACRE_SHARED_ASSETS="$T/a" "$LMUV" --assets
has "$T/out" "folded: worst" "40 dB: folded checked"
has "$T/out" "stacked: worst" "40 dB: stacked checked"

# Nothing lost: OUT keeps its bytes when anything fails.
echo keep > "$T/keep.glb"
expect 1 "missing input" -- "$NACRE" unwrap "$T/none.glb" -o "$T/keep.glb"
has "$T/err" "none.glb" "missing input: named"
expect 1 "Blender fails" -- "$NACRE" unwrap tests/data/lm_folded.gltf -o "$T/keep.glb" --blender /bin/false
has "$T/err" "Blender failed" "Blender fails: said"
expect 1 "no Blender" -- "$NACRE" unwrap tests/data/lm_folded.gltf -o "$T/keep.glb" --blender "$T/nope"
has "$T/err" "not an executable" "no Blender: said"
[ "$(cat "$T/keep.glb")" = keep ] && ok || bad "a failed unwrap changed the output"
[ -z "$(ls -A "$T" | grep '\.tmp')" ] && ok || bad "temporaries left: $(ls -A "$T")"

expect 2 "no output" -- "$NACRE" unwrap tests/data/lm_folded.gltf
expect 2 "output kind" -- "$NACRE" unwrap tests/data/lm_folded.gltf -o "$T/x.obj"
has "$T/err" "the output is a .glb or a .gltf" "output kind: said"
expect 2 "input kind" -- "$NACRE" unwrap materials/heart.json -o "$T/x.glb"
expect 2 "angle" -- "$NACRE" unwrap tests/data/lm_folded.gltf -o "$T/x.glb" --angle 95
expect 2 "two inputs" -- "$NACRE" unwrap tests/data/lm_folded.gltf tests/data/lm_uv1.gltf -o "$T/x.glb"
finish test_cli_unwrap
