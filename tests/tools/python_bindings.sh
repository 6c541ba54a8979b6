#!/usr/bin/env bash
# The compiled core (scpack._core) against sc_jam: scpack.jam and scpack.respond give the files
# sc_jam writes for the same config and seed at 1 thread, bit for bit; a bad config raises
# ValueError naming the key.
#
#   tests/tools/python_bindings.sh SC_JAM WORKDIR
#
# Python: <repo>/.venv/bin/python (scripts/bootstrap.sh makes it). Without it, without numpy
# and h5py in it, or without scpack._core (built with the tools when pybind11 is found), the
# test is skipped with exit 77.
set -euo pipefail
if [ $# -lt 2 ]; then echo "usage: $0 SC_JAM WORKDIR" >&2; exit 2; fi
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
. "$repo/tests/tools/venv_python.sh"
require_venv python_bindings h5py numpy scpack
if ! "$py" -c 'import scpack, sys; sys.exit(not scpack.have_core())' 2>/dev/null; then
  echo "python_bindings: SKIP: scpack._core is not built (pybind11 was not found when the tools were built)"
  exit 77
fi
sc_jam="$(realpath "$1")"
work="$2"
rm -rf "$work" && mkdir -p "$work" && cd "$work"

# N 128, two species; the protocols 3 steps each
printf '{"scene":{"n":128,"alpha":2,"large_fraction":0.5,"d_large":1.2,"phi":0.75,"seed":7},
  "protocol":{"steps":3}}' > cfg.json
"$sc_jam" cfg.json --output jam.h5 --quiet --threads 1
"$sc_jam" cfg.json --output jam_response.h5 --protocol bulk,shear --quiet --threads 1
"$sc_jam" --from jam.h5 --output from.h5 --protocol bulk,shear --quiet --threads 1
"$sc_jam" --from jam.h5 --output hes.h5 --protocol hessian,spectrum --quiet --threads 1
printf '{"scene":{"n":128,"alpha":2,"large_fraction":0.5,"d_large":1.2,"phi":0.75,"seed":8}}' > cfg_seed8.json
"$sc_jam" cfg_seed8.json --output seed8.h5 --quiet --threads 1

# a checkpoint (its units are checked too)
printf '{"scene":{"n":128,"alpha":2,"large_fraction":0.5,"d_large":1.2,"phi":0.75,"seed":7},
  "checkpoint":{"every_steps":500,"keep":true,"path":"ckpt.h5"}}' > cfg_ckpt.json
"$sc_jam" cfg_ckpt.json --output ckpt_run.h5 --quiet --threads 1
test -f ckpt.h5

"$py" "$here/python_bindings_check.py" "$work" "$repo/docs/units.md"
