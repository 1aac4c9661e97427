#!/usr/bin/env bash
# ctest runs test_ref_gpu split by material and mode (tests/ref.cmake, -p prefixes): every case
# the suite lists must fall under exactly one of those splits, so a new case or material is never
# silently left out of the run.
# usage: test_ref_split.sh TEST_REF_GPU STEM...
set -u
BIN=$1; shift
. "$(dirname "$0")/support/check.sh"
"$BIN" -l >"$T/list" 2>"$T/list.err"; rc=$?
[ "$rc" -eq 0 ] && ok || bad "-l: exit $rc"
[ "$(wc -l <"$T/list")" -ge 10 ] && ok || bad "-l listed $(wc -l <"$T/list") cases"
while read -r name; do
  hits=0
  for stem in "$@"; do
    for mode in lightmap normal-taps blurred-normal; do
      case "$name" in "$stem/$mode"*|"$stem+interreflection/$mode"*) hits=$((hits + 1)) ;; esac
    done
  done
  [ "$hits" -eq 1 ] && ok || bad "case \"$name\" is in $hits of the ctest splits"
done <"$T/list"
finish ref_split
