#!/bin/bash
# The sample materials fitted to a physical medium (docs/physics.md, "Fitting the sample
# materials"): skin to the skin1 coefficients and heart to the chicken1 (muscle) coefficients of
# Jensen, Marschner, Levoy and Hanrahan, "A Practical Model for Subsurface Light Transport",
# SIGGRAPH 2001, Figure 5 (reduced scattering, taken as isotropic). Run from anywhere; the fitted
# materials go to materials/fitted/NAME.json (shipped), the fit's report to OUT_DIR/NAME-fit.txt.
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
fit() { # name medium free evals
    "$build/nacre" fit "materials/$1.json" --medium "$2" --free "$3" --evals "$4" "${common[@]}" \
        -o "materials/fitted/$1.json" | tee "$out/$1-fit.txt"
}
fit skin 0.74/0.88/1.01,0.032/0.17/0.48 blur_per_depth.rgb,view_falloff 100
fit heart 0.15/0.21/0.38,0.015/0.077/0.19 blur_per_depth,view_falloff,blur 80
