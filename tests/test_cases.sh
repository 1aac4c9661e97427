#!/usr/bin/env bash
# Named test cases (tests/support/testlib.c) on one test binary: -l lists unique names and
# nothing else, -t NAME runs that case alone (every check runs in exactly one case: the cases'
# counts add up to the whole run's), -p PREFIX runs the cases under the prefixes given, and an
# unknown name or prefix fails with exit 2 and says so.
# usage: test_cases.sh TEST_BINARY
set -u
BIN=$1
. "$(dirname "$0")/support/check.sh"
counts() { sed -n 's/^.*: \([0-9]*\) passed, \([0-9]*\) failed$/\1 \2/p' "$1" | tail -1; }

"$BIN" >"$T/all" 2>"$T/all.err"; rc=$?
[ "$rc" -eq 0 ] && ok || bad "whole run: exit $rc"
read -r all_p all_f <<<"$(counts "$T/all")"
[ -n "${all_p:-}" ] && [ "$all_f" -eq 0 ] && ok || bad "whole run: no \"N passed, 0 failed\" line"

"$BIN" -l >"$T/list" 2>"$T/list.err"; rc=$?
[ "$rc" -eq 0 ] && ok || bad "-l: exit $rc"
n=$(wc -l <"$T/list")
[ "$n" -ge 2 ] && ok || bad "-l: $n names"
[ "$(sort -u "$T/list" | wc -l)" -eq "$n" ] && ok || bad "-l: a name listed twice"
grep -q ' passed, ' "$T/list" && bad "-l: ran the cases" || ok

sum=0
while read -r name; do
  "$BIN" -t "$name" >"$T/one" 2>"$T/one.err"; rc=$?
  [ "$rc" -eq 0 ] && ok || bad "-t $name: exit $rc"
  read -r p f <<<"$(counts "$T/one")"
  if [ -n "${p:-}" ] && [ "$p" -gt 0 ] && [ "$p" -lt "$all_p" ]; then ok; else bad "-t $name: ${p:-no} checks of $all_p"; fi
  sum=$((sum + ${p:-0}))
done <"$T/list"
[ "$sum" -eq "$all_p" ] && ok || bad "the cases ran $sum checks, the whole run $all_p"

# -p: the cases under two prefixes (the first letters of two names) add up to exactly their checks;
# a prefix no case has fails with exit 2.
first=$(head -1 "$T/list"); last=$(tail -1 "$T/list")
"$BIN" -p "$first" -p "$last" >"$T/pre" 2>"$T/pre.err"; rc=$?
[ "$rc" -eq 0 ] && ok || bad "-p: exit $rc"
want=0
for name in "$first" "$last"; do
  "$BIN" -t "$name" >"$T/one" 2>/dev/null; read -r p f <<<"$(counts "$T/one")"; want=$((want + ${p:-0}))
done
read -r p f <<<"$(counts "$T/pre")"
[ "${p:-0}" -eq "$want" ] && ok || bad "-p $first -p $last: ${p:-no} checks, wanted $want"
"$BIN" -p no-such-prefix >/dev/null 2>"$T/pre.err"; rc=$?
[ "$rc" -eq 2 ] && ok || bad "-p no-such-prefix: exit $rc, wanted 2"

"$BIN" -t no-such-case >"$T/unk" 2>"$T/unk.err"; rc=$?
[ "$rc" -eq 2 ] && ok || bad "-t no-such-case: exit $rc, wanted 2"
grep -q 'no-such-case' "$T/unk.err" && ok || bad "-t no-such-case: the message does not name it"
"$BIN" -t >/dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] && ok || bad "-t without a name: exit $rc, wanted 2"

finish cases
