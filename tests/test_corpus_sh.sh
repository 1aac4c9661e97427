#!/usr/bin/env bash
# tools/corpus.sh on a manifest of its own (a local package, no registry): fetch unpacks and
# checks, a second fetch reads nothing (the source removed), a checksum mismatch fails naming the
# file, a missing model fails `check` naming it, and `table` pastes the test's table into a doc.
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
bad() { echo "FAIL: $*"; fail=1; }

mkdir -p "$T/src/package/models"
printf 'glTF-not-really' >"$T/src/package/models/a.glb"
tar -czf "$T/pkg.tgz" -C "$T/src" package
sha=$(sha256sum "$T/pkg.tgz" | cut -d' ' -f1)
cat >"$T/manifest.txt" <<EOM
package | $T/pkg.tgz | 1 | file | $sha
model | $T/pkg.tgz | package/models/a.glb | someone | by hand | MIT
EOM
export NACRE_CORPUS_MANIFEST=$T/manifest.txt NACRE_CORPUS_DIR=$T/cache

out=$(bash "$ROOT/tools/corpus.sh" fetch 2>&1) || bad "first fetch failed: $out"
[[ $out == *"unpacked"* && $out == *"all 1 models present"* ]] || bad "first fetch said: $out"
[ -f "$T/cache/pkg.tgz/package/models/a.glb" ] || bad "model not unpacked"
mv "$T/pkg.tgz" "$T/pkg.moved"
out=$(bash "$ROOT/tools/corpus.sh" fetch 2>&1) || bad "second fetch failed (it read the source?): $out"
[[ $out == *"in the cache"* ]] || bad "second fetch said: $out"
[ "$(bash "$ROOT/tools/corpus.sh" list)" = "$T/cache/pkg.tgz/package/models/a.glb" ] || bad "list"

# A mismatch: the package changed under the same name.
mv "$T/pkg.moved" "$T/pkg.tgz"
printf 'more' >>"$T/src/package/models/a.glb"
tar -czf "$T/pkg.tgz" -C "$T/src" package
rm -rf "$T/cache"
out=$(bash "$ROOT/tools/corpus.sh" fetch 2>&1) && bad "a mismatch was accepted: $out"
[[ $out == *"pkg.tgz: SHA-256"*"does not match the manifest's $sha"* ]] || bad "mismatch message: $out"
[ -e "$T/cache/pkg.tgz/package" ] && bad "a mismatching package was unpacked"

# A model the package lacks.
sha=$(sha256sum "$T/pkg.tgz" | cut -d' ' -f1)
sed -i "s/| file | .*/| file | $sha/" "$T/manifest.txt"
echo "model | $T/pkg.tgz | package/models/b.glb | someone | by hand | MIT" >>"$T/manifest.txt"
out=$(bash "$ROOT/tools/corpus.sh" fetch 2>&1) && bad "a missing model passed: $out"
[[ $out == *"missing $T/cache/pkg.tgz/package/models/b.glb"* ]] || bad "missing-model message: $out"
bash "$ROOT/tools/corpus.sh" check >/dev/null 2>&1 && bad "check passed with a model missing"

# table: between the markers of docs/corpus.md, run on a copy of the tree's docs.
mkdir -p "$T/tree/tools" "$T/tree/docs" "$T/build/test-scratch"
cp "$ROOT/tools/corpus.sh" "$T/tree/tools/"
printf 'intro\n<!-- corpus table -->\nold row\n<!-- end of corpus table -->\nafter\n' >"$T/tree/docs/corpus.md"
printf '| new | row |\n' >"$T/build/test-scratch/corpus.md"
bash "$T/tree/tools/corpus.sh" table "$T/build" >/dev/null || bad "table failed"
[ "$(cat "$T/tree/docs/corpus.md")" = "$(printf 'intro\n<!-- corpus table -->\n| new | row |\n<!-- end of corpus table -->\nafter')" ] ||
  bad "table pasted: $(cat "$T/tree/docs/corpus.md")"
bash "$ROOT/tools/corpus.sh" bogus >/dev/null 2>&1; [ $? -eq 2 ] || bad "a bad command did not exit 2"

[ $fail -eq 0 ] && echo "test_corpus_sh: ok"
exit $fail
