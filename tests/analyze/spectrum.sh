#!/usr/bin/env bash
# sc_analyze on spectra (/response/spectrum): the hand spectra and the planted packings' model
# spectra (sc_analyze_fixtures) and one real sc_jam spectrum, analysed together and checked by
# spectrum_check.py against its own numpy computation; then a real file whose omega2 has the
# wrong length: exit 2, a message naming the dataset, nothing written.
# Usage: spectrum.sh SC_JAM SC_ANALYZE PYTHON FIXTURES_DIR WORK   (exit 77: no python with h5py)
set -u
jam=$1 an=$2 py=$3 fx=$4 work=$5
here=$(cd "$(dirname "$0")" && pwd)
[ -x "$py" ] && "$py" -c 'import h5py, numpy' 2> /dev/null || { echo "no .venv with h5py and numpy: skipped"; exit 77; }
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

printf '{"scene":{"n":128,"alpha":2,"large_fraction":0,"phi":0.75},"contact":{"near_parallel_rule":"smooth_theta"}}' > cfg.json
"$jam" cfg.json --protocol hessian,spectrum -o jam.h5 -t 1 --quiet || fail "sc_jam exit $?"
cp -r "$fx/spectrum" "$fx/planted" .
"$an" spectrum planted jam.h5 --output spectra.json > spectra.out 2> spectra.err || fail "sc_analyze exit $? ($(cat spectra.err))"
grep -q '^spectra: 28 packing(s); zero modes = predicted in 27, negative modes in 1' spectra.out \
  || fail "summary: $(grep '^spectra' spectra.out)"
"$py" "$here/spectrum_check.py" spectra.json --hand spectrum || fail "spectrum_check.py"

# the real file, its omega2 five entries longer than 5N
cp jam.h5 long.h5
"$py" - << 'PY' || fail "could not damage long.h5"
import h5py, numpy as np
with h5py.File("long.h5", "r+") as f:
    w2 = f["response/spectrum/omega2"][()]
    del f["response/spectrum/omega2"]
    f["response/spectrum/omega2"] = np.concatenate([w2, w2[-5:]])
PY
"$an" long.h5 --output long.json --quiet 2> long.err; rc=$?
[[ $rc -eq 2 ]] || fail "long omega2: exit $rc, expected 2"
grep -q -F "long.h5: /response/spectrum/omega2: length 645, expected 5N = 640 (N = 128 rods)" long.err \
  || fail "long omega2: stderr '$(cat long.err)'"
[[ -e long.json ]] && fail "long omega2: long.json written"

echo "$fails failure(s)"
[[ $fails -eq 0 ]]
