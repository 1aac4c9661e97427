#!/usr/bin/env bash
# nacre render's look options (docs/lookdev.md): --env lights the picture; --tonemap and --exposure change the PNG and
# never the EXR; a scene file's "tonemap"/"exposure"/"background" act as the options and give way to them;
# --aa N supersamples (the stats' targets) and --aa 1 makes nothing larger. Bad values exit 2 (1
# in a scene file, at file:line:col). Ends with the "N passed, N failed" line.
set -u
NACRE=$1
PIXELS=$2
. "$(dirname "$0")/support/check.sh"

R() { "$NACRE" render materials/heart.json --size 48x48 "$@"; }
same() { cmp -s "$1" "$2" && ok || bad "$3: $1 and $2 differ"; }
differ() { cmp -s "$1" "$2" && bad "$3: $1 and $2 are the same" || ok; }

expect 0 "help" -- "$NACRE" render --help; has "$T/out" "--tonemap OP" "help tonemap"; has "$T/out" "--aa N" "help aa"
for t in none neutral aces agx; do
  expect 0 "tonemap $t" -- R --tonemap $t -o "$T/$t.png"
done
expect 0 "default" -- R -o "$T/default.png"
same "$T/default.png" "$T/neutral.png" "neutral is the default"
differ "$T/none.png" "$T/neutral.png" "neutral changes the PNG"
differ "$T/neutral.png" "$T/aces.png" "aces"
differ "$T/aces.png" "$T/agx.png" "agx"
expect 0 "exposure" -- R --tonemap none --exposure -1.5 -o "$T/ev.png"
differ "$T/none.png" "$T/ev.png" "exposure changes the PNG"
# EXR is scene-referred: the same bytes whatever the display transform.
expect 0 "exr" -- R -o "$T/plain.exr"
expect 0 "exr tonemapped" -- R --tonemap agx --exposure 3 -o "$T/agx.exr"
"$PIXELS" same "$T/plain.exr" "$T/agx.exr" && ok || bad "EXR stays linear: the pixels differ"

# A scene file's keys, and the command line over them.
printf '{ "nacre_scene": 1, "tonemap": "none", "exposure": -1.5,\n  "objects": [ { "mesh": "sphere", "material": "%s/materials/heart.json" } ] }\n' "$PWD" > "$T/look.json"
printf '{ "nacre_scene": 1,\n  "objects": [ { "mesh": "sphere", "material": "%s/materials/heart.json" } ] }\n' "$PWD" > "$T/plain.json"
expect 0 "scene keys" -- "$NACRE" render "$T/look.json" --size 48x48 -o "$T/s_keys.png"
expect 0 "scene plain" -- "$NACRE" render "$T/plain.json" --size 48x48 --tonemap none --exposure -1.5 -o "$T/s_cli.png"
same "$T/s_keys.png" "$T/s_cli.png" "the scene's tonemap and exposure"
expect 0 "scene overridden" -- "$NACRE" render "$T/look.json" --size 48x48 --tonemap neutral --exposure 0 -o "$T/s_over.png"
expect 0 "scene default" -- "$NACRE" render "$T/plain.json" --size 48x48 -o "$T/s_def.png"
same "$T/s_over.png" "$T/s_def.png" "the command line over the scene's keys"
differ "$T/s_keys.png" "$T/s_def.png" "the scene's keys change the PNG"
printf '{ "nacre_scene": 1,\n  "tonemap": "filmic", "objects": [ { "mesh": "sphere", "material": "%s/materials/heart.json" } ] }\n' "$PWD" > "$T/bad_tm.json"
expect 1 "scene bad tonemap" -- "$NACRE" check "$T/bad_tm.json"; has "$T/err" 'bad_tm.json:2:14: "tonemap" is none, neutral, aces or agx' "scene bad tonemap"
printf '{ "nacre_scene": 1, "exposure": 99,\n  "objects": [ { "mesh": "sphere", "material": "%s/materials/heart.json" } ] }\n' "$PWD" > "$T/bad_ev.json"
expect 1 "scene bad exposure" -- "$NACRE" check "$T/bad_ev.json"; has "$T/err" 'bad_ev.json:1:33:' "scene bad exposure"

