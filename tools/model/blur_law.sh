#!/bin/bash
# The light-blur law against the physical reference (docs/physics.md, "Model changes measured").
# A knife edge (an opaque black half-plane over a white floor 2 mm down, a scattering medium
# between) is fitted once as one gap; the fitted blur, falloff and absorption are then used for
# the same 2 mm cut into 2 to 16 clear gaps, under the talk's "gap" law and under "depth", and
# each is measured against the physical scene of the one gap, which is the same scene, with the
# cost of each count (median GPU frame and the light change, 256x256, this machine's device).
#   tools/model/blur_law.sh [BUILD_DIR] [OUT_DIR]
# Blender needed (nacre phys); the references are cached, so a second run takes seconds.
set -euo pipefail
build=${1:-build}
out=${2:-build/model/blur_law}
nacre="$build/nacre"
src=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$out"
medium=${NACRE_MODEL_MEDIUM:-1,0.05}
# Light-map texels of 0.2 mm on the 0.2 m plane: the blur of one 2 mm gap spans about 11, so the
# 1/6 texel^2 each bilinear read adds stays small against it over 63 steps (technique.md 4).
lm=${NACRE_MODEL_LIGHTMAP:-1024}
common=(--size 48x48 --mesh plane --medium "$medium" --samples 64 --max-samples 2048 --tolerance 0.006
        --views "0,0,0.04;30,0,0.04" --lights "0,0;30,0" --check-views "-20,15,0.04" --check-lights "-25,20"
        --cache "$out/cache")

# One gap of 2 mm: n clear gaps of 2/n mm above the floor, a law, a blur, a falloff, tints.
write() { # n law blur_per_depth view_falloff_mm tint_r tint_g tint_b (sRGB, per gap) file
    local n=$1 law=$2 b=$3 vf=$4 tr=$5 tg=$6 tb=$7 f=$8 d
    d=$(awk -v n="$n" 'BEGIN { printf "%.9g", 2.0 / n }')
    {
        printf '{ "nacre": 1, "name": "knife%s_%s", "units": "mm", "ambient": 0, "lightmap_size": %s,\n' "$n" "$law" "$lm"
        printf '  "blur_law": "%s", "blur_per_depth": %s, "view_falloff": %s,\n  "layers": [\n' "$law" "$b" "$vf"
        printf '    { "name": "edge", "base": [0, 0, 0], "opacity": "%s/tests/data/model/knife_edge.png", "tint": [%s, %s, %s] },\n' \
            "$src" "$tr" "$tg" "$tb"
        for ((k = 1; k < n; ++k)); do
            printf '    { "base": [0, 0, 0], "opacity": 0, "depth": %s, "tint": [%s, %s, %s] },\n' "$d" "$tr" "$tg" "$tb"
        done
        printf '    { "name": "floor", "base": [1, 1, 1], "depth": %s } ] }\n' "$d"
    } >"$f"
}

write 1 gap 1 0 1 1 1 "$out/knife1.json"
"$nacre" fit "$out/knife1.json" --free blur_per_depth,view_falloff,tint --evals 80 "${common[@]}" \
    -o "$out/knife1-fit.json" | tee "$out/fit.txt"

# The fitted values (the writer's format: one key per line at the top, tints in sRGB).
num() { grep -o "\"$1\": [^,}]*" "$out/knife1-fit.json" | head -1 | sed 's/.*: //'; }
b=$(num blur_per_depth)
vf=$(num view_falloff)
tint=$(grep -o '"tint": \[[^]]*\]' "$out/knife1-fit.json" | head -1 | sed 's/.*\[//; s/\]//; s/ //g')
[ -n "$tint" ] || tint=1,1,1
echo "fitted on one gap: blur_per_depth $b, view_falloff $vf mm, tint (sRGB) $tint"

# The tint of one gap, spread over n as its n-th root (in linear light).
root() { # srgb n -> srgb of its linear value's n-th root
    awk -v s="$1" -v n="$2" 'function dec(c) { return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ^ 2.4 }
        function enc(c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * c ^ (1 / 2.4) - 0.055 }
        BEGIN { printf "%.6f", enc(dec(s) ^ (1 / n)) }'
}
# The cost at 256x256: the median GPU frame over an orbit of 5 (light maps once, on the first) and
# the light change (the first frame's light-map passes).
cost() {
    "$nacre" render "$1" --mesh plane --size 256x256 --frames 5 --stats "$out/stats.json" -o "$out/cost.png" >/dev/null
    # The totals only: the per-object copies under "objects" come after.
    awk 'BEGIN { RS = "{" } done { next } /"objects"/ { done = 1 } /"median_frame_gpu_ms"/ { match($0, /"median_frame_gpu_ms": [0-9.e+-]+/);
             f = substr($0, RSTART + 23, RLENGTH - 23) }
         /"name": "(lightmap|dilate|propagate-[0-9]+)"/ { match($0, /"last_gpu_ms": [0-9.e+-]+/);
             l += substr($0, RSTART + 15, RLENGTH - 15) }
         END { printf "%.2f %.1f", f, l }' "$out/stats.json"
}
printf '\n%-6s %-8s %-16s %-16s %-10s %-10s\n' slices law "fitted pairs" "held out" "frame ms" "light ms" |
    tee "$out/table.txt"
for n in 1 2 4 8 16 32 63; do # 63 gaps: 64 layers, the most a material has
    IFS=, read -r tr tg tb <<<"$tint"
    for law in gap depth; do
        [ "$n" = 1 ] && [ "$law" = depth ] && continue # one gap: the laws are the same
        f="$out/knife${n}_$law.json"
        write "$n" "$law" "$b" "$vf" "$(root "$tr" "$n")" "$(root "$tg" "$n")" "$(root "$tb" "$n")" "$f"
        "$nacre" fit "$f" --reference "$out/knife1.json" --evals 0 "${common[@]}" >"$out/measure.txt"
        fit=$(grep 'fitted pairs:' "$out/measure.txt" | sed 's/.*RMS error //')
        held=$(grep 'held-out pairs:' "$out/measure.txt" | sed 's/.*RMS error //')
        read -r frame light <<<"$(cost "$f")"
        printf '%-6s %-8s %-16s %-16s %-10s %-10s\n' "$n" "$([ "$n" = 1 ] && echo both || echo "$law")" \
            "$(echo "$fit" | cut -d' ' -f1)" "$(echo "$held" | cut -d' ' -f1)" "$frame" "$light" | tee -a "$out/table.txt"
    done
done
