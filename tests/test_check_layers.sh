#!/usr/bin/env bash
# check_layers.sh on a scratch tree of two folders (an include down passes, one up, by name or by
# path, fails with its location), then on the source tree: no include there goes up.
set -u
SRC=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0 fail=0
ok() { if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $*" >&2; fi; }
mkdir -p "$T/engine/low" "$T/engine/high" "$T/engine/include/nacre"
printf 'engine/low\nengine/high\n' > "$T/engine/layers.txt"
echo '' > "$T/engine/low/low.h"
echo '' > "$T/engine/high/high.h"
echo '' > "$T/engine/include/nacre/api.h"
printf '#include "low.h"\n#include "nacre/api.h"\n#include <stdio.h>\n#include "generated.h"\n' > "$T/engine/high/high.c"
printf '#include "low.h"\n' > "$T/engine/low/low.c"
ok bash "$SRC/tests/check_layers.sh" "$T"
printf '#include "low.h"\n#include "high.h"\n' > "$T/engine/low/up.c"
printf '/* by path */\n#include "../high/high.h"\n' > "$T/engine/low/up2.c"
out=$(bash "$SRC/tests/check_layers.sh" "$T"); rc=$?
ok test "$rc" -eq 1
ok grep -q '^engine/low/up.c:2: includes "high.h" from engine/high, above engine/low' <<<"$out"
ok grep -q '^engine/low/up2.c:2: includes "../high/high.h" from engine/high, above engine/low' <<<"$out"
ok test "$(grep -c 'above' <<<"$out")" -eq 2
ok bash "$SRC/tests/check_layers.sh" "$SRC"
echo "check_layers: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
