#!/usr/bin/env bash
# nacre view end to end, in a private Xvfb on lavapipe with validation on (ctest's environment).
#   test_view.sh shot|reload|cli|scene NACRE COMPARE
# shot:   --screenshot matches nacre render of the same view; the window copy matches it too.
# reload: a material edited on disk while the viewer runs is picked up (the screenshot changes,
#         and equals nacre render of the new file), a texture too; an invalid edit keeps it
#         running, reports FILE:LINE:COL and keeps the last good material on screen.
# cli:    usage errors, a broken material in scripted mode, --save-as reproducing the material.
# scene:  a scene file: a click picks an object, the screenshot matches nacre render of the scene,
#         and edits to the scene file, a material and a texture reload live; a broken scene
#         keeps the last good one on screen and reports FILE:LINE:COL.
# Exit 77 (skipped) when no display can be had. Every check counts; ends "N passed, N failed".
set -u
MODE=$1 NACRE=$2 CMP=$3

# Always a private X server when xvfb-run exists (never a developer's desktop). Inside it the
# script exits 0, 3 (failed) or 77; anything else is xvfb-run itself failing: no display.
if [ -z "${NACRE_VIEW_IN_XVFB:-}" ]; then
  if command -v xvfb-run >/dev/null 2>&1; then
    NACRE_VIEW_IN_XVFB=1 xvfb-run -a -s "-screen 0 1280x1024x24 -nolisten tcp" bash "$0" "$@"
    rc=$?
    case $rc in
      0) exit 0 ;;
      3) exit 1 ;;
      77) exit 77 ;;
      *) echo "skip: xvfb-run could not start an X server (exit $rc)"; exit 77 ;;
    esac
  elif [ -z "${DISPLAY:-}" ]; then
    echo "skip: no xvfb-run and no DISPLAY"
    exit 77
  fi
fi

T=$(mktemp -d)
VPID=
cleanup() { [ -n "$VPID" ] && kill "$VPID" 2>/dev/null; rm -rf "$T"; }
trap cleanup EXIT
pass=0 fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }
finish() { echo "view $MODE: $pass passed, $fail failed"; [ "$fail" -eq 0 ] && exit 0 || exit 3; }
skip_if_no_window() {
  if grep -q "cannot open a window" "$1"; then echo "skip: $(grep 'cannot open a window' "$1")"; exit 77; fi
}
# expect CODE WHAT -- command...: stdout/stderr in $T/out, $T/err
expect() {
  local want=$1 what=$2; shift 3
  "$@" >"$T/out" 2>"$T/err"; local got=$?
  skip_if_no_window "$T/err"
  if [ "$got" -eq "$want" ]; then ok; else bad "$what: exit $got, wanted $want"; sed 's/^/  | /' "$T/err" "$T/out" >&2; fi
}
has() { if grep -q -- "$2" "$1"; then ok; else bad "$3: '$2' not in $(basename "$1")"; sed 's/^/  | /' "$1" >&2; fi; }
hasnt() { if grep -q -- "$2" "$1"; then bad "$3: '$2' in $(basename "$1")"; sed 's/^/  | /' "$1" >&2; else ok; fi; }
check() { local what=$1; shift; if "$@" >"$T/cmp" 2>&1; then ok; else bad "$what"; sed 's/^/  | /' "$T/cmp" >&2; fi; }
# The viewer shows and saves the picture through nacre render's PNG tone map (neutral unless told).
render() { "$NACRE" render "$@" >/dev/null 2>"$T/rerr" || { bad "nacre render $*"; sed 's/^/  | /' "$T/rerr" >&2; }; }
# The live viewer ($VPID, its stdout in $T/log): lines matching, waiting for them, screenshots.
count() { grep -c -- "$1" "$2" 2>/dev/null || true; }
wait_count() { # PATTERN FILE N SECONDS: true once FILE has N lines matching
  local i=0 lim=$(($4 * 10))
  while [ "$(count "$1" "$2")" -lt "$3" ]; do
    kill -0 "$VPID" 2>/dev/null || return 1
    i=$((i + 1)); [ $i -ge $lim ] && return 1
    sleep 0.1
  done
}
shots=0
shoot() { # NAME: SIGUSR1, wait for the screenshot line in $T/log, keep a copy of $T/s.png
  shots=$((shots + 1))
  kill -USR1 "$VPID"
  if wait_count "screenshot " "$T/log" $shots 20; then cp "$T/s.png" "$T/$1.png"; ok; else bad "screenshot $1"; fi
}

