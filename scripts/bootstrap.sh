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

# Python tools (campaigns/, tools/sc_analyze/plot/): a venv at .venv with requirements.txt.
# Skip with SCPACK_NO_VENV=1. Debian's python3 needs python3-venv for `python3 -m venv`.
# Not fatal: the C++ library, tools and tests do not need it (the campaign test then skips).
if [ -z "${SCPACK_NO_VENV:-}" ]; then
  (
    set -e
    if [ ! -x .venv/bin/python ]; then
      if ! python3 -c 'import ensurepip, venv' >/dev/null 2>&1; then
        SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
        $SUDO apt-get update -qq
        DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq python3-venv
      fi
      python3 -m venv .venv
    fi
    [ -f .venv/.gitignore ] || echo '*' > .venv/.gitignore   # keep the venv out of git
    if ! .venv/bin/python -c 'import signac, flow, matplotlib, h5py, numpy' >/dev/null 2>&1; then
      .venv/bin/python -m pip install -q --disable-pip-version-check -r requirements.txt
    fi
  ) || echo "bootstrap.sh: warning: the Python venv (.venv, requirements.txt) could not be set up; campaigns and figures need it"
fi
