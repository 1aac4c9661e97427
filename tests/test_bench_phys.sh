#!/usr/bin/env bash
# nacre bench --phys: the error against the physical reference (tools/phys, Blender's Cycles)
# beside the error against nacre ref. What runs without Blender: the refusal of a material too
# deep for a curved mesh's curvature and a missing Blender, both before anything is measured, and the options. Then, with Blender
# (else exit 77): a tiny sweep on the plane of an opaque Lambertian layer, where nacre's model
# and the physics agree (tests/test_phys.c's known answer), so the model error is small; the new
# columns are finite; shards with --phys merge into what one process measures.
set -u
NACRE=$1 SAME=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
. "$(dirname "$0")/bench_run.sh"
measured_nothing() { ! grep -q "measuring the peak" "$T/err" && [ ! -e "$1/bench.csv" ] ||
  { echo "FAIL: $1: measured before refusing" >&2; fail=1; }; }
cat >"$T/lambert.json" <<'JSON'
{ "nacre": 1, "name": "lambert", "ambient": 0, "specular": 0,
  "layers": [ { "base": [0.8, 0.6, 0.3] } ] }
JSON
TINY=(--quick --no-family --materials "$T/lambert.json" --sizes 24 --peak-size 16 --no-plots)

# The options.
run 2 "$NACRE" bench "${TINY[@]}" --phys-tolerance 0.01
says "go with --phys"
run 2 "$NACRE" bench "${TINY[@]}" --phys --no-grid
run 2 "$NACRE" bench "${TINY[@]}" --phys --phys-medium 1
run 2 "$NACRE" bench "${TINY[@]}" --phys --phys-max-samples 0
"$NACRE" bench --help | grep -q -- "--phys-medium" || { echo "FAIL: --help lacks --phys-medium" >&2; fail=1; }
# A material deeper than half the sphere's radius (its sheets would fold), before anything runs
# (and before Blender is looked for).
cat >"$T/deep.json" <<'JSON'
{ "nacre": 1, "name": "deep", "units": "mm", "layers": [ { "base": [1, 1, 1], "opacity": 0.5 },
  { "base": [1, 1, 1], "depth": 60 } ] }
JSON
run 1 "$NACRE" bench --quick --no-family --materials "$T/deep.json" --sizes 24 --peak-size 16 --no-plots --phys \
  --mesh sphere --blender /nonexistent -o "$T/curved"
says "smallest radius of curvature, 100 mm"
says "the physical scene stops at 50 mm here"
measured_nothing "$T/curved"
# No Blender: a clear error, before measuring.
run 1 "$NACRE" bench "${TINY[@]}" --phys --mesh plane --blender "$T/nonexistent" -o "$T/noblender"
says "Blender"
measured_nothing "$T/noblender"
run 1 env -u NACRE_BLENDER PATH=/nonexistent "$NACRE" bench "${TINY[@]}" --phys --mesh plane -o "$T/nopath"
says "Blender not found"
measured_nothing "$T/nopath"