# The same engine, device and passes: the images should be identical; allowed: RMSE 0.002 and
# 0.02 per channel (linear). The window copy goes through the GPU's tone pass (float, a half-float
# image) and a blit's sRGB encode instead of the CPU's tone map (double) and the PNG writer's:
# within 2 codes of 8 bits, RMSE 0.01.
SAME_RMSE=0.002 SAME_MAX=0.02 WIN_RMSE=0.01 WIN_MAX=0.05

case "$MODE" in
shot)
  S=128x128
  expect 0 "heart" -- "$NACRE" view materials/heart.json --size $S --frames 3 --beat off --no-panel \
    --screenshot "$T/v.png" --window-screenshot "$T/w.png"
  has "$T/out" "ready:" "heart ready"; hasnt "$T/err" "validation error" "heart validation"
  # A picture at once: the first frame is a normal-taps preview, the light maps come after it
  # was presented (the screenshot, taken once they are in, still matches nacre render).
  has "$T/out" "ready: .*(normal-taps preview, refining)" "heart: the preview first"
  has "$T/out" "refined: light maps in [0-9]* ms after the preview" "heart: then the light maps"
  # built over frames on the worker (one light-map pass each: 4 for the heart's 2 layers), never in one
  has "$T/out" "after the preview (4 frames, built on the worker)" "heart: the light maps staged"
  render materials/heart.json --size $S -o "$T/r.png"
  check "heart: viewer screenshot = nacre render" "$CMP" same "$T/v.png" "$T/r.png" $SAME_RMSE $SAME_MAX
  check "heart: window copy = engine image" "$CMP" same "$T/w.png" "$T/v.png" $WIN_RMSE $WIN_MAX
  check "heart: not blank" "$CMP" varied "$T/v.png" 0.2

  # The look: the window goes through the tone map and exposure of nacre render's PNG (the GPU's
  # tone pass against the CPU's, from one nacre/tonemap.h); none is another picture.
  expect 0 "heart, tonemap none" -- "$NACRE" view materials/heart.json --size $S --frames 3 --beat off --no-panel \
    --tonemap none --screenshot "$T/vn.png" --window-screenshot "$T/wn.png"
  render materials/heart.json --size $S --tonemap none -o "$T/rn.png"
  check "tonemap none: viewer screenshot = nacre render" "$CMP" same "$T/vn.png" "$T/rn.png" $SAME_RMSE $SAME_MAX
  check "tonemap none: window = nacre render" "$CMP" same "$T/wn.png" "$T/rn.png" $WIN_RMSE $WIN_MAX
  check "tonemap: neutral's window is not none's" "$CMP" differ "$T/w.png" "$T/wn.png" 0.01
  check "tonemap: neutral's window = nacre render's PNG" "$CMP" same "$T/w.png" "$T/r.png" $WIN_RMSE $WIN_MAX
  for look in "aces 1.5" "agx -1"; do
    read -r op ev <<<"$look"
    expect 0 "heart, tonemap $op exposure $ev" -- "$NACRE" view materials/heart.json --size $S --frames 3 --beat off \
      --no-panel --tonemap "$op" --exposure "$ev" --window-screenshot "$T/wl.png"
    render materials/heart.json --size $S --tonemap "$op" --exposure "$ev" -o "$T/rl.png"
    check "tonemap $op, exposure $ev: window = nacre render" "$CMP" same "$T/wl.png" "$T/rl.png" $WIN_RMSE $WIN_MAX
    check "tonemap $op, exposure $ev: not neutral's" "$CMP" differ "$T/wl.png" "$T/w.png" 0.01
  done
  hasnt "$T/err" "validation error" "tonemap validation"

  # Shadows: --shadows off seeds the checkbox; the sphere's shadow leaves the plane.
  P=tests/data/scenes/shadow_plane.json
  expect 0 "shadow plane" -- "$NACRE" view $P --size 96x96 --frames 3 --no-panel --screenshot "$T/vs.png"
  expect 0 "shadow plane, off" -- "$NACRE" view $P --size 96x96 --frames 3 --no-panel --shadows off \
    --screenshot "$T/vso.png"
  hasnt "$T/err" "validation error" "shadows validation"
  render $P --size 96x96 -o "$T/rs.png"
  render $P --size 96x96 --shadows off -o "$T/rso.png"
  check "shadows: viewer = nacre render" "$CMP" same "$T/vs.png" "$T/rs.png" $SAME_RMSE $SAME_MAX
  check "shadows off: viewer = nacre render --shadows off" "$CMP" same "$T/vso.png" "$T/rso.png" $SAME_RMSE $SAME_MAX
  check "shadows: off is another picture" "$CMP" differ "$T/vs.png" "$T/vso.png" 0.002
  expect 2 "view, bad --shadows" -- "$NACRE" view materials/heart.json --frames 1 --shadows maybe
  expect 2 "view, bad --tonemap" -- "$NACRE" view materials/heart.json --frames 1 --tonemap filmic

  # An environment (an installed HDRI, where blender-data is): the same light as nacre render's.
  HDRI=/usr/share/blender/datafiles/studiolights/world/forest.exr
  if [ -r "$HDRI" ]; then
    expect 0 "heart, env" -- "$NACRE" view materials/heart.json --size $S --frames 3 --beat off --no-panel \
      --env "$HDRI" --env-rotation 60 --screenshot "$T/ve.png"
    render materials/heart.json --size $S --env "$HDRI" --env-rotation 60 -o "$T/re.png"
    check "heart, env: viewer screenshot = nacre render" "$CMP" same "$T/ve.png" "$T/re.png" $SAME_RMSE $SAME_MAX
    check "heart, env: not the picture without it" "$CMP" differ "$T/ve.png" "$T/v.png" 0.01
  fi
  expect 1 "view, missing env" -- "$NACRE" view materials/heart.json --frames 1 --env "$T/none.exr"

  # Another material, mesh, view and light, with the panel: the engine image still matches, and
  # the window screenshot has the window's size with the panel in it.
  expect 0 "skin, sphere, other view, panel" -- "$NACRE" view materials/skin.json --mesh sphere --size 420x300 --frames 3 \
    --view 40,-10 --light 120,30 --screenshot "$T/v2.png" --window-screenshot "$T/wp.png"
  hasnt "$T/err" "validation error" "skin validation"
  render materials/skin.json --mesh sphere --size 420x300 --view 40,-10 --light 120,30 -o "$T/r2.png"
  check "skin: viewer screenshot = nacre render" "$CMP" same "$T/v2.png" "$T/r2.png" $SAME_RMSE $SAME_MAX
  check "panel: window size" "$CMP" size "$T/wp.png" 420 300
  check "panel: drawn over the image" "$CMP" differ "$T/wp.png" "$T/v2.png" 0.01
  ;;

