#!/usr/bin/env bash
# The full sweep that docs/performance.md records, as one command: tools/bench_full.sh [OUT].
# On a 2-core lavapipe machine the sample-material references of deep stacks are slow
# (docs/performance.md), so the main run caps every reference at 150 s (--ref-budget). deep32's reference at the main
# size is the one its full grid needs: when the cap skipped it (its rows have no PSNR), deep32
# gets a second run without a cap, and its 256x256 rows replace the main run's. Either way the
# result is analysed once more from the CSV alone (--from) in OUT/merged.
set -euo pipefail
cd "$(dirname "$0")/.."
NACRE=${NACRE:-build/nacre}
OUT=${1:-bench-out}
mkdir -p "$OUT/merged"
"$NACRE" bench --ref-budget 150 -o "$OUT/main"
# Columns 2, 9 and 27 are material, width and psnr_db (docs/performance.md, "The CSV").
if awk -F, '$2 == "deep32" && $9 == 256 && $27 == "nan" {found = 1} END {exit !found}' "$OUT/main/bench.csv"; then
  "$NACRE" bench --materials materials/deep32.json --sizes 256 --no-family --ref-budget 0 -o "$OUT/deep32"
  { awk -F, '!($2 == "deep32" && $9 == 256)' "$OUT/main/bench.csv"
    tail -n +2 "$OUT/deep32/bench.csv"; } > "$OUT/merged/bench.csv.tmp"
else
  cp "$OUT/main/bench.csv" "$OUT/merged/bench.csv.tmp"
fi
mv "$OUT/merged/bench.csv.tmp" "$OUT/merged/bench.csv"
cp "$OUT/main"/peak.csv "$OUT/main"/peak-before.csv "$OUT/main"/peak-after.csv "$OUT/merged/"
"$NACRE" bench --from "$OUT/merged"
