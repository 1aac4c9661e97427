#!/usr/bin/env bash
# The converged references the GPU tests compare against, kept in tests/data/ref (keyed by a hash
# of their inputs and of the reference's code: tests/support/ref_store.h).
#   tools/refdata.sh write [BUILD]   compute every reference the suites use, store it, and remove
#                                    the stored ones no suite uses any more
#   tools/refdata.sh check [BUILD]   compute every reference and fail where the stored one differs
#                                    (or is missing): the data is what the code computes
# BUILD defaults to build/ (configured and built by tools/build.sh). Takes about 10 minutes on
# two cores; run `write` after changing the reference's code or the inputs of a compared case.
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-}
BUILD=${2:-build}
case "$what" in write | check) ;; *) echo "usage: tools/refdata.sh write|check [BUILD]" >&2; exit 2 ;; esac
cmake --build "$BUILD" --target test_ref_gpu test_prop_cost test_map_pyramid -j"$(nproc)" >/dev/null
used=$(mktemp)
trap 'rm -f "$used"' EXIT
export VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json NACRE_VALIDATE=0
export NACRE_SOURCE_DIR=$PWD NACRE_BINARY_DIR=$PWD/$BUILD NACRE_REF_DATA=$what NACRE_REF_DATA_USED=$used
status=0
for t in test_ref_gpu test_prop_cost test_map_pyramid; do
  echo "refdata: $what: $t"
  "$BUILD/tests/$t" >"$BUILD/refdata-$t.log" 2>&1 || { status=1; echo "refdata: $t failed (see $BUILD/refdata-$t.log):"; grep -E "FAIL|reference" "$BUILD/refdata-$t.log" | tail -20; }
done
# The sanitizer build runs test_map_pyramid --quick: its references are among the full run's.
n=$(sort -u "$used" | wc -l)
if [ "$what" = write ] && [ "$status" -eq 0 ]; then
  removed=0
  for f in tests/data/ref/*.exr; do
    [ -e "$f" ] || continue
    grep -qx "$(basename "$f" .exr)" "$used" || { rm -f "$f"; removed=$((removed + 1)); }
  done
  echo "refdata: $n references stored in tests/data/ref ($removed no longer used, removed); commit them"
elif [ "$what" = check ] && [ "$status" -eq 0 ]; then
  echo "refdata: all $n stored references match what the code computes"
fi
exit "$status"