reload)
  cp materials/textures/heart_muscle.png "$T/tex.png"
  write_material() { # COLOUR [EXTRA] -> m.json, written like an editor: temp file + rename
    cat >"$T/m.json.new" <<EOF
{
    "nacre": 1,
    "lightmap_size": 64,
    "layers": [
        { "base": $1, "opacity": ${2:-0.5} },
        { "base": "tex.png", "depth": 2 }
    ]
}
EOF
    mv "$T/m.json.new" "$T/m.json"
  }
  shots=0
  ref() { render "$T/m.json" --mesh sphere --size 96x96 -o "$T/$1.png"; }

  write_material "[0.9, 0.8, 0.7]"
  "$NACRE" view "$T/m.json" --mesh sphere --size 96x96 --render-scale 1 --screenshot "$T/s.png" >"$T/log" 2>"$T/elog" &
  VPID=$!
  if ! wait_count "ready:" "$T/log" 1 30; then
    skip_if_no_window "$T/elog"
    bad "viewer did not start"; sed 's/^/  | /' "$T/elog" >&2; finish
  fi
  ok
  shoot s0; ref r0
  check "start: = nacre render" "$CMP" same "$T/s0.png" "$T/r0.png" $SAME_RMSE $SAME_MAX

  # Idle, the viewer sleeps: under a quarter of a core over two seconds (it wakes 4 times a
  # second to stat the files). A spinning loop would use all of one.
  cpu_ticks() { awk '{print $14 + $15}' "/proc/$VPID/stat"; }
  if [ -r "/proc/$VPID/stat" ]; then
    sleep 0.5; c0=$(cpu_ticks); sleep 2; c1=$(cpu_ticks)
    tps=$(getconf CLK_TCK)
    echo "idle: $((c1 - c0)) CPU ticks in 2 s ($tps per second)"
    [ $((c1 - c0)) -lt $((tps / 2)) ] && ok || bad "idle viewer used $((c1 - c0)) ticks of CPU in 2 s"
  fi

  # 1. The material changes: picked up, the screenshot changes to the new material.
  t0=${EPOCHREALTIME:-0}
  write_material "[0.2, 0.5, 0.9]"
  if wait_count "reloaded" "$T/log" 1 10; then ok; else bad "material edit not picked up"; fi
  t1=${EPOCHREALTIME:-0}
  echo "material edit picked up after $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }') s"
  shoot s1; ref r1
  check "edit: screenshot changed" "$CMP" differ "$T/s1.png" "$T/s0.png" 0.005
  check "edit: = nacre render of the new file" "$CMP" same "$T/s1.png" "$T/r1.png" $SAME_RMSE $SAME_MAX

  # 2. A texture it uses changes in place: picked up too (light maps rebuilt with it).
  cp materials/textures/skin_dermis.png "$T/tex.png"
  if wait_count "reloaded" "$T/log" 2 10; then ok; else bad "texture edit not picked up"; fi
  shoot s2; ref r2
  check "texture: screenshot changed" "$CMP" differ "$T/s2.png" "$T/s1.png" 0.002
  check "texture: = nacre render" "$CMP" same "$T/s2.png" "$T/r2.png" $SAME_RMSE $SAME_MAX

  # 3. An invalid value: reported with file:line:col, still running, last good material kept.
  write_material "[0.9, 0.1, 0.1]" 1.5
  if wait_count 'm.json:5:[0-9]*: "opacity" must be in \[0, 1\], got 1.5' "$T/elog" 1 10; then ok; else
    bad "invalid edit not reported"; sed 's/^/  | /' "$T/elog" >&2; fi
  kill -0 "$VPID" 2>/dev/null && ok || bad "viewer died on an invalid edit"
  shoot s3
  check "invalid: last good material still shown" "$CMP" same "$T/s3.png" "$T/s2.png" 0 0

  # 4. A syntax error (a half-written file) as well.
  printf '{ "nacre": 1, "layers": [ { "base": [0.1, ' >"$T/m.json"
  if wait_count 'm.json:1:[0-9]*: unexpected end of file' "$T/elog" 1 10; then ok; else
    bad "syntax error not reported"; sed 's/^/  | /' "$T/elog" >&2; fi
  shoot s4
  check "syntax error: last good material still shown" "$CMP" same "$T/s4.png" "$T/s2.png" 0 0

  # 5. Fixed again: back to normal.
  write_material "[0.9, 0.8, 0.7]"
  if wait_count "reloaded" "$T/log" 3 10; then ok; else bad "fixed file not picked up"; fi
  shoot s5; ref r5
  check "fixed: = nacre render" "$CMP" same "$T/s5.png" "$T/r5.png" $SAME_RMSE $SAME_MAX

  kill -TERM "$VPID"
  wait "$VPID"; rc=$?; VPID=
  [ "$rc" -eq 0 ] && ok || { bad "viewer exit status $rc after SIGTERM"; sed 's/^/  | /' "$T/elog" >&2; }
  hasnt "$T/elog" "validation error" "reload validation"
  ;;

