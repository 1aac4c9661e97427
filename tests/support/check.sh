# Sourced by the shell tests: a scratch directory $T (removed on exit), the pass/fail tally, and
# `finish NAME`, the "NAME: N passed, N failed" line the C tests end with too (its status: 0
# when none failed), and the two checks the CLI tests use: `expect CODE WHAT -- command...`
# (stdout and stderr kept in $T/out and $T/err) and `has FILE PATTERN WHAT`.
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0 fail=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }
finish() { echo "$1: $pass passed, $fail failed"; [ "$fail" -eq 0 ]; }
expect() {
  local want=$1 what=$2; shift 3
  "$@" >"$T/out" 2>"$T/err"; local got=$?
  if [ "$got" -eq "$want" ]; then ok; else bad "$what: exit $got, wanted $want"; sed 's/^/  | /' "$T/err" >&2; fi
}
has() { if grep -q -- "$2" "$1"; then ok; else bad "$3: '$2' not in $(basename "$1")"; sed 's/^/  | /' "$1" >&2; fi; }
