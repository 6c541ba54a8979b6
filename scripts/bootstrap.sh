#!/usr/bin/env bash
# Set up a fresh Debian 12 machine and build scpack (tools, tests, Thrust-OpenMP backend, and
# the CUDA targets when nvcc is present). Safe to run again: it only installs what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

pkgs="cmake g++ make libeigen3-dev libhdf5-dev nlohmann-json3-dev catch2 libcli11-dev hdf5-tools"
missing=""
for p in $pkgs; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
if [ -n "$missing" ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $missing
fi

extra=()
if [ -d /usr/local/cuda/include/cccl ] || [ -n "${CCCL_DIR:-}" ]; then extra+=(-DSCPACK_ENABLE_THRUST_OMP=ON); fi
if command -v nvcc >/dev/null 2>&1 || [ -x /usr/local/cuda/bin/nvcc ]; then extra+=(-DSCPACK_ENABLE_CUDA=${SCPACK_CUDA:-ON}); fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSCPACK_ENABLE_TESTS=ON "${extra[@]}" "$@"
cmake --build build -j"$(nproc)"