# Supersampling: 2x the targets per axis at --aa 4, the image's size at --aa 1.
expect 0 "aa 4" -- R --aa 4 -o "$T/aa4.exr" --stats "$T/aa4.json"
has "$T/aa4.json" '"name": "color", "format": "rgba16f", "width": 96, "height": 96' "aa 4 targets"
has "$T/aa4.json" '"samples": 4' "aa 4 samples"
has "$T/aa4.json" '"width": 48,' "aa 4 image size"
expect 0 "aa 1" -- R -o "$T/aa1.exr" --stats "$T/aa1.json"
has "$T/aa1.json" '"name": "color", "format": "rgba16f", "width": 48, "height": 48' "aa 1 targets"
has "$T/aa1.json" '"samples": 1' "aa 1 samples"
has "$T/aa1.json" '"environment": "none"' "no env in the stats"
# The silhouette's edge: partial coverage at --aa 4, none at --aa 1.
p4=$("$PIXELS" partial "$T/aa4.exr"); p1=$("$PIXELS" partial "$T/aa1.exr")
[ "${p4:-0}" -gt 20 ] && [ "${p1:-1}" -eq 0 ] && ok || bad "partial-coverage pixels: $p4 at --aa 4, $p1 at --aa 1"

# --background: a colour leaves no pixel transparent (the --aa 4 edge blends into it) and changes
# the picture; transparent is the default; a bad value exits 2, env without an environment 1.
expect 0 "background colour" -- R --aa 4 --background 0.2,0.3,0.4 -o "$T/bg.exr"
expect 0 "background transparent" -- R --aa 4 --background transparent -o "$T/bg_t.exr"
pb=$("$PIXELS" partial "$T/bg.exr")
[ "${pb:-1}" -eq 0 ] && ok || bad "partial-coverage pixels over a colour background: $pb"
"$PIXELS" same "$T/bg_t.exr" "$T/aa4.exr" && ok || bad "--background transparent is not the default"
"$PIXELS" same "$T/bg.exr" "$T/aa4.exr" && bad "--background R,G,B changed nothing" || ok
expect 2 "background bad" -- R --background red -o "$T/bgx.png"
expect 1 "background env without one" -- R --background env -o "$T/bgx.png"
# A scene file's "background": as --background gives it; the command line's wins; bad values
# at file:line:col.
printf '{ "nacre_scene": 1, "background": [0.2, 0.3, 0.4],\n  "objects": [ { "mesh": "sphere", "material": "%s/materials/heart.json" } ] }\n' "$PWD" > "$T/bg_scene.json"
expect 0 "scene background" -- "$NACRE" render "$T/bg_scene.json" --size 48x48 --aa 4 -o "$T/sbg.exr"
expect 0 "scene background as cli" -- "$NACRE" render "$T/plain.json" --size 48x48 --aa 4 --background 0.2,0.3,0.4 -o "$T/sbg_cli.exr"
expect 0 "scene background, none" -- "$NACRE" render "$T/plain.json" --size 48x48 --aa 4 -o "$T/sbg_none.exr"
expect 0 "scene background over" -- "$NACRE" render "$T/bg_scene.json" --size 48x48 --aa 4 --background transparent -o "$T/sbg_over.exr"
"$PIXELS" same "$T/sbg.exr" "$T/sbg_cli.exr" && ok || bad "the scene's background is not --background's"
"$PIXELS" same "$T/sbg.exr" "$T/sbg_none.exr" && bad "the scene's background changed nothing" || ok
"$PIXELS" same "$T/sbg_over.exr" "$T/sbg_none.exr" && ok || bad "--background does not win over the scene's"
printf '{ "nacre_scene": 1, "background": "transparent",\n  "objects": [ { "mesh": "sphere", "material": "%s/materials/heart.json" } ] }\n' "$PWD" > "$T/bg_t.json"
expect 0 "scene background transparent" -- "$NACRE" render "$T/bg_t.json" --size 48x48 --aa 4 -o "$T/sbg_t.exr"
"$PIXELS" same "$T/sbg_t.exr" "$T/sbg_none.exr" && ok || bad "a scene's transparent background is not the default"
bg_bad() { # NAME VALUE LOCATION MESSAGE
  printf '{ "nacre_scene": 1,\n  "background": %s, "objects": [ { "mesh": "sphere", "material": "%s/materials/heart.json" } ] }\n' "$2" "$PWD" > "$T/$1.json"
  expect 1 "scene background $1" -- "$NACRE" check "$T/$1.json"; has "$T/err" "$1.json:$3: $4" "scene background $1"
}
bg_bad bg_word '"sky"' 2:17 '"background" is "env", "transparent" or \[r, g, b\], not "sky"'
bg_bad bg_num 3 2:17 '"background" is "env", "transparent" or \[r, g, b\], not a number'
bg_bad bg_two '[1, 2]' 2:17 '"background" must be an array of 3 numbers'
bg_bad bg_neg '[1, -2, 0]' 2:21 ''
bg_bad bg_env '"env"' 2:17 '"background": "env" needs the scene.s "environment"'

