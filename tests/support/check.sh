# Sourced by the shell tests: a scratch directory $T (removed on exit), the pass/fail tally, and
# `finish NAME`, the "NAME: N passed, N failed" line the C tests end with too (its status: 0
# when none failed).
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0 fail=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }
finish() { echo "$1: $pass passed, $fail failed"; [ "$fail" -eq 0 ]; }
