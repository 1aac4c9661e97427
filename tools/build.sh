#!/usr/bin/env bash
# The README's two commands:
#   tools/build.sh render   set up, build, render materials/heart.json to heart.png
#   tools/build.sh test     set up, build, run every test (ctest, lavapipe, validation on)
set -euo pipefail
cd "$(dirname "$0")/.."

what=${1:-render}
bash tools/setup.sh
BUILD=${NACRE_BUILD_DIR:-build}
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=${NACRE_BUILD_TYPE:-RelWithDebInfo} ${NACRE_CMAKE_ARGS:-} >/dev/null
cmake --build "$BUILD" -j"$(nproc)"

case "$what" in
  render)
    "$BUILD"/nacre render materials/heart.json -o heart.png --size 768x768
    ;;
  test)
    # Tests run on lavapipe (tests/CMakeLists.txt sets VK_DRIVER_FILES for each test).
    # NACRE_CTEST_ARGS: extra ctest arguments (the sanitizer stage of .ci/run uses it).
    # shellcheck disable=SC2086
    ctest --test-dir "$BUILD" --output-on-failure -j"$(nproc)" --timeout 900 ${NACRE_CTEST_ARGS:-}
    ;;
  *)
    echo "usage: tools/build.sh render|test" >&2
    exit 2
    ;;
esac