# The environment: an image of radiance changes the picture; at intensity 0 it is no light at
# all; a missing or broken file exits 1, a bad number 2.
HDRI=/usr/share/blender/datafiles/studiolights/world/courtyard.exr
if [ -r "$HDRI" ]; then
  expect 0 "env" -- R --env "$HDRI" -o "$T/env.exr" --stats "$T/env.json"
  has "$T/env.json" '"environment": "sh9+prefiltered"' "env in the stats"
  has "$T/env.json" '"name": "env-radiance", "format": "rgba32f", "width": 256, "height": 128' "env radiance target"
  has "$T/env.json" '"name": "env-dfg"' "env table target"
  grep -q '"env-' "$T/aa1.json" && bad "env targets without --env" || ok
  expect 0 "env rotated" -- R --env "$HDRI" --env-rotation 90 --env-intensity 2 -o "$T/env_r.exr"
  expect 0 "env off" -- R --env "$HDRI" --env-intensity 0 -o "$T/env0.exr"
  "$PIXELS" same "$T/plain.exr" "$T/env.exr" && bad "--env changed nothing" || ok
  "$PIXELS" same "$T/env.exr" "$T/env_r.exr" && bad "--env-rotation changed nothing" || ok
  "$PIXELS" same "$T/plain.exr" "$T/env0.exr" && ok || bad "--env-intensity 0 is not the picture without one"
  expect 0 "env background" -- R --env "$HDRI" --background env -o "$T/env_bg.exr"
  expect 0 "env background turned" -- R --env "$HDRI" --background env --env-rotation 90 -o "$T/env_bg_r.exr"
  "$PIXELS" same "$T/env.exr" "$T/env_bg.exr" && bad "--background env changed nothing" || ok
  "$PIXELS" same "$T/env_bg.exr" "$T/env_bg_r.exr" && bad "the background does not turn with the environment" || ok
  # The CPU reference takes the same environment: without it, it is a different picture.
  expect 0 "ref env" -- "$NACRE" ref materials/heart.json --size 24x24 --tolerance 1e-2 --env "$HDRI" -o "$T/ref_env.exr"
  expect 0 "ref plain" -- "$NACRE" ref materials/heart.json --size 24x24 --tolerance 1e-2 -o "$T/ref_plain.exr"
  "$PIXELS" same "$T/ref_env.exr" "$T/ref_plain.exr" && bad "nacre ref --env changed nothing" || ok
else
  echo "note: $HDRI is not installed (blender-data): the --env renders are not checked"
