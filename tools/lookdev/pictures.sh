#!/usr/bin/env bash
# The look-dev pictures (issue 22 point 7, docs/lookdev.md "Beside Cycles"): the sample materials
# under installed HDRIs, the light's shadows on, nacre's render beside Cycles' render of the same
# physical scene (nacre phys --env), and each pair's error (nacre phys --compare) into
# WORK/errors.txt (docs/physics.md, "Error under an environment"). Both are rendered on a
# transparent film at one sample per pixel centre, so the error is on the object alone; nacre-tile
# then puts the environment behind both as nacre render --background env does.
#
#   tools/lookdev/pictures.sh [BUILD] [OUT_DIR]     (run from the source root; default build, docs/images)
#
# Writes OUT_DIR/lookdev_HDRI.png per HDRI: nacre's row over Cycles' row, one column a material.
# SIZE (default 160), SAMPLES (Cycles' fixed count, default 32), HDRIS (default "studio sunset":
# Blender's studiolights/world/*.exr) and WORK (default BUILD/lookdev) change it. Cycles' images
# are cached (~/.cache/nacre/phys), so a second run renders only what changed.
set -euo pipefail
BUILD=${1:-build}
OUT=${2:-docs/images}
SIZE=${SIZE:-160}
SAMPLES=${SAMPLES:-32}
HDRIS=${HDRIS:-studio sunset}
WORK=${WORK:-$BUILD/lookdev}
WORLD=/usr/share/blender/datafiles/studiolights/world
MATERIALS=(heart skin alien jelly deep32)
# The heart shadows itself; jelly is deeper (10.5 mm) than half the heart's smallest radius of
# curvature, where phys's offset sheets would fold (docs/physics.md section 1), so it is on the
# sphere, which casts no shadow on itself.
mesh_of() { [ "$1" = jelly ] && echo sphere || echo heart; }
mkdir -p "$WORK" "$OUT"
: >"$WORK/errors.txt"
for h in $HDRIS; do
  hdri=$WORLD/$h.exr
  [ -f "$hdri" ] || { echo "pictures.sh: $hdri is missing (apt-get install blender-data)" >&2; exit 1; }
  for m in "${MATERIALS[@]}"; do
    mesh=$(mesh_of "$m")
    "$BUILD/nacre" render "materials/$m.json" --mesh "$mesh" --size "${SIZE}x$SIZE" --env "$hdri" \
      -o "$WORK/${m}_$h.exr"
    # Cycles' CPU seconds (Blender's, a child), for the budget in docs/lookdev.md.
    /usr/bin/time -f "%U+%S s CPU, %e s wall" -o "$WORK/${m}_$h.time" "$BUILD/nacre" phys "materials/$m.json" --mesh "$mesh" --size "${SIZE}x$SIZE" --env "$hdri" \
      --filter point --samples "$SAMPLES" --max-samples "$SAMPLES" -o "$WORK/${m}_${h}_cycles.exr" \
      --compare "$WORK/${m}_$h.exr" 2>"$WORK/${m}_$h.err" | tee "$WORK/${m}_$h.txt" ||
      { cat "$WORK/${m}_$h.err" >&2; exit 1; }
    echo "$m $h $mesh ($(cat "$WORK/${m}_$h.time")): $(tail -1 "$WORK/${m}_$h.txt")" >>"$WORK/errors.txt"
  done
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
