#!/usr/bin/env bash
# Installs the Debian 12 packages DropD needs to build, test and run. Idempotent: packages already
# present are skipped, and apt is only touched when something is missing. Runs as root, or through
# sudo when started as a normal user. No prompts.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libopencv-dev libopencv-contrib-dev opencv-doc
  libeigen3-dev libceres-dev libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-14 libclang-rt-14-dev
  libtorch-dev libopenblas0-pthread
  python3 python3-torch python3-onnx python3-numpy
  python3-dev pybind11-dev python3-pytest
  chromium libcpp-httplib-dev libjs-three
  slurm-wlm munge  # `dropd batch --scheduler slurm`: its test starts a one-node cluster
)

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install_deps: run as root or install sudo" >&2; exit 1; }
  SUDO="sudo"
fi
echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
