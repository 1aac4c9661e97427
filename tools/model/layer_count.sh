#!/bin/bash
# Error against layer count (docs/physics.md 7.4): the knife edge's 2 mm of medium stood for by n
# gaps whose n - 1 layers between scatter themselves (their opacity and colour fitted, all alike,
# with blur_per_depth and view_falloff, under "blur_law": "depth"), each n fitted to the same
# physical scene, with its error on the fitted and the held-out view and its cost.
#   tools/model/layer_count.sh [BUILD_DIR] [OUT_DIR]
# Blender needed; the references are cached. Light maps of 256 keep a 64-layer fit to minutes on
# two cores (each propagation step's bilinear reads then widen the blur: the fit absorbs it).
set -euo pipefail
: "${NACRE_MODEL_LIGHTMAP:=256}"
. "$(dirname "$0")/knife.sh" "${1:-build}" "${2:-build/model/layer_count}"

write 1 depth 1 0 1 1 1 "$out/knife1.json"
after() { grep "$1" "$out/fit.txt" | sed 's/.*RMS error [0-9.]* -> //; s/ (.*//'; } # the fitted error
printf '\n%-6s %-10s %-10s %-10s %-10s %s\n' gaps fitted "held out" "frame ms" "light ms" "fitted values" |
    tee "$out/table.txt"
for n in 1 2 4 8 16 32 63; do # 63 gaps: 64 layers, the most a material has
    f="$out/slab$n.json"
    write "$n" depth 1 0 1 1 1 "$f" 0.05 0.5
    free=blur_per_depth,view_falloff
    [ "$n" -gt 1 ] && free=$free,inner_opacity,inner_base
    "$nacre" fit "$f" --reference "$out/knife1.json" --free "$free" --evals 60 "${common[@]}" \
        -o "$out/slab$n-fit.json" >"$out/fit.txt"
    read -r frame light <<<"$(cost "$out/slab$n-fit.json")"
    printf '%-6s %-10s %-10s %-10s %-10s %s\n' "$n" "$(after 'fitted pairs:')" "$(after 'held-out pairs:')" "$frame" \
        "$light" "$(grep '  after:' "$out/fit.txt" | sed 's/  after: *//')" | tee -a "$out/table.txt"
done

# The table as a plot (docs/images/layer_count.png): error against the gap count, and the cost.
plot_count "$out/table.txt" "$out/layer_count.png" 2 "GPU frame ms (256x256, lavapipe)"
