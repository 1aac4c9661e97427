#!/usr/bin/env bash
# nacre render --animate (issue 26 point 3): a mesh file's clip played over the frames, posed by
# the GPU's skin pass (--skin cpu: the CPU) with the light maps recomputed every frame (their
# passes run once a frame, where a still mesh runs them once), the two posings' pictures alike,
# the clip picked by index or name, a scene's objects each on its clip (a still one rebuilding
# nothing), and the refusals: a built-in mesh, a scene without animations, an unknown clip,
# --clip or --skin without --animate; and nacre bench --animate. Ends with "N passed, N failed".
set -u
NACRE=$1
. "$(dirname "$0")/support/check.sh"

runs() { # the runs of pass $2 in stats file $1
  python3 -c "import json,sys; print([p['runs'] for p in json.load(open(sys.argv[1]))['passes'] if p['name']==sys.argv[2]][0])" "$1" "$2"
}

expect 0 "animate" -- "$NACRE" render materials/heart.json --mesh tests/data/anim/morph.gltf --animate --frames 3 \
  --size 32x32 -o "$T/a.png" --stats "$T/a.json" --validate
has "$T/out" "clip 0 (open, 1 s) posed on the GPU" "animate: the clip named"
[ "$(runs "$T/a.json" skin)" = 3 ] && ok || bad "animate: the skin pass did not run every frame"
expect 0 "animate on the CPU" -- "$NACRE" render materials/heart.json --mesh tests/data/anim/morph.gltf --animate \
  --frames 3 --size 32x32 -o "$T/a_cpu.png" --skin cpu
has "$T/out" "posed on the CPU" "animate on the CPU: said"
same_png() { # the 8-bit pictures $1 and $2 within one level per channel
  python3 - "$1" "$2" <<'PY'
import struct, sys, zlib
def rgba(path):
    d = open(path, "rb").read()
    pos, idat, w, h = 8, b"", 0, 0
    while pos < len(d):
        n, kind = struct.unpack(">I4s", d[pos:pos + 8])
        body = d[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour == 6, (depth, colour)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, out, prev = zlib.decompress(idat), [], bytearray(4 * w)
    for y in range(h):
        f, line = raw[y * (4 * w + 1)], bytearray(raw[y * (4 * w + 1) + 1:(y + 1) * (4 * w + 1)])
        for i in range(4 * w):
            a, b, c = line[i - 4] if i >= 4 else 0, prev[i], prev[i - 4] if i >= 4 else 0
            p = a + b - c
            pred = [0, a, b, (a + b) // 2, a if abs(p - a) <= min(abs(p - b), abs(p - c)) else b if abs(p - b) <= abs(p - c) else c][f]
            line[i] = (line[i] + pred) & 255
        out += line
        prev = line
    return out
a, b = rgba(sys.argv[1]), rgba(sys.argv[2])
worst = max(abs(x - y) for x, y in zip(a, b))
print("largest difference", worst, "of 255")
sys.exit(0 if len(a) == len(b) and worst <= 1 else 1)
PY
}
same_png "$T/a.png" "$T/a_cpu.png" && ok || bad "animate: the GPU's and the CPU's pictures differ"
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
# A scene: both glTF objects move on their own clips, the still sphere builds its light maps once
# (without shadows: with them a moving neighbour's shadow relights it every frame, test_skin).
expect 0 "scene" -- "$NACRE" render tests/data/scenes/anim.json --animate --frames 3 --size 48x48 -o "$T/sc.png" \
  --stats "$T/sc.json" --validate --shadows off
has "$T/out" "2 animated objects over 1 s posed on the GPU" "scene: the objects played"
python3 - "$T/sc.json" <<'PY' && ok || bad "scene: the skin passes or light maps of the objects"
import json, sys
objs = {o["name"]: o for o in json.load(open(sys.argv[1]))["objects"]}
runs = lambda o, n: sum(p["runs"] for p in o["passes"] if p["name"] == n)
for name in ("heart_beat.gltf/(no material)", "skin.gltf/(no material)"):
    assert runs(objs[name], "skin") == 3 and objs[name]["lightmap_updates"] == 3 and objs[name]["skin_bytes"] > 0, objs[name]
assert runs(objs["sphere"], "skin") == 0 and objs["sphere"]["skin_bytes"] == 0 and objs["sphere"]["lightmap_updates"] == 1, objs["sphere"]
PY
expect 0 "scene on the CPU" -- "$NACRE" render tests/data/scenes/anim.json --animate --frames 3 --size 48x48 \
  -o "$T/sc_cpu.png" --skin cpu
same_png "$T/sc.png" "$T/sc_cpu.png" && ok || bad "scene: the GPU's and the CPU's pictures differ"
expect 1 "scene without animations" -- "$NACRE" render materials/scenes/organs.json --animate -o "$T/x.png"
has "$T/err" "no object of" "scene without animations: why"
expect 2 "skin alone" -- "$NACRE" render materials/heart.json --skin cpu -o "$T/x.png"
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
