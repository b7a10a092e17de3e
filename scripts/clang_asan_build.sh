#!/usr/bin/env bash
# Configures and builds the one instrumented build that scripts/sanitize.sh and scripts/fuzz.sh
# share (build-fuzz): clang-14, -DDROPD_FUZZ=ON, i.e. ASan + UBSan (UB not recoverable) and
# libFuzzer coverage (fuzzer-no-link) in every DropD library, -O1 with line tables, asserts on.
# Tests and fuzz targets come from the same objects, so CI compiles the project once for both.
# libtorch (its prebuilt library is not instrumented), benchmarks and the Python module (an
# instrumented extension cannot load into an uninstrumented interpreter) are off. Warnings are
# not errors: clang warns about things g++ (the compiler -Werror is tuned for) does not.
#
#   scripts/clang_asan_build.sh [TARGET...]     (no target: everything, tests and fuzzers)
#
# FUZZ_BUILD_DIR overrides build-fuzz. DROPD_BUILD_LOCK=<file> holds that flock(1) lock while
# configuring and building (so a shared machine never runs two builds at once).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${FUZZ_BUILD_DIR:-build-fuzz}"
configure=(cmake -S . -B "$BUILD_DIR" -DCMAKE_CXX_COMPILER=clang++-14
           -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only"
           -DDROPD_FUZZ=ON -DDROPD_BUILD_FUZZ_REPLAY=ON -DDROPD_BUILD_TESTS=ON
           -DDROPD_BUILD_BENCH=OFF -DDROPD_WITH_TORCH=OFF -DDROPD_BUILD_PYTHON=OFF
           -DDROPD_WERROR=OFF)
if command -v ninja >/dev/null && [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  configure+=(-G Ninja)
fi
build=(cmake --build "$BUILD_DIR" --parallel "$(nproc)")
for target in "$@"; do build+=(--target "$target"); done
lock=()
if [ -n "${DROPD_BUILD_LOCK:-}" ]; then lock=(flock "$DROPD_BUILD_LOCK"); fi
mkdir -p "$BUILD_DIR"
if ! "${lock[@]}" "${configure[@]}" >"$BUILD_DIR/configure.log" 2>&1; then
  cat "$BUILD_DIR/configure.log" >&2
  exit 1
fi
"${lock[@]}" "${build[@]}"
