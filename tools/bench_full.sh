#!/usr/bin/env bash
# The full sweep that docs/performance.md records, as one command: tools/bench_full.sh [OUT].
# On a 2-core lavapipe machine the sample-material references of deep stacks take minutes each,
# so the main run caps every reference at 150 s (--ref-budget) and deep32's reference at the
# main size, the one its full grid needs, gets a run of its own without a cap. The two CSVs are
# merged (deep32's 256x256 rows from the second run) and analysed together with --from.
set -euo pipefail
cd "$(dirname "$0")/.."
NACRE=${NACRE:-build/nacre}
OUT=${1:-bench-out}
mkdir -p "$OUT/merged"
"$NACRE" bench --ref-budget 150 -o "$OUT/main"
"$NACRE" bench --materials materials/deep32.json --sizes 256 --no-family --ref-budget 0 -o "$OUT/deep32"
# Columns 2 and 9 are material and width (docs/performance.md, "The CSV").
{ awk -F, '!($2 == "deep32" && $9 == 256)' "$OUT/main/bench.csv"
  tail -n +2 "$OUT/deep32/bench.csv"; } > "$OUT/merged/bench.csv.tmp"
mv "$OUT/merged/bench.csv.tmp" "$OUT/merged/bench.csv"
cp "$OUT/main"/peak.csv "$OUT/main"/peak-before.csv "$OUT/main"/peak-after.csv "$OUT/merged/"
"$NACRE" bench --from "$OUT/merged"
