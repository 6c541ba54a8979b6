#!/usr/bin/env bash
# The seeded mutation fuzz loop over scpack.load (fuzz_python.py) for SECONDS: sc_jam writes
# the good files (a packing with its bulk and shear series, a checkpoint), then every mutated
# file must load as a Packing or raise ScpackError, with no crash and no hang. The checkout's
# python/ is imported (PYTHONPATH), with the venv's h5py and numpy. Exit 77 (skipped) without
# the venv. $SCPACK_FUZZ_SEED and $SCPACK_FUZZ_SECONDS, if set, replace SEED and SECONDS.
#   fuzz_python.sh SC_JAM WORKDIR SECONDS SEED
set -u
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
. "$repo/tests/tools/venv_python.sh"
require_venv fuzz_python h5py numpy
sc_jam=$(realpath "$1") work=$2 seconds=${SCPACK_FUZZ_SECONDS:-$3} seed=${SCPACK_FUZZ_SEED:-$4}
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
printf '{"scene":{"n":128,"alpha":2,"large_fraction":0,"phi":0.75,"seed":3},"checkpoint":{"every_steps":500,"keep":true,"path":"good.ckpt"},"protocol":{"steps":2}}' > cfg.json
"$sc_jam" cfg.json --protocol bulk,shear --output good.h5 --quiet --threads 1 || { echo "FAIL: the good run"; exit 1; }
[[ -s good.ckpt ]] || { echo "FAIL: no checkpoint"; exit 1; }
PYTHONPATH="$repo/python" "$py" "$here/fuzz_python.py" "$seconds" "$seed" cases good.h5 good.ckpt
rc=$?
if [ $rc -gt 1 ]; then  # killed by a signal (128 + n) or a Python error outside the cases
  echo "FAIL: fuzz_python.py exited $rc in case $(cat cases/current 2>/dev/null) (its file: $work/cases/case.h5)"
fi
exit $rc
