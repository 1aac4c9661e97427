#!/usr/bin/env bash
# `cmake --install` into a scratch prefix, then a consumer builds against it with pkg-config
# alone and runs.
set -u
BIN=$1 CC=${2:-cc} EXTRA=${3:-}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0 fail=0
check() { if "$@" >"$T/log" 2>&1; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $*" >&2; sed 's/^/  | /' "$T/log" >&2; fi; }
check cmake --install "$BIN" --prefix "$T/prefix"
pc=$(find "$T/prefix" -name nacre.pc | head -1)
check test -n "$pc"
check test -f "$T/prefix/include/nacre/nacre.h"
cat > "$T/use.c" <<'C'
#include <nacre/nacre.h>
#include <stdio.h>
#include <string.h>
int main(void)
{
    const char *text = "{\"nacre\": 1, \"layers\": [{}, {\"depth\": 2}]}";
    nacre_error e = {0};
    nacre_material *m = NULL;
    if (nacre_material_parse(text, strlen(text), "inline", ".", &m, &e) != NACRE_OK) { puts(e.message); return 1; }
    int n = m->layer_count;
    nacre_material_destroy(m);
    return n == 2 ? 0 : 1;
}
C
export PKG_CONFIG_PATH=$(dirname "$pc")
check sh -c "$CC -std=c11 $EXTRA '$T/use.c' -o '$T/use' \$(pkg-config --cflags --libs --static nacre)"
check "$T/use"
echo "install: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
