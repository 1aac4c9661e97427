#!/usr/bin/env bash
# The README's two commands:
#   tools/build.sh render        set up, build, render materials/heart.json to heart.png
#   tools/build.sh test          set up, fetch the real-asset corpus (tools/corpus.sh), build, run the
#                                everyday tier (ctest -LE slow, lavapipe, validation on): every test
#                                but the slow tier
#   tools/build.sh test --full   the same, every tier (what CI runs)
# Environment: NACRE_BUILD_DIR (build), NACRE_BUILD_TYPE (RelWithDebInfo), NACRE_CMAKE_ARGS
# (extra cmake arguments, e.g. -DNACRE_WERROR=ON as CI and the dev preset have), NACRE_CTEST_ARGS
# (extra ctest arguments). The tiers: tests/tiers.cmake and docs/testing.md.
set -euo pipefail
cd "$(dirname "$0")/.."

what=${1:-render}
full=false
case "${2:-}" in
  "") ;;
  --full) full=true ;;
  *) echo "usage: tools/build.sh render | test [--full]" >&2; exit 2 ;;
esac
case "$what" in
  render | test) ;;
  *) echo "usage: tools/build.sh render | test [--full]" >&2; exit 2 ;;
esac
bash tools/setup.sh
if [ "$what" = test ]; then
  # The real-asset corpus (tests/data/corpus.txt) into its cache, best effort: without it (no
  # registry reachable) its test skips with 77.
  bash tools/corpus.sh fetch || echo "build.sh: the corpus could not be fetched (above); test_lightmap_uv_corpus will skip"
fi
BUILD=${NACRE_BUILD_DIR:-build}
# shellcheck disable=SC2086
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=${NACRE_BUILD_TYPE:-RelWithDebInfo} ${NACRE_CMAKE_ARGS:-} >/dev/null
cmake --build "$BUILD" -j"$(nproc)"

case "$what" in
  render)
    "$BUILD"/nacre render materials/heart.json -o heart.png --size 768x768
    ;;
  test)
    # Tests run on lavapipe (tests/CMakeLists.txt sets VK_DRIVER_FILES for each test).
    tier=(-LE slow)
    if $full; then tier=(); fi
    # shellcheck disable=SC2086
    ctest --test-dir "$BUILD" --output-on-failure -j"$(nproc)" --timeout 900 "${tier[@]}" ${NACRE_CTEST_ARGS:-}
    if ! $full; then
      echo "build.sh: the everyday tier ran; the slow tier (ctest --test-dir $BUILD -L slow) and all of it"
      echo "build.sh: (tools/build.sh test --full) are what CI runs as well"
    fi
    ;;
esac
