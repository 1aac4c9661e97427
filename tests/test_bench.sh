#!/usr/bin/env bash
# nacre bench end to end: the command line, then the quick sweep (the CI smoke test), whose
# outputs test_bench_csv checks.
set -u
NACRE=$1 CHECKER=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
run() { local want=$1; shift; "$@" >"$T/out" 2>"$T/err"; local got=$?
  if [ "$got" -ne "$want" ]; then echo "FAIL: $*: exit $got, wanted $want" >&2; sed 's/^/  | /' "$T/err" >&2; fail=1; fi; }
run 0 "$NACRE" bench --help
grep -q -- "--quick" "$T/out" || { echo "FAIL: help lacks --quick" >&2; fail=1; }
run 2 "$NACRE" bench --frames 5
run 2 "$NACRE" bench --sizes 0
run 2 "$NACRE" bench --shiny
run 0 "$NACRE" bench --peak --peak-size 64 -o "$T/peak"
grep -q "G fetches/s" "$T/out" || { echo "FAIL: --peak prints no rates" >&2; fail=1; }
start=$(date +%s)
run 0 "$NACRE" bench --quick -o "$T/q"
echo "quick sweep: $(( $(date +%s) - start )) s"
cat "$T/out"
"$CHECKER" "$T/q" docs/performance.md || fail=1
# The analysis again from the CSV alone: the same summary sections, no measuring.
rm -f "$T/q/summary.md"
run 0 "$NACRE" bench --from "$T/q" --no-plots
grep -q "Re-analysed from bench.csv" "$T/q/summary.md" && grep -q "Pareto" "$T/q/summary.md" ||
  { echo "FAIL: --from wrote no summary" >&2; fail=1; }
run 1 "$NACRE" bench --from "$T/nowhere"
exit $fail
