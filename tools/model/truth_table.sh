#!/bin/bash
# Rows of docs/physics.md section 13's table: materials against one ground truth (nacre phys
# --truth of TRUTH, the continuous medium under its interface), box-filtered (nacre at --aa 16),
# on the plane at 32 x 32, in the fitted view (0,15) under light (35,40) and the held-out view
# (-25,30) under (10,-40). Each FILE may be a path or REV:PATH (the file as of a commit, put
# beside the current one while it renders, so its relative texture paths resolve).
#   tools/model/truth_table.sh BUILD_DIR TRUTH.json LABEL=FILE [LABEL=FILE ...]
# Prints one markdown row per file and view: RMSE, RMSE less the reference's noise, per-channel
# gains, RMSE after them, sRGB PSNR, CIEDE2000, and nacre's render time. Blender needed for the
# references (cached: the second run of a truth costs milliseconds).
# --tolerance is given, as the fit commands give it, so that both share the cache: a tolerance
# on the command line is read as a float and keyed so (0.00200000009), the built-in default not.
# Env: TRUTH_SIZE (32x32), TRUTH_SAMPLES (1024 at most), TRUTH_CACHE (nacre phys's default).
set -euo pipefail
[ $# -ge 3 ] || { sed -n 2,11p "$0" >&2; exit 2; }
build=$(cd "$1" && pwd)
truth=$2
shift 2
size=${TRUTH_SIZE:-32x32}
max=${TRUTH_SAMPLES:-1024}
cache=()
[ -n "${TRUTH_CACHE:-}" ] && cache=(--cache "$TRUTH_CACHE")
tmp=$(mktemp -d)
made=()
cleanup() {
    rm -rf "$tmp"
    for f in "${made[@]}"; do rm -f "$f"; done
}
trap cleanup EXIT
# "fitted" and "held out" as docs/physics.md section 12 chose them
pairs=("fitted|0,15|35,40" "held out|-25,30|10,-40")
refs=()
for p in "${pairs[@]}"; do
    IFS='|' read -r kind view light <<<"$p"
    ref="$tmp/ref-${view//,/_}.exr"
    "$build/nacre" phys "$truth" --truth --mesh plane --size "$size" --view "$view" --light "$light" \
        --filter box --samples 64 --tolerance 0.002 --max-samples "$max" "${cache[@]}" -o "$ref" >"$tmp/phys.txt" 2>"$tmp/phys.err" ||
        { cat "$tmp/phys.err" >&2; exit 1; }
    refs+=("$ref")
done
echo "| material | view | RMSE | less noise | gains R, G, B | after gains | sRGB PSNR | CIEDE2000 | nacre s |"
echo "|---|---|---|---|---|---|---|---|---|"
for arg in "$@"; do
    label=${arg%%=*}
    file=${arg#*=}
    if [[ "$file" == *:* ]]; then # REV:PATH, beside the current file
        rev=${file%%:*} path=${file#*:}
        dir=$(dirname "$path")
        file="$dir/.truth-$rev-$(basename "$path")"
        git show "$rev:$path" >"$file"
        made+=("$file")
    fi
    for i in "${!pairs[@]}"; do
        IFS='|' read -r kind view light <<<"${pairs[$i]}"
        img="$tmp/nacre.exr"
        t0=$(date +%s.%N)
        "$build/nacre" render "$file" --mesh plane --size "$size" --view "$view" --light "$light" --aa 16 \
            -o "$img" >/dev/null
        t1=$(date +%s.%N)
        line=$("$build/nacre" phys "$truth" --truth --mesh plane --size "$size" --view "$view" --light "$light" \
            --filter box --samples 64 --tolerance 0.002 --max-samples "$max" "${cache[@]}" -o "$tmp/again.exr" --compare "$img" |
            grep 'against the reference')
        # "RMSE a (PSNR ..), less the reference's noise b (noise n), gains [r g b], RMSE after them c,
        #  sRGB PSNR d dB, CIEDE2000 e, N px"
        rmse=$(sed -E 's/.*RMSE ([0-9.]+) \(PSNR.*/\1/' <<<"$line")
        clean=$(sed -E "s/.*less the reference's noise ([0-9.]+).*/\1/" <<<"$line")
        gains=$(sed -E 's/.*gains \[([^]]+)\].*/\1/' <<<"$line" | awk '{printf "%.2f, %.2f, %.2f", $1, $2, $3}')
        after=$(sed -E 's/.*RMSE after them ([0-9.]+).*/\1/' <<<"$line")
        psnr=$(sed -E 's/.*sRGB PSNR ([0-9.]+) dB.*/\1/' <<<"$line")
        de=$(sed -E 's/.*CIEDE2000 ([0-9.]+).*/\1/' <<<"$line")
        printf "| %s | %s | %.4f | %.4f | %s | %.4f | %.1f dB | %.2f | %.2f |\n" "$label" "$kind" "$rmse" "$clean" \
            "$gains" "$after" "$psnr" "$de" "$(awk -v a="$t0" -v b="$t1" 'BEGIN{print b - a}')"
    done
done
