#!/bin/bash
# The light-blur law against the physical reference (docs/physics.md, "Model changes measured").
# A knife edge (an opaque black half-plane over a white floor 2 mm down, a scattering medium
# between) is fitted once as one gap; the fitted blur, falloff and absorption are then used for
# the same 2 mm cut into 2 to 63 clear gaps, under the talk's "gap" law and under "depth", and
# each is measured against the physical scene of the one gap, which is the same scene, with the
# cost of each count (median GPU frame and the light change, 256x256, this machine's device).
#   tools/model/blur_law.sh [BUILD_DIR] [OUT_DIR]
# Blender needed (nacre phys); the references are cached, so a second run takes seconds.
set -euo pipefail
. "$(dirname "$0")/knife.sh" "${1:-build}" "${2:-build/model/blur_law}"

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
