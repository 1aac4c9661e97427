#!/bin/bash
# What curvature costs the real-time model (docs/physics.md 7.5): nacre's parallax and UV lookups
# take the surface as flat, while on the sphere (radius R = 100 mm) the physical sheets are its
# offsets, shrunk by 1 - z / R. A faint coat over an opaque 16 x 16 checker z down (no blur, no
# view falloff, interreflection on, so the clear scene's other differences are small), at
# depth / R = 0.005 to 0.2, on the sphere and on the plane at the same depths, views 0 and 30
# degrees, light (35, 40), 128 x 128 (SIZE). Prints per row the RMS of nacre against the physical
# reference and the RMS left after nacre's best single gain (tools/phys/phys_diff).
#   tools/model/curvature.sh [BUILD_DIR] [OUT_DIR]
# Blender needed (nacre phys); the references are cached, so a second run takes seconds.
set -euo pipefail
build=${1:-build}
out=${2:-build/model/curvature}
src=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$out"
R=100 # mm, the built-in sphere's radius (engine/mesh/mesh.c)
size=${SIZE:-128x128}
phys=(--size "$size" --light 35,40 --samples 32 --max-samples 1024 --tolerance 0.003 --cache "$out/cache")

printf '| depth / R | depth mm | view | sphere: RMS, after gain | plane: RMS, after gain | reference change (sphere, plane) |\n'
printf '|---|---|---|---|---|---|\n'
for ratio in 0.005 0.02 0.05 0.1 0.2; do
    z=$(awk -v r="$ratio" -v R="$R" 'BEGIN { printf "%.6g", r * R }')
    f="$out/checker_$ratio.json"
    cat >"$f" <<EOF
{ "nacre": 1, "name": "curvature_$ratio", "units": "mm", "ambient": 0, "specular": 0, "blur_per_depth": 0,
  "view_falloff": 1000000, "interreflection": true,
  "layers": [ { "name": "coat", "base": [0.9, 0.9, 0.9], "opacity": 0.25, "blur": 0 },
              { "name": "checker", "base": "$src/tests/data/model/optics_checker.png", "depth": $z, "blur": 0 } ] }
EOF
    for view in 0,0 30,20; do
        row=()
        changes=()
        for mesh in sphere plane; do
            base="$out/${mesh}_${ratio}_${view/,/_}"
            "$build/nacre" phys "$f" --mesh "$mesh" --view "$view" "${phys[@]}" -o "$base-phys.exr" >"$base-phys.log" 2>&1
            "$build/nacre" render "$f" --mesh "$mesh" --view "$view" --size "$size" --light 35,40 -o "$base-nacre.exr" >/dev/null
            d=$("$build/tools/phys_diff" "$base-nacre.exr" "$base-phys.exr")
            row+=("$(echo "$d" | awk '{ printf "%s, %s", $2, $8 }')")
            changes+=("$(sed -n 's/.*change \([0-9.e+-]*\) (tolerance.*/\1/p' "$base-phys.log" | tail -1)")
        done
        printf '| %s | %s | %s | %s | %s | %s, %s |\n' "$ratio" "$z" "$view" "${row[0]}" "${row[1]}" "${changes[0]}" \
            "${changes[1]}"
    done
done
