#!/usr/bin/env bash
# nacre bench end to end: the command line, then the quick sweep (the CI smoke test), whose
# outputs test_bench_csv checks.
set -u
NACRE=$1 CHECKER=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
. "$(dirname "$0")/bench_run.sh"
run 0 "$NACRE" bench --help
grep -q -- "--quick" "$T/out" || { echo "FAIL: help lacks --quick" >&2; fail=1; }
run 2 "$NACRE" bench --frames 5
run 2 "$NACRE" bench --sizes 0
run 2 "$NACRE" bench --shiny
run 0 "$NACRE" bench --peak --peak-size 64 -o "$T/peak"
grep -q "G fetches/s" "$T/out" || { echo "FAIL: --peak prints no rates" >&2; fail=1; }
# The plain 2D row comes first, the engine's array spiral second.
[ "$(grep -o "plain-2d\|array-spiral" "$T/out" | uniq | tr '\n' ' ')" = "plain-2d array-spiral " ] ||
  { echo "FAIL: --peak rows are not plain-2d then array-spiral" >&2; fail=1; }
start=$(date +%s)
run 0 "$NACRE" bench --quick -o "$T/q"
echo "quick sweep: $(( $(date +%s) - start )) s"
cat "$T/out"
"$CHECKER" "$T/q" docs/performance.md || fail=1
# Every plot names a data block that exists and has points (gnuplot merges the blank lines
# around an empty block, which would shift every later index onto the wrong series).
for gp in "$T/q"/perf_*.gp; do
  dat="${gp%.gp}.dat"
  blocks=$(awk '/^#/ {next} NF {if (!open) n++; open = 1; blank = 0; next} {if (++blank >= 2) open = 0} END {print n + 0}' "$dat")
  for i in $(grep -o "index [0-9]*" "$gp" | awk '{print $2}' | sort -u); do
    [ "$i" -lt "$blocks" ] || { echo "FAIL: $(basename "$gp") plots index $i of $blocks blocks" >&2; fail=1; }
  done
done
# The analysis again from the CSV alone: the same summary sections, no measuring.
rm -f "$T/q/summary.md"
run 0 "$NACRE" bench --from "$T/q" --no-plots
grep -q "Re-analysed from bench.csv" "$T/q/summary.md" && grep -q "Pareto" "$T/q/summary.md" ||
  { echo "FAIL: --from wrote no summary" >&2; fail=1; }
run 1 "$NACRE" bench --from "$T/nowhere"
# The run before issue 12 (docs/bench/before-12): its peak.csv predates the plain pattern, and
# must be read as the spiral's rows alone.
if [ -f docs/bench/before-12/bench.csv ]; then
  mkdir -p "$T/before" && cp docs/bench/before-12/*.csv "$T/before/"
  run 0 "$NACRE" bench --from "$T/before" --no-plots
  grep -q "| array-spiral | compute |" "$T/before/summary.md" && ! grep -q "| plain-2d |" "$T/before/summary.md" ||
    { echo "FAIL: docs/bench/before-12/peak.csv (no pattern column) is not read as the array spiral's" >&2; fail=1; }
fi
# The committed full run (docs/bench, quoted by docs/performance.md) re-analysed by this build:
# its recommendation and its target lines must still be the ones the page quotes.
if [ -f docs/bench/bench.csv ]; then
  mkdir -p "$T/docs" && cp docs/bench/*.csv "$T/docs/"
  run 0 "$NACRE" bench --from "$T/docs" --no-plots
  want=$(grep "^### Recommended default" docs/bench/summary.md)
  got=$(grep "^### Recommended default" "$T/docs/summary.md")
  [ -n "$want" ] && [ "$want" = "$got" ] || { echo "FAIL: docs/bench re-analysed: \"$got\", docs say \"$want\"" >&2; fail=1; }
  # "lightmap, 12 taps, lm 512" in the summary is "light-map mode, 12 taps, 512 light maps" on the
  # page; a trailing ", pyramid" is "base maps from pyramids".
  phrase=$(echo "${want#*: }" | sed -n 's/^lightmap, \([0-9]*\) taps, lm \([0-9]*\)\(, pyramid\)\{0,1\}$/light-map mode, \1 taps, \2 light maps\3/p' |
    sed 's/, pyramid$/, base maps from pyramids/')
  [ -n "$phrase" ] || phrase=${want#*: } # the other modes are quoted as the summary names them
  grep -qF "$phrase" docs/performance.md ||
    { echo "FAIL: docs/performance.md does not quote the recommendation of docs/bench/summary.md ($want)" >&2; fail=1; }
  for target in "built-in default" "target >= 10x" "target >= 50% at 512x512" "target <= 1.5x" "target <= 2x"; do
    a=$(grep -F "$target" docs/bench/summary.md) b=$(grep -F "$target" "$T/docs/summary.md")
    [ -n "$a" ] && [ "$a" = "$b" ] ||
      { echo "FAIL: docs/bench re-analysed gives other \"$target\" lines than docs/bench/summary.md" >&2; fail=1; }
  done
fi
exit $fail
