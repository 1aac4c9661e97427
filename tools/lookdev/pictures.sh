#!/usr/bin/env bash
# The look-dev pictures (issue 22 point 7, docs/lookdev.md "Beside Cycles"): the sample materials
# under installed HDRIs on a grey floor, the light's shadows on, nacre's render beside Cycles'
# render of the same physical scene, and each pair's error (nacre phys --compare) into
# WORK/errors.txt (docs/physics.md, "Error under an environment"). Cycles' scene is
# nacre phys --env --ground (a Lambertian floor of albedo 0.5 just under the mesh); nacre's is the
# scene file phys writes for it (--scene-out: the material on the mesh, the floor as the built-in
# plane under a one-layer material of that albedo, phys's camera, light and environment), its
# cast shadow from nacre's shadow maps. Both are rendered on a transparent film at one sample per
# pixel centre, so the error is on the object and the floor; nacre-tile then puts the environment
# behind both as nacre render --background env does.
#
#   tools/lookdev/pictures.sh [BUILD] [OUT_DIR]     (run from the source root; default build, docs/images)
#
# Writes OUT_DIR/lookdev_HDRI.png per HDRI: nacre's row over Cycles' row, one column a material.
# SIZE (default 160), SAMPLES (Cycles' fixed count, default 32), HDRIS (default "studio sunset":
# Blender's studiolights/world/*.exr; "none" renders the light alone and writes no picture) and
# WORK (default BUILD/lookdev) change it. Cycles' images are cached (~/.cache/nacre/phys), so a
# second run renders only what changed.
set -euo pipefail
BUILD=${1:-build}
OUT=${2:-docs/images}
SIZE=${SIZE:-160}
SAMPLES=${SAMPLES:-32}
HDRIS=${HDRIS:-studio sunset}
WORK=${WORK:-$BUILD/lookdev}
WORLD=/usr/share/blender/datafiles/studiolights/world
MATERIALS=(heart skin alien jelly deep32)
# jelly is deeper (10.5 mm) than half the heart's smallest radius of curvature, where phys's
# offset sheets would fold (docs/physics.md section 1), so it is on the sphere.
mesh_of() { [ "$1" = jelly ] && echo sphere || echo heart; }
mkdir -p "$WORK" "$OUT"
: >"$WORK/errors.txt"
for h in $HDRIS; do
  hdri=$WORLD/$h.exr
  env=(--env "$hdri")
  [ "$h" = none ] && env=()
  [ "$h" = none ] || [ -f "$hdri" ] || { echo "pictures.sh: $hdri is missing (apt-get install blender-data)" >&2; exit 1; }
  for m in "${MATERIALS[@]}"; do
    mesh=$(mesh_of "$m")
    phys=("$BUILD/nacre" phys "materials/$m.json" --mesh "$mesh" --size "${SIZE}x$SIZE" "${env[@]}" --ground
      --filter point --samples "$SAMPLES" --max-samples "$SAMPLES" -o "$WORK/${m}_${h}_cycles.exr")
    # Cycles' CPU seconds (Blender's, a child), for the budget in docs/lookdev.md; the scene file
    # of the same scene for nacre.
    /usr/bin/time -f "%U+%S s CPU, %e s wall" -o "$WORK/${m}_$h.time" "${phys[@]}" \
      --scene-out "$WORK/${m}_$h.scene.json" 2>"$WORK/${m}_$h.err" >/dev/null || { cat "$WORK/${m}_$h.err" >&2; exit 1; }
    "$BUILD/nacre" render "$WORK/${m}_$h.scene.json" --size "${SIZE}x$SIZE" -o "$WORK/${m}_$h.exr"
    # The same reference again, from the cache, against nacre's image.
    "${phys[@]}" --compare "$WORK/${m}_$h.exr" 2>"$WORK/${m}_$h.err" | tee "$WORK/${m}_$h.txt" ||
      { cat "$WORK/${m}_$h.err" >&2; exit 1; }
    echo "$m $h $mesh ($(cat "$WORK/${m}_$h.time")): $(tail -1 "$WORK/${m}_$h.txt")" >>"$WORK/errors.txt"
  done
  [ "$h" = none ] && continue
  # Each image over the environment (its own mesh's camera), then nacre's row over Cycles'.
  tiles=()
  for kind in "" _cycles; do
    for m in "${MATERIALS[@]}"; do
      "$BUILD/nacre-tile" --env "$hdri" --mesh "$(mesh_of "$m")" --gap 0 -o "$WORK/${m}_$h${kind}_bg.exr" \
        "$WORK/${m}_$h$kind.exr" >/dev/null
      tiles+=("$WORK/${m}_$h${kind}_bg.exr")
    done
  done
  "$BUILD/nacre-tile" --columns ${#MATERIALS[@]} --gap 2 -o "$OUT/lookdev_$h.png" "${tiles[@]}"
done
cat "$WORK/errors.txt"