# The committed --phys run (docs/bench/phys-quick) re-analysed by this build: its model and
# discretization errors are the table docs/performance.md quotes.
mkdir -p "$T/docs" && cp docs/bench/phys-quick/*.csv "$T/docs/"
run 0 "$NACRE" bench --from "$T/docs" --no-plots
rows=$(sed -n 's/^- \([a-z0-9]*\): model error \([0-9.]*\) RMSE (\([0-9.]*\) dB); own setting \([0-9.]*\) against ref, \([0-9.]*\) against physics; highest \([0-9.]*\) against ref, \([0-9.]*\) against physics\.$/| \1 | \2 (\3 dB) | \4 | \5 | \6 | \7 |/p' "$T/docs/summary.md")
[ "$(echo "$rows" | grep -c .)" -eq 5 ] || { echo "FAIL: docs/bench/phys-quick re-analysed: $(echo "$rows" | grep -c .) model-error lines, not 5" >&2; fail=1; }
while read -r row; do
  [ -z "$row" ] || grep -qF -- "$row" docs/performance.md || { echo "FAIL: docs/performance.md lacks \"$row\"" >&2; fail=1; }
done <<<"$rows"

if [ -z "${NACRE_BLENDER:-}" ] && ! command -v blender >/dev/null 2>&1; then
  echo "no Blender: the sweeps with --phys are skipped"
  [ "$fail" -eq 0 ] && exit 77
  exit 1
fi

PHYS=(--phys --mesh plane --phys-max-samples 64)
start=$(date +%s)
run 0 "$NACRE" bench "${TINY[@]}" "${PHYS[@]}" -o "$T/single"
echo "one process: $(( $(date +%s) - start )) s"
says "physical reference lambert 24x24"
# Every row: phys_rmse finite and >= 0, PSNR finite; the model error (nacre ref against the
# physics) under 0.01 for the opaque Lambertian layer, the same on every row.
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  { pr = $c["phys_rmse"]; pp = $c["phys_psnr_db"]; mr = $c["model_rmse"]
    if (pr == "nan" || pr + 0 < 0 || pp == "nan" || mr == "nan" || mr + 0 < 0 || mr + 0 >= 0.01) {
      print "row " NR - 1 ": phys_rmse " pr ", phys_psnr_db " pp ", model_rmse " mr; bad = 1 }
    if (NR == 2) m = mr; else if (mr != m) { print "row " NR - 1 ": model_rmse " mr " differs from " m; bad = 1 }
    rows++ }
  END { if (rows < 5) { print rows " rows"; bad = 1 } exit bad }' "$T/single/bench.csv" >&2 ||
  { echo "FAIL: the phys columns of bench.csv" >&2; fail=1; }
grep -q "^### Model error and discretization error at 24x24" "$T/single/summary.md" &&
  grep -q "^- lambert: model error 0\.00[0-9]* RMSE (.* dB); own setting .* against ref, .* against physics" \
    "$T/single/summary.md" || { echo "FAIL: the summary lacks the model error:" >&2; sed 's/^/  | /' "$T/single/summary.md" >&2; fail=1; }
grep -q "^## Physical references" "$T/single/summary.md" || { echo "FAIL: the summary lacks the references" >&2; fail=1; }
# Again: the physical reference comes from DIR/phys (Blender not run). The nacre ref from ref/
# (half-float EXR) moves the other errors in the fourth digit: the shards compare with the first.
cp "$T/single/bench.csv" "$T/first.csv"
run 0 "$NACRE" bench "${TINY[@]}" "${PHYS[@]}" -o "$T/single" --blender /bin/true
says "physical reference lambert 24x24: cached"

# Shards: each renders the reference it needs; the merge keeps the columns.
pids=()
for k in 1 2; do "$NACRE" bench "${TINY[@]}" "${PHYS[@]}" --shard $k/2 -o "$T/s$k" >"$T/s$k.log" 2>&1 & pids+=($!); done
for k in 1 2; do wait "${pids[$((k - 1))]}" || { echo "FAIL: shard $k/2 failed" >&2; sed 's/^/  | /' "$T/s$k.log" >&2; fail=1; }; done
grep -q "phys=1 .*phys-max-samples=64" "$T/s1/shard.txt" || { echo "FAIL: shard.txt lacks the phys options" >&2; fail=1; }
run 0 "$NACRE" bench --from "$T/s2" "$T/s1" -o "$T/merged"
"$SAME" "$T/first.csv" "$T/merged/bench.csv" || fail=1
grep -q "^- lambert: model error" "$T/merged/summary.md" || { echo "FAIL: the merged summary lacks the model error" >&2; fail=1; }
# Shards of another phys setting do not merge.
cp -r "$T/s2" "$T/other" && sed -i 's/phys-max-samples=64/phys-max-samples=128/' "$T/other/shard.txt"
run 1 "$NACRE" bench --from "$T/s1" "$T/other" -o "$T/m2"
says "different sweeps"
exit $fail
