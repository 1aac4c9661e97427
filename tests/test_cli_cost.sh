#!/usr/bin/env bash
# What a first picture costs, end to end (issue 21 points 2 and 3): `nacre render MATERIAL --mesh
# MESH` sizes the light maps from the default view, as fine as the picture's pixels (the
# material's lightmap_size no longer; built-in meshes and files alike), --lightmap-size still wins, `nacre check` reports the same
# size and the texels per pixel, and a cap that binds is a warning; progress lines on stderr
# (render and check --progress).
# Ends with the "N passed, N failed" line.
set -u
NACRE=$1
. "$(dirname "$0")/support/check.sh"

M=tests/data/lm_mirrored.gltf # a 0.2 m sphere's atlas: 0.47 texels a pixel at 512^2 in a 512x512 picture
sed 's/"lightmap_size": 512/"lightmap_size": 128/' tests/data/materials/two_layer.json > "$T/m.json"
lightmaps() { grep -q "\"name\": \"lightmaps\", \"format\": \"[a-z0-9]*\", \"width\": $1," "$T/s.json"; }
expect 0 "render --mesh FILE" -- "$NACRE" render "$T/m.json" --mesh $M --size 96x96 -o "$T/a.png" --stats "$T/s.json"
lightmaps 224 && ok || bad "96x96 picture: wanted 224^2 light maps (the view), $(grep -o '"lightmaps"[^}]*' "$T/s.json")"
expect 0 "render --mesh FILE --lightmap-size" -- "$NACRE" render "$T/m.json" --mesh $M --size 96x96 \
  --lightmap-size 256 -o "$T/a.png" --stats "$T/s.json"
lightmaps 256 && ok || bad "--lightmap-size 256: $(grep -o '"lightmaps"[^}]*' "$T/s.json")"
expect 0 "render built-in mesh" -- "$NACRE" render "$T/m.json" --mesh sphere --size 96x96 -o "$T/a.png" --stats "$T/s.json"
lightmaps 160 && ok || bad "built-in mesh: wanted 160^2 (the view, as on a file), $(grep -o '"lightmaps"[^}]*' "$T/s.json")"
expect 0 "check --mesh FILE" -- "$NACRE" check "$T/m.json" --mesh $M
has "$T/out" "light maps 1280x1280 in a 512x512 picture" "check light-map size"
has "$T/out" "1.16 light-map texels per pixel (median" "check texels per pixel"
expect 0 "check 3 m asset" -- "$NACRE" check tests/data/scenes/big_asset.json
has "$T/out" "light map 1280x1280 on atlas" "check scene: the view's size"
expect 0 "check, built-in mesh" -- "$NACRE" check "$T/m.json" --mesh heart
has "$T/out" "light maps 896x896 in a 512x512 picture" "check: the heart's size from its view, not the material's 128^2"
has "$T/out" "1.14 light-map texels per pixel (median" "check: the heart as fine as the pixels"
# 32 light maps at the side lm_mirrored's view asks (1100^2) pass 2^24 texels x layers: a warning, on stderr.
expect 0 "check, capped" -- "$NACRE" check materials/deep32.json --mesh tests/data/lm_mirrored.gltf
has "$T/err" "nacre: check: warning: light maps held to " "the memory cap is a warning"
grep -q "warning" "$T/out" && bad "the warning goes to stderr" || ok

# Progress on stderr: with --progress (stderr is not a terminal here) once past the threshold,
# NACRE_PROGRESS_AFTER_S (2 s unless set; 0 here, so quick work shows its stages too).
P0="env NACRE_PROGRESS_AFTER_S=0"
expect 0 "render --progress" -- $P0 "$NACRE" render tests/data/scenes/big_asset.json --size 64x64 -o "$T/p.png" --progress
has "$T/err" "nacre: render: loading tests/data/scenes/big_asset.json (" "progress: loading"
has "$T/err" "nacre: render: rendering (light maps up to 160^2) (" "progress: the light maps in hand"
has "$T/err" "nacre: render: writing $T/p.png (" "progress: writing"
has "$T/err" "nacre: render: done (" "progress: done"
expect 0 "render without --progress" -- $P0 "$NACRE" render tests/data/scenes/big_asset.json --size 64x64 -o "$T/p.png"
grep -q "nacre: render:" "$T/err" && bad "no terminal, no --progress: no progress lines" || ok
expect 0 "render --progress, quick" -- "$NACRE" render tests/data/scenes/big_asset.json --size 64x64 -o "$T/p.png" --progress
grep -q "nacre: render:" "$T/err" && bad "work under two seconds: no progress lines" || ok
expect 0 "check --progress" -- $P0 "$NACRE" check "$T/m.json" --mesh $M --progress
has "$T/err" "nacre: check: loading mesh $M" "check progress: the mesh"
has "$T/err" "nacre: check: done (" "check progress: done"
expect 0 "check scene --progress" -- $P0 "$NACRE" check tests/data/scenes/big_asset.json --progress
has "$T/err" "nacre: check: loading tests/data/scenes/big_asset.json" "check progress: the scene"

finish cli_cost
