#!/usr/bin/env bash
# Python's readers and writer on hostile inputs (issue 28, items 8, 9, 12): FIFOs and loops of
# symbolic links refused with their reason (load, scpack info/export hung on a FIFO), a file
# declaring far more rods than it holds refused before numpy allocates, config files that are
# devices or FIFOs, save() on a full disk: ScpackError / ValueError, never a hang or another
# exception.
#   tests/tools/python_hostile_inputs.sh SC_JAM WORKDIR
# Python: the venv's (exit 77, skipped, without it); the save case needs scpack._core.
set -euo pipefail
if [ $# -lt 2 ]; then echo "usage: $0 SC_JAM WORKDIR" >&2; exit 2; fi
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
. "$repo/tests/tools/venv_python.sh"
require_venv python_hostile_inputs scpack h5py numpy
sc_jam="$(realpath "$1")"
work="$2"
rm -rf "$work" && mkdir -p "$work" && cd "$work"
printf '{"scene":{"n":128,"alpha":2,"large_fraction":0,"phi":0.75,"seed":3}}' > cfg.json
"$sc_jam" cfg.json --output good.h5 --max-steps 200 --quiet --threads 1 || test $? -eq 3
timeout 120 "$py" "$here/python_hostile_inputs.py" "$work"
