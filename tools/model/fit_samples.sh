#!/bin/bash
# The sample materials fitted to a physical medium (docs/physics.md, "Fitting the sample
# materials"): skin to the skin1 coefficients and heart to the chicken1 (muscle) coefficients of
# Jensen, Marschner, Levoy and Hanrahan, "A Practical Model for Subsurface Light Transport",
# SIGGRAPH 2001, Figure 5 (reduced scattering, taken as isotropic). The start is each file as of
# commit 53dbe3c (the hand-authored layers; today's sample files derive their gaps from optical
# coefficients, which --medium refuses). Run from anywhere; the fitted materials go to
# materials/fitted/NAME-MEDIUM.json (shipped), the fit's report to OUT_DIR/NAME-fit.txt.
#   tools/model/fit_samples.sh [BUILD_DIR] [OUT_DIR]
# Blender needed; the references are cached under OUT_DIR/cache.
set -euo pipefail
build=$(cd "${1:-build}" && pwd)
out=$(mkdir -p "${2:-build/model/fit}" && cd "${2:-build/model/fit}" && pwd)
cd "$(dirname "$0")/../.." # paths relative to the checkout, as the written files name them
mkdir -p materials/fitted
common=(--size 48x48 --mesh plane --samples 64 --max-samples 2048 --tolerance 0.006
        --views "0,0;40,0" --lights "20,20;-45,10" --check-views "-25,30" --check-lights "10,-40"
        --cache "$out/cache")
start=()
trap 'rm -f "${start[@]}"' EXIT
fit() { # name medium-name medium free evals
    local from="materials/.fit-53dbe3c-$1.json" # beside the current file: its texture paths resolve
    git show "53dbe3c:materials/$1.json" >"$from"
    start+=("$from")
    "$build/nacre" fit "$from" --medium "$3" --free "$4" --evals "$5" "${common[@]}" \
        -o "materials/fitted/$1-$2.json" | tee "$out/$1-fit.txt"
}
fit skin skin1 0.74/0.88/1.01,0.032/0.17/0.48 blur_per_depth.rgb,view_falloff 100
fit heart chicken1 0.15/0.21/0.38,0.015/0.077/0.19 blur_per_depth,view_falloff,blur 80
