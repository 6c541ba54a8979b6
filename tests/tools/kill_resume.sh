#!/usr/bin/env bash
# A run killed with SIGKILL after a checkpoint exists, then resumed, ends with the same
# packing, bit for bit, as an uninterrupted run (same backend and threads).
set -u
sc_jam=$1 compare=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
cat > cfg.json <<'CFG'
{"scene": {"n": 128, "alpha": 2, "large_fraction": 0, "phi": 0.75, "seed": 3},
 "checkpoint": {"every_steps": 500, "path": "run.ckpt"}}
CFG
"$sc_jam" cfg.json --output ref.h5 --threads 1 --quiet || { echo "FAIL: reference run"; exit 1; }
[[ ! -e run.ckpt ]] || { echo "FAIL: checkpoint left after a finished run"; exit 1; }

"$sc_jam" cfg.json --output resumed.h5 --threads 1 --quiet &
pid=$!
for _ in $(seq 400); do [[ -e run.ckpt ]] && break; sleep 0.02; done
sleep 0.2
kill -KILL $pid
wait $pid 2>/dev/null
[[ -e run.ckpt ]] || { echo "FAIL: no checkpoint before the kill"; exit 1; }
[[ ! -e resumed.h5 ]] || { echo "FAIL: the run finished before it was killed; make the scene larger"; exit 1; }
echo "killed after a checkpoint; resuming"
"$sc_jam" --resume run.ckpt --output resumed.h5 --threads 1 --quiet
rc=$?
[[ $rc -eq 0 ]] || { echo "FAIL: resumed run exit code $rc"; exit 1; }
"$compare" ref.h5 resumed.h5
