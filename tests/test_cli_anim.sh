#!/usr/bin/env bash
# nacre render --animate (issue 26 point 3): a mesh file's clip played over the frames, posed on
# the CPU with the light maps recomputed every frame (their passes run once a frame, where a
# still mesh runs them once), the clip picked by index or name, and the refusals: a built-in
# mesh, a scene file, an unknown clip, --clip without --animate; and nacre bench --animate. Ends with "N passed, N failed".
set -u
NACRE=$1
. "$(dirname "$0")/support/check.sh"

runs() { # the runs of pass $2 in stats file $1
  python3 -c "import json,sys; print([p['runs'] for p in json.load(open(sys.argv[1]))['passes'] if p['name']==sys.argv[2]][0])" "$1" "$2"
}

expect 0 "animate" -- "$NACRE" render materials/heart.json --mesh tests/data/anim/morph.gltf --animate --frames 3 \
  --size 32x32 -o "$T/a.png" --stats "$T/a.json" --validate
has "$T/out" "clip 0 (open, 1 s) posed in" "animate: the clip named"
[ "$(runs "$T/a.json" lightmap)" = 3 ] && ok || bad "animate: light maps not recomputed every frame"
expect 0 "still" -- "$NACRE" render materials/heart.json --mesh tests/data/anim/morph.gltf --frames 3 \
  --size 32x32 -o "$T/s.png" --stats "$T/s.json"
[ "$(runs "$T/s.json" lightmap)" = 1 ] && ok || bad "still: light maps recomputed without a change"
# The last frame is 2/3 into the clip: not the still (default) pose.
cmp -s "$T/a.png" "$T/s.png" && bad "animate: the last frame is the still pose" || ok
expect 0 "clip by name" -- "$NACRE" render materials/heart.json --mesh tests/data/anim/morph.gltf --animate --clip step \
  --frames 2 --size 32x32 -o "$T/c.png"
has "$T/out" "clip 2 (step" "clip by name"
expect 0 "skin" -- "$NACRE" render materials/heart.json --mesh tests/data/anim/skin.gltf --animate --frames 2 \
  --size 32x32 -o "$T/k.png" --validate
expect 2 "built-in" -- "$NACRE" render materials/heart.json --animate --frames 2 -o "$T/x.png"
has "$T/err" "the built-in heart has none" "built-in: why"
expect 2 "unknown clip" -- "$NACRE" render materials/heart.json --mesh tests/data/anim/morph.gltf --animate --clip walk \
  -o "$T/x.png"
has "$T/err" "none by that name" "unknown clip: why"
expect 2 "clip alone" -- "$NACRE" render materials/heart.json --clip 0 -o "$T/x.png"
expect 2 "scene" -- "$NACRE" render materials/scenes/$(ls materials/scenes | grep '\.json$' | head -1) --animate -o "$T/x.png"
expect 1 "no animation" -- "$NACRE" render materials/heart.json --mesh tests/data/geo/flat.gltf --animate -o "$T/x.png"
has "$T/err" "has no animations" "no animation: why"
[ ! -e "$T/x.png" ] && ok || bad "a refused run wrote an image"
# nacre check lists a file's clips, and fails on one it cannot play
expect 0 "check" -- "$NACRE" check --mesh tests/data/anim/morph.gltf
has "$T/out" 'animation 2: "step", 0 to 0.5 s' "check: the clips"
sed 's/"STEP"/"SMOOTH"/' tests/data/anim/morph.gltf > "$T/smooth.gltf"
expect 1 "check a bad clip" -- "$NACRE" check --mesh "$T/smooth.gltf"
has "$T/err" "interpolation 'SMOOTH' is not LINEAR" "check a bad clip: why"
# nacre bench --animate: the heart and the family's 1, 2, 4, 8 layers, a row each with its three
# medians, and every posed frame's time by clip time.
expect 0 "bench animate" -- "$NACRE" bench --animate tests/data/anim/morph.gltf --main-size 32 --frames 10 --no-plots -o "$T/b"
[ "$(wc -l < "$T/b/anim.csv")" = 6 ] && ok || bad "bench animate: not 5 rows in anim.csv"
[ "$(wc -l < "$T/b/anim_frames.csv")" = 11 ] && ok || bad "bench animate: not 10 frames in anim_frames.csv"
python3 - "$T/b/anim.csv" <<'PY' && ok || bad "bench animate: a row without times"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["layers"] for r in rows] == ["2", "1", "2", "4", "8"], rows
assert all(float(r[k]) > 0 for r in rows for k in ("still_ms", "light_ms", "moving_ms")), rows
PY
has "$T/b/anim.md" "| heart | 2 |" "bench animate: the table"
finish test_cli_anim
