#!/usr/bin/env bash
# A/B timing of two nacre builds in one run: tools/bench_ab.sh OLD_NACRE NEW_NACRE [ROUNDS].
# For each case below, the two binaries render the same frames in alternation (A B A B ...), so
# drift of a shared host hits both alike; each render is `nacre render --frames 12` (median GPU
# frame over 12 frames, camera orbiting). Prints the median over rounds of each, and old / new.
# MAT_A and MAT_B name each binary's material directory (default materials/ for both): an old
# build may not read files written for a newer format.
# docs/performance.md ("What the profile showed", "Before and after issue 12") quotes runs of it.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { echo "usage: $0 OLD_NACRE NEW_NACRE [ROUNDS]" >&2; exit 2; }
A=$1 B=$2 ROUNDS=${3:-3}
for bin in "$A" "$B"; do [ -x "$bin" ] || { echo "$0: $bin is not an executable" >&2; exit 2; }; done
SIZE=${SIZE:-256x256}
MAT_A=${MAT_A:-materials} MAT_B=${MAT_B:-materials}
for d in "$MAT_A" "$MAT_B"; do [ -d "$d" ] || { echo "$0: $d is not a directory" >&2; exit 2; }; done
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

# material mode taps light-map-size path
CASES=(
  "heart lightmap 12 512 fragment"
  "heart lightmap 64 512 fragment"
  "skin lightmap 12 512 fragment"
  "jelly lightmap 12 512 fragment"
  "jelly lightmap 64 512 fragment"
  "jelly blurred-normal 8 512 fragment"
  "alien normal-taps 12 512 fragment"
  "deep32 lightmap 8 256 fragment"
  "heart lightmap 12 512 compute"
  "deep32 lightmap 8 256 compute"
)

frame_ms() { # binary material mode taps lm path -> median GPU frame ms
  local dir=$MAT_A
  [ "$1" = "$A" ] || dir=$MAT_B
  "$1" render "$dir/$2.json" --size "$SIZE" --mode "$3" --taps "$4" --lightmap-size "$5" --path "$6" \
    --frames 12 -o "$TMP/img.exr" --stats "$TMP/stats.json" >/dev/null
  sed -n 's/.*"median_frame_gpu_ms": *\([0-9.eE+-]*\).*/\1/p' "$TMP/stats.json"
}
median() { sort -g | awk '{v[NR] = $1} END {print NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }

printf '%s, %s, %d rounds each\n' "$SIZE" "$(date -u +%Y-%m-%dT%H:%MZ)" "$ROUNDS"
printf '| case | path | old ms | new ms | old / new |\n|---|---|---:|---:|---:|\n'
for c in "${CASES[@]}"; do
  read -r mat mode taps lm path <<<"$c"
  : >"$TMP/a"; : >"$TMP/b"
  frame_ms "$A" "$mat" "$mode" "$taps" "$lm" "$path" >/dev/null # compile both first: not timed
  frame_ms "$B" "$mat" "$mode" "$taps" "$lm" "$path" >/dev/null
  for ((i = 0; i < ROUNDS; ++i)); do
    frame_ms "$A" "$mat" "$mode" "$taps" "$lm" "$path" >>"$TMP/a"
    frame_ms "$B" "$mat" "$mode" "$taps" "$lm" "$path" >>"$TMP/b"
  done
  a=$(median <"$TMP/a") b=$(median <"$TMP/b")
  printf '| %s %s, %s taps, lm %s | %s | %.1f | %.1f | %.2fx |\n' "$mat" "$mode" "$taps" "$lm" "$path" "$a" "$b" \
    "$(awk -v a="$a" -v b="$b" 'BEGIN {print (b > 0 ? a / b : 0)}')"
done
