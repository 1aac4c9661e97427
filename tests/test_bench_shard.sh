#!/usr/bin/env bash
# nacre bench --shard K/N and the merge (--from DIR1 DIR2 ... -o OUT), without a scheduler:
# the usage errors, the split, three shards run as separate processes merged into what one
# process measures (every column but the timing ones: bench_csv_same), and the merge's checks.
set -u
NACRE=$1 SAME=$2
. "$(dirname "$0")/bench_tiny.sh"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
. "$(dirname "$0")/bench_run.sh"
for bad in 0/3 4/3 1/0 two 1/2x -1/2; do run 2 "$NACRE" bench --shard "$bad"; done
says "1 <= K <= N"
run 2 "$NACRE" bench --shard 1/2 --peak
run 2 "$NACRE" bench --shard 1/2 --from "$T"
run 2 "$NACRE" bench --from -o "$T/x"
# The split: shard 2/3 lists every third point from the second, numbered as in the plan.
run 0 "$NACRE" bench "${TINY[@]}" --list && mv "$T/out" "$T/all"
[ "$(wc -l <"$T/all")" -eq 11 ] || { echo "FAIL: the tiny plan has $(wc -l <"$T/all") points, not 11" >&2; fail=1; }
run 0 "$NACRE" bench "${TINY[@]}" --shard 2/3 --list
awk 'NR % 3 == 2' "$T/all" | diff - "$T/out" >&2 || { echo "FAIL: shard 2/3 is not points 2, 5, 8, 11" >&2; fail=1; }
run 1 "$NACRE" bench "${TINY[@]}" --shard 12/12 -o "$T/twelve"
says "at most 11 shards"

start=$(date +%s)
run 0 "$NACRE" bench "${TINY[@]}" -o "$T/single"
echo "one process: $(( $(date +%s) - start )) s"
start=$(date +%s)
pids=()
for k in 1 2 3; do "$NACRE" bench "${TINY[@]}" --shard $k/3 -o "$T/s$k" >"$T/s$k.log" 2>&1 & pids+=($!); done
for k in 1 2 3; do wait "${pids[$((k - 1))]}" || { echo "FAIL: shard $k/3 failed" >&2; sed 's/^/  | /' "$T/s$k.log" >&2; fail=1; }; done
echo "three shards at once: $(( $(date +%s) - start )) s"
grep -q "shard 2/3" "$T/s2/summary.md" || { echo "FAIL: the shard's summary does not say it is one" >&2; fail=1; }
grep -q "Pareto" "$T/s2/summary.md" && { echo "FAIL: a shard's summary has the fronts" >&2; fail=1; }
# Given in any order.
run 0 "$NACRE" bench --from "$T/s3" "$T/s1" "$T/s2" -o "$T/merged"
"$SAME" "$T/single/bench.csv" "$T/merged/bench.csv" || fail=1
grep -q "merged from 3 shards" "$T/merged/summary.md" && grep -q "Pareto" "$T/merged/summary.md" ||
  { echo "FAIL: the merge wrote no summary" >&2; fail=1; }
# The checker sees a changed value (the first row's rmse).
awk -F, -v OFS=, 'NR == 2 { $26 = $26 * 2 } 1' "$T/merged/bench.csv" >"$T/changed.csv"
"$SAME" "$T/single/bench.csv" "$T/changed.csv" >/dev/null && { echo "FAIL: bench_csv_same missed a changed rmse" >&2; fail=1; }

# What the merge refuses.
run 1 "$NACRE" bench --from "$T/s1" "$T/s2" -o "$T/m2"; says "shard 3/3 is missing"
run 1 "$NACRE" bench --from "$T/s1" "$T/s2" "$T/s2" -o "$T/m2"; says "shard 2/3 is given twice"
run 1 "$NACRE" bench --from "$T/s1" "$T/single" -o "$T/m2"; says "not the output of nacre bench --shard"
run 1 "$NACRE" bench --from "$T/s1" "$T/s2" "$T/s3" -o "$T/s1"; says "is one of the shards"
cp -r "$T/s3" "$T/other"
sed -i 's/^plan .*/plan 0123456789abcdef/' "$T/other/shard.txt"
run 1 "$NACRE" bench --from "$T/s1" "$T/s2" "$T/other" -o "$T/m2"; says "different plans"
sed -i 's/frames=10/frames=20/' "$T/other/shard.txt"
run 1 "$NACRE" bench --from "$T/s1" "$T/s2" "$T/other" -o "$T/m2"; says "different sweeps"
cp "$T/s3/shard.txt" "$T/other/" && sed -i '$d' "$T/other/bench.csv"
run 1 "$NACRE" bench --from "$T/s1" "$T/s2" "$T/other" -o "$T/m2"; says "has 2 points; shard 3/3 of a 11-point plan has 3"
exit $fail
