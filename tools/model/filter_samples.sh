#!/bin/bash
# The fitted sample materials' error at both pixel filters (docs/physics.md, section 6.1): skin and
# heart as of commit 53dbe3c (the hand-authored files section 6.1 fitted) and as fitted, measured
# (nacre fit --evals 0: nothing is written) on the pairs of tools/model/fit_samples.sh, against the point-sampled reference with nacre at one sample per
# pixel and against the box-filtered one with nacre at --aa 16 (docs/physics.md, section 5);
# FILTERS="box" measures one of them.
#   tools/model/filter_samples.sh [BUILD_DIR] [OUT_DIR]
# Blender needed; the references are cached under OUT_DIR/cache.
set -euo pipefail
build=$(cd "${1:-build}" && pwd)
out=$(mkdir -p "${2:-build/model/filter}" && cd "${2:-build/model/filter}" && pwd)
cd "$(dirname "$0")/../.."
common=(--size 48x48 --mesh plane --samples 64 --max-samples 2048 --tolerance 0.006
        --views "0,0;40,0" --lights "20,20;-45,10" --check-views "-25,30" --check-lights "10,-40"
        --cache "$out/cache" --evals 0)
declare -A medium=([skin]=0.74/0.88/1.01,0.032/0.17/0.48 [heart]=0.15/0.21/0.38,0.015/0.077/0.19)
declare -A fitted=([skin]=skin-skin1 [heart]=heart-chicken1)
old=()
trap 'rm -f "${old[@]}"' EXIT
for name in skin heart; do # beside the current file, so its texture paths resolve
    git show "53dbe3c:materials/$name.json" >"materials/.filter-53dbe3c-$name.json"
    old+=("materials/.filter-53dbe3c-$name.json")
done
for filter in ${FILTERS:-box point}; do
    for name in skin heart; do
        start="materials/.filter-53dbe3c-$name.json"
        for file in "$start" "materials/fitted/${fitted[$name]}.json"; do
            echo "== $file, filter $filter, medium ${medium[$name]}"
            # The fitted file's physical scene is the shipped one's (the fit changes nothing that
            # defines it), so both are measured against the same references.
            "$build/nacre" fit "$file" --reference "$start" --medium "${medium[$name]}" \
                --filter "$filter" "${common[@]}"
        done
    done
done 2>&1 | tee -a "$out/filter_samples.txt"
