#!/usr/bin/env bash
# README command 2: install what is missing, build, and run every test.
# Tests that need the pretrained models or the real TUM clip read DROPD_MODELS / DROPD_DATA; they
# skip with a message when those are unset, and fail when CI=true.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
./scripts/build.sh
# Keep the place-recognition vocabulary that tests build out of the user's ~/.cache.
export DROPD_CACHE="${DROPD_CACHE:-$PWD/build/cache}"
cd build
ctest --output-on-failure --parallel "$(nproc)" --timeout 900 "$@"
