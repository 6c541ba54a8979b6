#!/usr/bin/env bash
# The Python package (python/scpack) end to end on a tiny packing that the built sc_jam jams:
# load vs h5py, GSD read back by gsd and by OVITO, the PNG, bad input, sc_analyze's JSON.
#
#   tests/tools/python_package.sh SC_JAM WORKDIR [SC_ANALYZE]
#
# Python: <repo>/.venv/bin/python (scripts/bootstrap.sh makes it, with the package installed);
# without it, without scpack, gsd, ovito, h5py, numpy, matplotlib in it, or without a Vulkan
# loader (OVITO needs one to render), the test is skipped with exit 77.
set -euo pipefail
if [ $# -lt 2 ]; then echo "usage: $0 SC_JAM WORKDIR [SC_ANALYZE]" >&2; exit 2; fi
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
. "$repo/tests/tools/venv_python.sh"
require_venv python_package scpack gsd.hoomd ovito h5py numpy matplotlib
if ! "$py" -c 'import ctypes; ctypes.CDLL("libvulkan.so.1")' 2>/dev/null; then
  echo "python_package: SKIP: no Vulkan loader (libvulkan.so.1), which OVITO needs to render (apt-get install libvulkan1 mesa-vulkan-drivers)"
  exit 77
fi
sc_jam="$(realpath "$1")"
work="$2"
sc_analyze=""
if [ -n "${3:-}" ]; then
  if [ -x "$3" ]; then sc_analyze="$(realpath "$3")"; else echo "python_package: note: $3 not built: sc_analyze's JSON not checked"; fi
fi
rm -rf "$work" && mkdir -p "$work" && cd "$work"

# N 128, two species, the bulk and shear protocols (2 steps each), and the checkpoint kept
# (seed 7: on the OpenMP list order seed 5's protocol steps floor above protocol.residual_tol,
# linear_theta's known floor at alpha 2, and run to the step cap)
printf '{"scene":{"n":128,"alpha":2,"large_fraction":0.5,"d_large":1.2,"phi":0.75,"seed":7},
  "protocol":{"steps":2},"checkpoint":{"every_steps":500,"keep":true}}' > cfg.json
"$sc_jam" cfg.json --output packing.h5 --protocol bulk,shear --quiet --threads 1
test -f packing.h5 && test -f packing.h5.ckpt
if [ -n "$sc_analyze" ]; then "$sc_analyze" packing.h5 --output analysis.json --quiet; fi

"$py" "$here/python_package_check.py" "$work" "$repo"