cli)
  expect 0 "help" -- "$NACRE" view --help;            has "$T/out" "--frames N" "help"; has "$T/out" "controls:" "help controls"
  expect 2 "no material" -- "$NACRE" view
  expect 2 "unknown option" -- "$NACRE" view materials/heart.json --shiny
  expect 2 "bad beat" -- "$NACRE" view materials/heart.json --beat maybe;   has "$T/err" "--beat" "bad beat"
  expect 2 "bad size" -- "$NACRE" view materials/heart.json --size 0x9
  expect 2 "bad frames" -- "$NACRE" view materials/heart.json --frames 0
  expect 2 "bad render scale" -- "$NACRE" view materials/heart.json --render-scale 3
  expect 2 "bad screenshot" -- "$NACRE" view materials/heart.json --screenshot "$T/x.bmp"
  expect 2 "missing value" -- "$NACRE" view materials/heart.json --mesh
  expect 2 "bad adaptive" -- "$NACRE" view materials/heart.json --adaptive maybe; has "$T/err" "--adaptive" "bad adaptive"
  expect 2 "bad orbit" -- "$NACRE" view materials/heart.json --orbit 0
  # The pipeline cache: written on exit into --pipeline-cache; a corrupt file is said and ignored
  # (the run still succeeds) and rewritten. --trace prints the frame times; --orbit drags.
  expect 0 "pipeline cache" -- "$NACRE" view materials/heart.json --frames 2 --size 48x48 --no-panel --beat off \
    --pipeline-cache "$T/pc" --trace --orbit 3
  has "$T/out" "view: trace: .* frames, median .* ms, longest" "trace summary"
  has "$T/out" "view: trace: while interacting: 3 frames" "trace of the orbit"
  ls "$T/pc"/pipelines-*.bin >/dev/null 2>&1 && ok || bad "pipeline cache written"
  for f in "$T/pc"/pipelines-*.bin; do printf 'garbage' >"$f"; done
  expect 0 "corrupt pipeline cache" -- "$NACRE" view materials/heart.json --frames 2 --size 48x48 --no-panel --beat off \
    --pipeline-cache "$T/pc"
  has "$T/err" "pipeline cache .*: ignored (not a nacre pipeline cache)" "corrupt cache said"
  expect 0 "rewritten pipeline cache" -- "$NACRE" view materials/heart.json --frames 2 --size 48x48 --no-panel --beat off \
    --pipeline-cache "$T/pc"
  hasnt "$T/err" "pipeline cache" "rewritten cache loads"
  # Renderers are built on a worker thread (tools/view/builder.c): with each build slowed by
  # 1.5 s (the test hook), the loop goes on presenting frames meanwhile (it presented none while
  # it built them itself), and the run still ends refined, validation clean.
  expect 0 "slow build" -- env NACRE_VIEW_BUILD_DELAY_MS=1500 "$NACRE" view materials/heart.json --frames 2 \
    --size 48x48 --no-panel --beat off --pipeline-cache "" --trace
  n=$(sed -n 's/^view: trace: \([0-9]*\) frames presented while renderers were built.*/\1/p' "$T/out")
  [ "${n:-0}" -ge 3 ] && ok || bad "frames presented during two 1.5 s builds: '${n:-none}', wanted 3 or more"
  has "$T/out" "refined: light maps in [0-9]* ms after the preview" "slow build: refined"
  "$NACRE" --help | grep -q "view MATERIAL" && ok || bad "nacre --help lists view"

  printf '{ "nacre": 1,\n  "layers": [ { "depth": -1 } ] }\n' >"$T/bad.json"
  expect 1 "broken material, scripted" -- "$NACRE" view "$T/bad.json" --frames 1 --size 32x32
  has "$T/err" "bad.json:2:" "broken material location"
  expect 1 "missing mesh" -- "$NACRE" view materials/heart.json --frames 1 --size 32x32 --mesh "$T/none.gltf"
  # a mesh file's animation plays on its own (the panel's play, scrub and speed drive it)
  expect 0 "animation" -- "$NACRE" view materials/heart.json --frames 3 --size 48x48 --validate --mesh tests/data/anim/skin.gltf
  cat "$T/out" "$T/err" > "$T/both"
  has "$T/both" "skin.gltf: 1 animation(s); playing clip 0 (bend, 1 s)" "animation plays"

  # save as: into another directory (texture paths rewritten relative to it); nacre check
  # accepts it and it renders exactly as the original.
  mkdir -p "$T/out dir"
  expect 0 "save as" -- "$NACRE" view materials/heart.json --frames 2 --size 48x48 --no-panel --beat off \
    --save-as "$T/out dir/heart2.json"
  has "$T/out" "saved" "save as message"
  expect 0 "check saved" -- "$NACRE" check "$T/out dir/heart2.json"; has "$T/out" "ok" "check saved"
  has "$T/out dir/heart2.json" 'materials/textures/heart_membrane.png"' "saved texture path"
  ls "$T/out dir" | grep -q tmp && bad "temporary file left behind" || ok
  render materials/heart.json --size 32x32 -o "$T/a.png"
  render "$T/out dir/heart2.json" --size 32x32 -o "$T/b.png"
  check "saved material renders the same" "$CMP" same "$T/a.png" "$T/b.png" 0 0
  ;;
