# The bench tests' checks (sourced, after T and fail are set): run WANT CMD... runs CMD with its
# stdout in $T/out and stderr in $T/err and checks its exit status; says TEXT checks that $T/err
# holds TEXT. Each failure prints what it saw and sets fail=1.
run() { local want=$1; shift; "$@" >"$T/out" 2>"$T/err"; local got=$?
  if [ "$got" -ne "$want" ]; then echo "FAIL: $*: exit $got, wanted $want" >&2; sed 's/^/  | /' "$T/err" >&2; fail=1; fi; }
says() { grep -q -- "$1" "$T/err" || { echo "FAIL: the error does not say \"$1\":" >&2; sed 's/^/  | /' "$T/err" >&2; fail=1; }; }
