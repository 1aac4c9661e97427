#!/usr/bin/env bash
# nacre bench --env compare (issue 22 point 6): the refusals, then the comparison at a tiny size
# under a made HDRI (a render of nacre's own, so no installed file is needed): two rows a
# material in env.csv, the environment's and the shadow maps' targets in the row with both and
# in neither of the row without (the leave-out), the changes where light maps move, env.md.
set -u
NACRE=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
. "$(dirname "$0")/bench_run.sh"
run 2 "$NACRE" bench --env studio
says "--env wants compare"
run 2 "$NACRE" bench --env-map "$T/sky.exr"
says "go with --env compare"
run 2 "$NACRE" bench --env compare --shadows compare
run 2 "$NACRE" bench --env compare --env-rotation west
run 1 "$NACRE" bench --env compare --env-map "$T/nowhere.exr" -o "$T/e0"
says "nowhere.exr"
# An equirectangular sky: a lit sheet over a coloured background, linear half floats.
run 0 "$NACRE" render materials/heart.json --mesh plane --size 64x32 --background 0.6,0.7,0.9 -o "$T/sky.exr"
run 0 "$NACRE" bench --env compare --env-map "$T/sky.exr" --env-rotation 30 --validate \
  --materials materials/heart.json,materials/alien.json --main-size 16 --frames 10 --moving-frames 1 -o "$T/e"
cat "$T/out"
csv="$T/e/env.csv"
[ -f "$csv" ] && [ -f "$T/e/env.md" ] || { echo "FAIL: no env.csv or env.md" >&2; exit 1; }
[ "$(wc -l <"$csv")" -eq 5 ] || { echo "FAIL: env.csv has not two rows a material:" >&2; cat "$csv" >&2; fail=1; }
# Columns: material,size,frames,moving_frames,case,env_bytes,shadow_bytes,steady_ms,light_change_ms,
# env_change_ms,steady_ratio,light_change_ratio,env_change_ratio.
check() { awk -F, -v m="$1" -v c="$2" "\$1 == m && \$5 == c { found = 1; if (!($3)) bad = 1 } END { exit !(found && !bad) }" "$csv" ||
  { echo "FAIL: $1 $2: not $3" >&2; grep "^$1," "$csv" >&2; fail=1; }; }
for m in heart alien; do
  check $m without '$6 == 0 && $7 == 0 && $8 > 0 && $11 == ""'
  check $m env+shadows '$6 > 0 && $7 > 0 && $8 > 0 && $11 > 0'
done
# heart keeps light maps: the light's change and the environment's are measured; alien has none.
check heart without '$4 == 1 && $9 > 0 && $10 == ""'
check heart env+shadows '$9 > 0 && $10 > 0 && $12 > 0 && $13 > 0'
check alien env+shadows '$4 == 0 && $9 == "" && $10 == "" && $12 == ""'
[ "$(grep -cE '^\| (heart|alien) \|.*\| (met|missed) \|$' "$T/e/env.md")" -eq 2 ] ||
  { echo "FAIL: env.md lacks a row per material:" >&2; cat "$T/e/env.md" >&2; fail=1; }
exit $fail