scene)
  # A scene of three objects and two materials in a scratch directory, edited while it runs.
  write_scene() { # X of the sphere -> scene.json (temp file + rename, like an editor)
    cat >"$T/scene.json.new" <<EOF2
{ "nacre_scene": 1,
  "objects": [
    { "mesh": "heart", "material": "red.json", "translate": [-0.12, 0, 0] },
    { "mesh": "sphere", "material": "blue.json", "translate": [$1, 0, 0] },
    { "mesh": "cube", "material": "red.json", "translate": [0, 0, -0.15], "scale": 0.6 }
  ] }
EOF2
    mv "$T/scene.json.new" "$T/scene.json"
  }
  write_color() { # FILE COLOUR
    printf '{ "nacre": 1, "lightmap_size": 64,\n  "layers": [ { "base": %s, "opacity": 0.5 }, { "base": "tex.png", "depth": 2 } ] }\n' \
      "$2" >"$T/$1.new"
    mv "$T/$1.new" "$T/$1"
  }
  cp materials/textures/heart_muscle.png "$T/tex.png"
  write_color red.json "[0.8, 0.2, 0.2]"; write_color blue.json "[0.2, 0.3, 0.9]"; write_scene 0.12
  S=240x160

  # Scripted: a click on the sphere picks it; without the panel the image is nacre render's.
  expect 0 "scene, scripted" -- "$NACRE" view "$T/scene.json" --size $S --frames 3 --no-panel --pick 200,80 \
    --screenshot "$T/v.png"
  has "$T/out" "picked sphere" "pick by click"; hasnt "$T/err" "validation error" "scene validation"
  has "$T/out" "refined: light maps in [0-9]* ms after the preview" "scene: a preview, then the light maps"
  render "$T/scene.json" --size $S -o "$T/r.png"
  check "scene: viewer screenshot = nacre render" "$CMP" same "$T/v.png" "$T/r.png" $SAME_RMSE $SAME_MAX
  check "scene: not blank" "$CMP" varied "$T/v.png" 0.2
  # A scene's animated objects play in the viewer, posed by the skin pass (docs/scenes.md).
  expect 0 "scene, animated" -- "$NACRE" view tests/data/scenes/anim.json --size 160x120 --frames 4 --no-panel \
    --screenshot "$T/anim.png"
  has "$T/out" "2 animated object(s), the scene's clip 1 s" "scene, animated: the objects play"
  hasnt "$T/out" "posed on the CPU" "scene, animated: on the GPU"; hasnt "$T/err" "validation error" "scene, animated: validation"
  expect 0 "scene, panel" -- "$NACRE" view "$T/scene.json" --size 480x270 --frames 2 --window-screenshot "$T/w.png"
  has "$T/out" "opened $T/red.json" "first object with a material file picked"
  expect 2 "scene: --mesh refused" -- "$NACRE" view "$T/scene.json" --mesh sphere; has "$T/err" "names its meshes" "mesh msg"

  # Live: the scene file, a material it names and a texture, each picked up; a broken scene
  # keeps the last good one on screen and says file:line:col.
  shots=0
  "$NACRE" view "$T/scene.json" --size $S --render-scale 1 --no-panel --screenshot "$T/s.png" >"$T/log" 2>"$T/elog" &
  VPID=$!
  if ! wait_count "ready:" "$T/log" 1 30; then
    skip_if_no_window "$T/elog"
    bad "viewer did not start on a scene"; sed 's/^/  | /' "$T/elog" >&2; finish
  fi
  shoot s0
  write_scene 0.16
  if wait_count "reloaded $T/scene.json" "$T/log" 1 10; then ok; else bad "scene edit not picked up"; fi
  shoot s1; render "$T/scene.json" --size $S -o "$T/r1.png"
  check "scene edit: changed" "$CMP" differ "$T/s1.png" "$T/s0.png" 0.002
  check "scene edit: = nacre render" "$CMP" same "$T/s1.png" "$T/r1.png" $SAME_RMSE $SAME_MAX
  write_color blue.json "[0.2, 0.9, 0.3]"
  if wait_count "reloaded $T/scene.json" "$T/log" 2 10; then ok; else bad "material edit not picked up"; fi
  shoot s2; render "$T/scene.json" --size $S -o "$T/r2.png"
  check "material edit: = nacre render" "$CMP" same "$T/s2.png" "$T/r2.png" $SAME_RMSE $SAME_MAX
  cp materials/textures/skin_dermis.png "$T/tex.png"
  if wait_count "reloaded $T/scene.json" "$T/log" 3 10; then ok; else bad "texture edit not picked up"; fi
  shoot s3; render "$T/scene.json" --size $S -o "$T/r3.png"
  check "texture edit: = nacre render" "$CMP" same "$T/s3.png" "$T/r3.png" $SAME_RMSE $SAME_MAX
  printf '{ "nacre_scene": 1,\n  "objects": [ { "mesh": "heart", "material": "red.json", "spin": 1 } ] }\n' >"$T/scene.json"
  if wait_count 'scene.json:2:[0-9]*: ' "$T/elog" 1 10; then ok; else bad "broken scene not reported"; sed 's/^/  | /' "$T/elog" >&2; fi
  shoot s4
  check "broken scene: last good kept" "$CMP" same "$T/s4.png" "$T/s3.png" 0 0
  kill -TERM "$VPID"
  wait "$VPID"; rc=$?; VPID=
  [ "$rc" -eq 0 ] && ok || { bad "viewer exit status $rc"; sed 's/^/  | /' "$T/elog" >&2; }
  hasnt "$T/elog" "validation error" "scene reload validation"
  ;;
*)
  echo "usage: test_view.sh shot|reload|cli|scene NACRE COMPARE" >&2
  exit 2
  ;;
esac
finish
