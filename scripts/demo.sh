#!/usr/bin/env bash
# README command 1: install what is missing, build, and run the demo on the embedded default.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
./scripts/build.sh
exec ./build/bin/dropd demo "$@"
