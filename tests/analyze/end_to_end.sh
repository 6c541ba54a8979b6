#!/usr/bin/env bash
# sc_analyze on a real sc_jam packing with both protocols and its spectrum: its recomputed
# observables equal the file's /observables, its refitted K, mu equal /response, and its zero and
# negative mode counts /response/spectrum's (sc_analyze_check e2e).
# Usage: end_to_end.sh SC_JAM SC_ANALYZE SC_ANALYZE_CHECK WORK
set -eu
jam=$1 an=$2 check=$3 work=$4
rm -rf "$work" && mkdir -p "$work" && cd "$work"
# the C1 weight: the linear blend floors above the response tolerance on this scene (docs/moduli.md)
printf '{"scene":{"n":128,"alpha":2,"large_fraction":0,"phi":0.75},"contact":{"near_parallel_rule":"smooth_theta"}}' > cfg.json
"$jam" cfg.json --protocol bulk,shear,hessian,spectrum -o jam.h5 -t 1 --quiet
"$an" jam.h5 --output analysis.json
"$check" e2e analysis.json jam.h5
