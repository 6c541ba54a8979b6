#!/usr/bin/env bash
# sc_analyze on bad input: each bad file gets one clear stderr line naming the file (and the
# dataset), nothing usable left -> exit 2 and no output, a good file among bad ones -> exit 0.
# Usage: bad_input.sh SC_ANALYZE FIXTURES_DIR WORK
set -u
an=$1 fx=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
good=$fx/hand/hand.h5

# the bad files that need no C++: truncated, foreign (no root attributes), not HDF5, empty folder
head -c 3000 "$good" > truncated.h5
h5copy -i "$good" -o foreign.h5 -s /particles -d /particles > /dev/null 2>&1 || fail "h5copy failed"
printf 'not hdf5 at all\n' > text.h5
mkdir -p empty

# NAME EXPECTED-STDERR-SUBSTRING FILE: alone it is unusable: exit 2, that message, no output
expect_bad() {
  local name=$1 want=$2 file=$3
  rm -f out.json
  "$an" "$file" --output out.json --quiet > bad.out 2> bad.err; local rc=$?
  if [[ $rc -ne 2 ]]; then fail "$name: exit $rc, expected 2 ($(cat bad.err))"
  elif ! grep -q -F -- "$want" bad.err; then fail "$name: stderr '$(cat bad.err)' lacks '$want'"
  elif [[ -e out.json ]]; then fail "$name: wrote out.json"
  else echo "ok   $name -> $(head -1 bad.err)"; fi
}
expect_bad "truncated file" "truncated.h5: " truncated.h5
expect_bad "foreign HDF5 file" "foreign.h5: /: no 'format' root attribute" foreign.h5
expect_bad "not HDF5" "text.h5: not an HDF5 file" text.h5
expect_bad "empty folder" "empty: folder has no *.h5 file" empty
expect_bad "missing path" "nothing.h5: no such file or folder" nothing.h5
# issue 28 item 8: a FIFO and a loop of symbolic links, each with its own reason (both were
# "no such file"); the FIFO is refused without being opened (no writer: it would wait)
rm -f fifo.h5 loop_a.h5 loop_b.h5 && mkfifo fifo.h5 && ln -s loop_b.h5 loop_a.h5 && ln -s loop_a.h5 loop_b.h5
expect_bad "FIFO" "fifo.h5: is a FIFO, not a regular file" fifo.h5
expect_bad "loop of symbolic links" "loop_a.h5: a loop of symbolic links, no file" loop_a.h5
expect_bad "checkpoint" "checkpoint.h5: /: a checkpoint" "$fx/bad/checkpoint.h5"
expect_bad "format_version 2" "version2.h5: attribute format_version: 2" "$fx/bad/version2.h5"
expect_bad "wrong shape" "bad_shape.h5: /contacts/force: shape (6, 2), expected (6, 3)" "$fx/bad/bad_shape.h5"
expect_bad "non-finite" "nonfinite.h5: /contacts/overlap: non-finite value at element 3" "$fx/bad/nonfinite.h5"
expect_bad "index out of range" "bad_index.h5: /contacts/i, /contacts/j: contact 5 pairs rods 0 and 8" "$fx/bad/bad_index.h5"
expect_bad "not converged" "stalled.h5: /run status 'stalled'" "$fx/bad/stalled.h5"
expect_bad "spectrum: omega2 length" "spectrum_length.h5: /response/spectrum/omega2: length 24, expected 5N = 25 (N = 5 rods)" \
  "$fx/bad/spectrum_length.h5"
expect_bad "spectrum: NaN weight" "spectrum_nan.h5: /response/spectrum/weight_rotation: non-finite value at element 7" \
  "$fx/bad/spectrum_nan.h5"
expect_bad "spectrum: zero-mode count" "spectrum_count.h5: /response/spectrum/zero_modes: 4, but omega2 has 3 entries" \
  "$fx/bad/spectrum_count.h5"
expect_bad "spectrum: weights' sum" "spectrum_weights.h5: /response/spectrum/weight_sliding, weight_transverse, weight_rotation: mode 10: weights sum to 1.1" \
  "$fx/bad/spectrum_weights.h5"

# each bad file gives exactly one line (the final "no usable packing" line aside)
for f in truncated.h5 foreign.h5 text.h5 "$fx/bad/checkpoint.h5" "$fx/bad/bad_shape.h5" "$fx/bad/spectrum_length.h5"; do
  "$an" "$f" --output out.json --quiet 2> one.err
  n=$(grep -c -v 'no usable packing' one.err)
  [[ $n -eq 1 ]] || fail "$f: $n stderr lines, expected 1: $(cat one.err)"
done

# --include-unconverged keeps the stalled packing
"$an" "$fx/bad/stalled.h5" --include-unconverged --output kept.json --quiet 2> kept.err \
  || fail "--include-unconverged: exit $? ($(cat kept.err))"
grep -q '"status": "stalled"' kept.json 2> /dev/null || fail "--include-unconverged: the stalled packing is not in kept.json"

# a good file among every bad one (and a folder of them): exit 0, one packing used, all reported
mkdir -p mixed && cp "$fx"/bad/*.h5 truncated.h5 foreign.h5 text.h5 "$good" mixed/
"$an" mixed --output mixed.json > mixed.out 2> mixed.err; rc=$?
cat mixed.err
[[ $rc -eq 0 ]] || fail "good among bad: exit $rc, expected 0"
# hand.h5 and mismatch.h5 (good, but its /observables/z disagrees) are usable: 15 found, 2 used
grep -q '"found": 15,' mixed.json 2> /dev/null || fail "good among bad: files.found is not 15"
grep -q '"used": 2' mixed.json 2> /dev/null || fail "good among bad: files.used is not 2"
n_lines=$(grep -c 'skipped' mixed.err)
[[ $n_lines -eq 13 ]] || fail "good among bad: $n_lines 'skipped' lines on stderr, expected 13"
grep -q -F "mismatch.h5: recomputed z = 3 differs from /observables/z" mixed.err || fail "no cross-check warning for mismatch.h5"
grep -q "packing(s) used" mixed.out || fail "no summary on stdout without --quiet"

# bad command lines: exit 2
"$an" > /dev/null 2>&1; [[ $? -eq 2 ]] || fail "no arguments: exit $?, expected 2"
"$an" "$good" > /dev/null 2>&1; [[ $? -eq 2 ]] || fail "no --output: exit $?, expected 2"
"$an" "$good" -o x.json --no-such-flag > /dev/null 2>&1; [[ $? -eq 2 ]] || fail "unknown flag: exit $?, expected 2"
# the output is written atomically: no temporary left beside it
ls -A | grep -q '\.tmp\.' && fail "a temporary file was left behind"

echo "$fails failure(s)"
[[ $fails -eq 0 ]]
