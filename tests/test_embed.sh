#!/usr/bin/env bash
# The example application (tools/example/embed.c) headless on lavapipe, with validation and
# synchronization validation on in its own instance: FRAMES frames at 128x128 with 3 frames in
# flight, again with 1, and with only the cube or only nacre's object drawn; every run exits 0
# (the example exits 1 on any validation error its messenger counts), and test_embed_image
# checks the frames (nacre's object drawn beside the cube, depth-tested against it, the runs
# equal whatever the frames in flight). Then its usage errors.
#   test_embed.sh NACRE_EMBED TEST_EMBED_IMAGE FRAMES
set -u
EMBED=$1 CHECK=$2 FRAMES=$3
. "$(dirname "$0")/support/check.sh"

run() {
  local name=$1; shift
  "$EMBED" --headless --validate --size 128 --frames "$FRAMES" --out "$T/$name.png" "$@" >"$T/$name.log" 2>&1
  local rc=$?
  if [ "$rc" -eq 0 ] && ! grep -q "validation error" "$T/$name.log"; then ok; else
    bad "nacre-embed $* (exit $rc)"; sed 's/^/  | /' "$T/$name.log" | grep -v "Performance Warning" | tail -40 >&2
  fi
}
run both3 --frames-in-flight 3
run both1 --frames-in-flight 1
run nacre --frames-in-flight 3 --only nacre
run app --frames-in-flight 2 --only app
if "$CHECK" "$T/both3.png" "$T/nacre.png" "$T/app.png" "$T/both1.png" >"$T/check" 2>&1; then ok; else
  bad "the frames"; sed 's/^/  | /' "$T/check" >&2
fi
cat "$T/check"
[ -n "${NACRE_EMBED_KEEP:-}" ] && cp "$T"/*.png "$NACRE_EMBED_KEEP"/

usage() {
  "$EMBED" "$@" >"$T/u.out" 2>"$T/u.err"
  local rc=$?
  if [ "$rc" -eq 2 ] && grep -q "usage:" "$T/u.err"; then ok; else bad "nacre-embed $*: exit $rc, wanted 2 with usage"; fi
}
usage --frames-in-flight 9 --headless --frames 1 --out "$T/x.png"
usage --headless --frames 1
usage --size 4 --headless --frames 1 --out "$T/x.png"
usage --bogus
finish test_embed