fi
# A scene file's environment, as --env gives it; the command line's wins.
if [ -r "$HDRI" ]; then
  printf '{ "nacre_scene": 1, "environment": { "map": "%s", "intensity": 0.5, "rotation": 30 },\n  "objects": [ { "mesh": "sphere", "material": "%s/materials/heart.json" } ] }\n' "$HDRI" "$PWD" > "$T/env_scene.json"
  expect 0 "scene env" -- "$NACRE" render "$T/env_scene.json" --size 48x48 -o "$T/se.exr"
  expect 0 "scene env as cli" -- "$NACRE" render "$T/plain.json" --size 48x48 --env "$HDRI" --env-intensity 0.5 --env-rotation 30 -o "$T/sc.exr"
  "$PIXELS" same "$T/se.exr" "$T/sc.exr" && ok || bad "the scene's environment is not --env's"
  expect 0 "scene env over" -- "$NACRE" render "$T/env_scene.json" --size 48x48 --env "$HDRI" --env-intensity 0 -o "$T/so.exr"
  expect 0 "scene plain exr" -- "$NACRE" render "$T/plain.json" --size 48x48 -o "$T/sp.exr"
  "$PIXELS" same "$T/so.exr" "$T/sp.exr" && ok || bad "--env does not win over the scene's environment"
  # "background": "env" is the scene's environment behind it, as --background env.
  sed 's/"nacre_scene": 1,/"nacre_scene": 1, "background": "env",/' "$T/env_scene.json" > "$T/env_bg_scene.json"
  expect 0 "scene env background" -- "$NACRE" render "$T/env_bg_scene.json" --size 48x48 -o "$T/seb.exr"
  expect 0 "scene env background as cli" -- "$NACRE" render "$T/env_scene.json" --size 48x48 --background env -o "$T/seb_cli.exr"
  "$PIXELS" same "$T/seb.exr" "$T/seb_cli.exr" && ok || bad "the scene's env background is not --background env's"
  "$PIXELS" same "$T/seb.exr" "$T/se.exr" && bad "the scene's env background changed nothing" || ok
fi
printf '{ "nacre_scene": 1, "environment": { "intensity": 2 },\n  "objects": [ { "mesh": "sphere", "material": "%s/materials/heart.json" } ] }\n' "$PWD" > "$T/env_nomap.json"
expect 1 "scene env no map" -- "$NACRE" check "$T/env_nomap.json"; has "$T/err" 'env_nomap.json:1:36: an environment needs a "map"' "scene env no map"
printf '{ "nacre_scene": 1, "environment": { "map": "nowhere.hdr" },\n  "objects": [ { "mesh": "sphere", "material": "%s/materials/heart.json" } ] }\n' "$PWD" > "$T/env_missing.json"
expect 1 "scene env missing" -- "$NACRE" check "$T/env_missing.json"; has "$T/err" 'env_missing.json:1:45: environment "nowhere.hdr"' "scene env missing"
expect 1 "env missing" -- R --env "$T/none.exr" -o "$T/x.png"; has "$T/err" "--env" "env missing"
printf 'not an image' > "$T/junk.hdr"
expect 1 "env junk" -- R --env "$T/junk.hdr" -o "$T/x.png"; has "$T/err" "junk.hdr" "env junk"
expect 2 "bad env intensity" -- R --env x.exr --env-intensity -1 -o "$T/x.png"; has "$T/err" "--env-intensity" "bad env intensity"
expect 2 "bad env rotation" -- R --env x.exr --env-rotation east -o "$T/x.png"

expect 2 "bad tonemap" -- R --tonemap filmic -o "$T/x.png"; has "$T/err" "--tonemap wants none, neutral, aces or agx" "bad tonemap"
expect 2 "bad exposure" -- R --exposure 1e3 -o "$T/x.png"; has "$T/err" "--exposure wants EV" "bad exposure"
expect 2 "bad exposure text" -- R --exposure bright -o "$T/x.png"
expect 2 "bad aa" -- R --aa 2 -o "$T/x.png"; has "$T/err" "--aa wants 1, 4, 9 or 16" "bad aa"
[ ! -e "$T/x.png" ] && ok || bad "a refused command line wrote an image"
finish cli_look
