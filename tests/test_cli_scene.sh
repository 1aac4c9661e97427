#!/usr/bin/env bash
# `nacre check SCENE`: the summary of a good scene, errors with file:line:col and exit 1 for bad
# ones, and a gltf: material checked on its own. Ends with the "N passed, N failed" line.
set -u
NACRE=$1
. "$(dirname "$0")/support/check.sh"

D=tests/data/scenes
expect 0 "check scene" -- "$NACRE" check $D/three.json
has "$T/out" "6 objects" "scene summary"
has "$T/out" "parts.gltf/Skin" "scene objects"
has "$T/out" "gltf:baseColorTexture = embedded" "scene textures"
has "$T/out" "three.json: ok" "scene ok"
expect 0 "check glb scene" -- "$NACRE" check $D/parts_glb.json
has "$T/out" "spot light 1 drawn as a point light" "glb notes"
has "$T/out" "camera: placed" "glb camera"
expect 0 "check help" -- "$NACRE" check --help;  has "$T/out" "nacre check SCENE" "check help"

printf '{ "nacre_scene": 1,\n  "objects": [ { "mesh": "heart", "material": "nope.json" } ] }\n' > "$T/bad.json"
expect 1 "check bad scene" -- "$NACRE" check "$T/bad.json"; has "$T/err" "bad.json:2:47: material \"nope.json\"" "bad scene"
cp $D/parts.gltf "$T/"
printf '{ "nacre_scene": 1, "objects": [ { "mesh": "parts.gltf", "materials": { "Teeth": "x.json" } } ] }\n' > "$T/teeth.json"
expect 1 "check unbound" -- "$NACRE" check "$T/teeth.json"; has "$T/err" "teeth.json:1:73: glTF material \"Teeth\" is not in parts.gltf" "unbound"
expect 2 "check scene with --mesh" -- "$NACRE" check $D/three.json --mesh sphere

# A material with gltf: names checks on its own, with a note that it needs a glTF object.
expect 0 "check gltf material" -- "$NACRE" check $D/gltf_skin.json
has "$T/out" "it works on a glTF object of a scene" "gltf material note"
# nacre render SCENE: the image, one line per object, the stats with their objects; options a
# scene does not take are refused; a broken scene leaves an existing image alone.
expect 0 "render scene" -- "$NACRE" render $D/three.json --size 64x48 -o "$T/s.png" --stats "$T/s.json"
[ -s "$T/s.png" ] && ok || bad "render scene: no image"
has "$T/out" "parts.gltf/Eyes: jelly, 8 layers" "render scene object lines"
has "$T/s.json" '"objects": \[' "stats objects"
has "$T/s.json" '"lightmap_uv": "uv0"' "stats object light maps"
expect 0 "render scene, --view and --light" -- "$NACRE" render $D/three.json --size 32x32 -o "$T/v.png" --view 40,10 --light 0,60
expect 2 "render scene with --mesh" -- "$NACRE" render $D/three.json --mesh sphere -o "$T/x.png"
has "$T/err" "names its meshes" "render --mesh message"
expect 2 "render scene with --taps" -- "$NACRE" render $D/three.json --taps 4 -o "$T/x.png"
cp "$T/s.png" "$T/keep.png"
expect 1 "render bad scene" -- "$NACRE" render "$T/bad.json" -o "$T/s.png"
has "$T/err" "bad.json:2:47:" "render bad scene location"
cmp -s "$T/s.png" "$T/keep.png" && ok || bad "a failed scene render changed the existing image"
finish cli_scene
