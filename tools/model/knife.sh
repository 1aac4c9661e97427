# The knife-edge scenes of tools/model/ (sourced by blur_law.sh and layer_count.sh): an opaque
# black half-plane on layer 0 over a white floor 2 mm down, a scattering medium between, on the
# plane; its fit options, the material for n gaps and the cost of a material.
#   . tools/model/knife.sh BUILD_DIR OUT_DIR
set -euo pipefail
build=${1:-build}
out=${2:?the output directory}
nacre="$build/nacre"
src=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$out"
medium=${NACRE_MODEL_MEDIUM:-1,0.05}
# Light-map texels of 0.2 mm on the 0.2 m plane: the blur of one 2 mm gap spans about 11, so the
# 1/6 texel^2 each bilinear read adds stays small against it over 63 steps (technique.md 4).
lm=${NACRE_MODEL_LIGHTMAP:-1024}
common=(--size 48x48 --mesh plane --medium "$medium" --samples 64 --max-samples 2048 --tolerance 0.006
        --views "0,0,0.04;30,0,0.04" --lights "0,0;30,0" --check-views "-20,15,0.04" --check-lights "-25,20"
        --cache "$out/cache")

# One gap of 2 mm: n gaps of 2/n mm above the floor, a law, a blur, a falloff, tints; the n - 1
# layers between are clear and black unless an opacity and an sRGB grey are given.
write() { # n law blur_per_depth view_falloff_mm tint_r tint_g tint_b (sRGB, per gap) file [opacity grey]
    local n=$1 law=$2 b=$3 vf=$4 tr=$5 tg=$6 tb=$7 f=$8 a=${9:-0} g=${10:-0} d
    d=$(awk -v n="$n" 'BEGIN { printf "%.9g", 2.0 / n }')
    {
        printf '{ "nacre": 1, "name": "knife%s_%s", "units": "mm", "ambient": 0, "lightmap_size": %s,\n' "$n" "$law" "$lm"
        printf '  "blur_law": "%s", "blur_per_depth": %s, "view_falloff": %s,\n  "layers": [\n' "$law" "$b" "$vf"
        printf '    { "name": "edge", "base": [0, 0, 0], "opacity": "%s/tests/data/model/knife_edge.png", "tint": [%s, %s, %s] },\n' \
            "$src" "$tr" "$tg" "$tb"
        for ((k = 1; k < n; ++k)); do
            printf '    { "base": [%s, %s, %s], "opacity": %s, "depth": %s, "tint": [%s, %s, %s] },\n' "$g" "$g" "$g" "$a" \
                "$d" "$tr" "$tg" "$tb"
        done
        printf '    { "name": "floor", "base": [1, 1, 1], "depth": %s } ] }\n' "$d"
    } >"$f"
}

# The cost at 256x256: the median GPU frame over an orbit of 5 (light maps once, on the first) and
# the light change (the first frame's light-map passes).
cost() {
    "$nacre" render "$1" --mesh plane --size 256x256 --frames 5 --stats "$out/stats.json" -o "$out/cost.png" >/dev/null
    # The totals only: the per-object copies under "objects" come after.
    awk 'BEGIN { RS = "{" } done { next } /"objects"/ { done = 1 } /"median_frame_gpu_ms"/ { match($0, /"median_frame_gpu_ms": [0-9.e+-]+/);
             f = substr($0, RSTART + 23, RLENGTH - 23) }
         /"name": "(lightmap|dilate|propagate-[0-9]+)"/ { match($0, /"last_gpu_ms": [0-9.e+-]+/);
             l += substr($0, RSTART + 15, RLENGTH - 15) }
         END { printf "%.2f %.1f", f, l }' "$out/stats.json"
}

# The error-against-count table as a plot: error on the fitted and held-out views against the gap
# count, and the frame cost. Columns of TABLE: gaps, then fitted error at column C, held out at
# C + 1, frame ms at C + 2 (its first line a header).
plot_count() { # table png column frame-label
    command -v gnuplot >/dev/null || return 0
    local c=$3
    gnuplot <<GP
set terminal pngcairo size 760,420 font ",10"
set output "$2"
set logscale x 2
set xlabel "gaps (layers - 1)"
set ylabel "RMS error against Cycles"
set y2label "$4"
set y2tics
set ytics nomirror
set key top center
set grid
plot "$1" every ::1 using 1:$c with linespoints title "fitted views", \
     "" every ::1 using 1:$((c + 1)) with linespoints title "held-out view", \
     "" every ::1 using 1:$((c + 2)) axes x1y2 with linespoints dashtype 2 title "frame ms"
GP
    echo "plot: $2"
}
