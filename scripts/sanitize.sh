#!/usr/bin/env bash
# Runs the test suite under AddressSanitizer + UndefinedBehaviorSanitizer (g++, -DDROPD_SANITIZE=ON)
# in a build of its own (build-asan): memory errors, leaks and undefined behaviour abort the test
# that hits them. Extra arguments go to ctest, e.g. a subset that covers every layer:
#
#   scripts/sanitize.sh                                  # every test
#   scripts/sanitize.sh -L 'dropd_(core|io|slam|eval)_tests'
#
# libtorch is off (its prebuilt library is not instrumented and trips the leak checker), and so are
# the benchmarks. Warnings are not errors here: g++ 12 reports maybe-uninitialized inside
# std::regex / std::function at -O1 with instrumentation, which the normal build does not. SANITIZE_BUILD_DIR overrides build-asan; DROPD_BUILD_LOCK=<file> holds that
# flock(1) lock during the build step only.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
BUILD_DIR="${SANITIZE_BUILD_DIR:-build-asan}"
configure=(cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo
           "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g" -DDROPD_SANITIZE=ON -DDROPD_WITH_TORCH=OFF
           -DDROPD_BUILD_BENCH=OFF -DDROPD_WERROR=OFF)
command -v ninja >/dev/null && [ ! -f "$BUILD_DIR/CMakeCache.txt" ] && configure+=(-G Ninja)
build=(cmake --build "$BUILD_DIR" --parallel "$(nproc)")
if [ -n "${DROPD_BUILD_LOCK:-}" ]; then
  flock "$DROPD_BUILD_LOCK" "${configure[@]}"
  flock "$DROPD_BUILD_LOCK" "${build[@]}"
else
  "${configure[@]}"
  "${build[@]}"
fi
export DROPD_CACHE="${DROPD_CACHE:-$PWD/$BUILD_DIR/cache}"
# Leaks in third-party libraries we do not build (scripts/lsan.supp: OpenCV, libusb/libdc1394) are not ours.
# Full malloc stacks, so that the suppressions below match frames of the third-party library.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:fast_unwind_on_malloc=0}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp:print_suppressions=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
cd "$BUILD_DIR"
ctest --output-on-failure --parallel "$(nproc)" --timeout 1800 "$@"
