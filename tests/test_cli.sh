#!/usr/bin/env bash
# CLI tests: every check counts; ends with the "N passed, N failed" line.
set -u
NACRE=$1
. "$(dirname "$0")/support/check.sh"

expect 0 "version" -- "$NACRE" --version;            has "$T/out" "^nacre [0-9]" "version"
expect 0 "help" -- "$NACRE" --help;                  has "$T/out" "render MATERIAL" "help"
expect 0 "render help" -- "$NACRE" render --help;    has "$T/out" "--frames N" "render help"
expect 0 "check help" -- "$NACRE" check --help;      has "$T/out" "file:line:col" "check help"
expect 2 "no command" -- "$NACRE"
expect 2 "unknown command" -- "$NACRE" frobnicate;   has "$T/err" "unknown command" "unknown command"
expect 2 "bad size" -- "$NACRE" render materials/heart.json --size 0x5;       has "$T/err" "--size" "bad size"
expect 2 "bad taps" -- "$NACRE" render materials/heart.json --taps 3;         has "$T/err" "--taps" "bad taps"
expect 2 "bad mode" -- "$NACRE" render materials/heart.json --mode shiny;     has "$T/err" "--mode" "bad mode"
expect 2 "bad view" -- "$NACRE" render materials/heart.json --view 1,x;       has "$T/err" "--view" "bad view"
expect 2 "bad light" -- "$NACRE" render materials/heart.json --light 1;       has "$T/err" "--light" "bad light"
expect 2 "bad shadows" -- "$NACRE" render materials/heart.json --shadows maybe;  has "$T/err" "--shadows wants on or off" "bad shadows"
expect 2 "bench bad shadows" -- "$NACRE" bench --shadows maybe;            has "$T/err" "--shadows wants on, off or compare" "bench bad shadows"
expect 2 "bad lm size" -- "$NACRE" render materials/heart.json --lightmap-size 100
expect 2 "bad output ext" -- "$NACRE" render materials/heart.json -o "$T/x.bmp"
expect 2 "missing value" -- "$NACRE" render materials/heart.json --size
expect 2 "unknown option" -- "$NACRE" render materials/heart.json --shiny

# A real render, with stats; the validation layer is on (NACRE_VALIDATE=1 from ctest).
expect 0 "render" -- "$NACRE" render materials/heart.json -o "$T/h.png" --size 96x96 --stats "$T/s.json"
[ -s "$T/h.png" ] && ok || bad "render wrote no image"
has "$T/s.json" '"passes"' "stats"; has "$T/s.json" '"render_targets"' "stats"; has "$T/s.json" '"lightmaps"' "stats"
has "$T/s.json" '"validation_errors": 0' "stats"
expect 0 "render exr" -- "$NACRE" render materials/heart.json -o "$T/h.exr" --size 64x64 --mode blurred-normal
[ -s "$T/h.exr" ] && ok || bad "render wrote no exr"
expect 0 "orbit" -- "$NACRE" render materials/heart.json -o "$T/o.png" --size 48x48 --frames 4 --stats "$T/o.json"
has "$T/out" "median GPU frame" "orbit"; has "$T/o.json" '"lightmap_updates": 1' "orbit light maps once"
# heart.json's four maps read once, however many frames (nacre_stats.texture_reads)
has "$T/o.json" '"texture_reads": 4' "orbit: textures read once"
expect 0 "compute path" -- "$NACRE" render materials/heart.json -o "$T/c.png" --size 48x48 --path compute --stats "$T/c.json"
has "$T/c.json" '"path": "compute"' "compute path"
expect 0 "list devices" -- "$NACRE" render --list-devices; has "$T/out" "selected" "list devices"
expect 1 "no such device" -- "$NACRE" render materials/heart.json -o "$T/n.png" --device no-such-gpu-xyz
has "$T/err" "no-such-gpu-xyz" "no such device"

# A failed run leaves an existing output untouched.
printf 'precious' > "$T/keep.png"
printf '{ "nacre": 1,\n  "layers": [ { "depth": -1 } ] }\n' > "$T/bad.json"
expect 1 "bad material" -- "$NACRE" render "$T/bad.json" -o "$T/keep.png"
has "$T/err" "bad.json:2:" "bad material location"
[ "$(cat "$T/keep.png")" = precious ] && ok || bad "output clobbered by a failed material"
expect 1 "bad mesh" -- "$NACRE" render materials/heart.json -o "$T/keep.png" --mesh "$T/none.gltf"
[ "$(cat "$T/keep.png")" = precious ] && ok || bad "output clobbered by a failed mesh"
expect 1 "unwritable output" -- "$NACRE" render materials/heart.json -o "$T/no/such/dir/x.png" --size 16x16

# check: every sample material (and the ones fitted to a medium, docs/physics.md 6.1, and the
# tissues from their coefficients, 11.2), and a broken one.
for m in materials/*.json materials/fitted/*.json materials/optics/*.json; do
  expect 0 "check $m" -- "$NACRE" check "$m"; has "$T/out" "ok" "check $m"
done
expect 1 "check bad" -- "$NACRE" check "$T/bad.json"; has "$T/err" "bad.json:2:" "check bad location"
expect 1 "check missing" -- "$NACRE" check "$T/missing.json"
expect 1 "check directory" -- "$NACRE" check "$T"
# check --mesh: which UV set the light maps use; a mesh without unique light maps is refused in
# light-map mode (heart.json's), by check and by render.
expect 0 "check mesh" -- "$NACRE" check materials/heart.json --mesh tests/data/lm_mirrored.gltf
has "$T/out" "lightmap_uv: atlas" "check mesh"
# A UV0 island that overlaps itself (the Khronos duck's case) gets charts of its geometry: check
# and render agree that it can have light maps.
expect 0 "check folded mesh" -- "$NACRE" check materials/heart.json --mesh tests/data/lm_folded.gltf
has "$T/out" "lightmap_uv: charts" "check folded mesh"
expect 0 "render folded mesh" -- "$NACRE" render materials/heart.json --mesh tests/data/lm_folded.gltf -o "$T/f.png" --size 16x16
# A material with glTF maps ("gltf:...") on a mesh of its own: check and render agree, both refuse
# it (only a scene's glTF object gives it those maps); alone it checks with a note.
printf '{"nacre": 1, "layers": [{"base": "gltf:baseColorTexture"}]}\n' >"$T/g.json"
expect 0 "check gltf-map material alone" -- "$NACRE" check "$T/g.json"
has "$T/out" "takes maps from a glTF material" "check gltf-map note"
for mesh in sphere tests/data/fixture.gltf; do
  expect 1 "check gltf-map material on $mesh" -- "$NACRE" check "$T/g.json" --mesh "$mesh"
  has "$T/err" "glTF object in a scene" "check gltf-map on $mesh"
  expect 1 "render gltf-map material on $mesh" -- "$NACRE" render "$T/g.json" --mesh "$mesh" -o "$T/g.png" --size 16x16
  has "$T/err" "glTF object in a scene" "render gltf-map on $mesh"
done

finish cli
