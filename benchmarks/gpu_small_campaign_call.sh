#!/usr/bin/env bash
# Issue 24's small campaign in ONE device call: campaigns/small (alpha 4, 6, 10 x seeds 1, 2,
# N 1000-1100, ladders down to p = 1e-6, the linear response at every rung) through signac-flow
# with sc_jam on CUDA (SMALL_BACKEND=omp: on the machine's CPU cores instead), as far as the
# time allows; then sc_analyze over every rung written and compare_paper.py; one bundle.
#   bash benchmarks/gpu_small_campaign_call.sh   (run's timeout_s 600; carry [".whl"]: the signac
#   wheels, made as benchmarks/gpu_session.sh's `paper` step says)
# END (s from the start, default 540): when everything must have ended. SMALL_PARALLEL (6): jobs
# at once. SMALL_PROTOCOL (hessian): the protocols at every rung. SMALL_ALPHAS (all): e.g. 6,10.
set -uo pipefail
OUT=${OUT:-/tmp/out}; mkdir -p "$OUT"
S=$(date +%s); END=${END:-540}
since() { echo $(( $(date +%s) - S )); }
export PYTHONUNBUFFERED=1
TARGETS="sc_jam sc_analyze" bash benchmarks/gpu_session.sh probe || exit 1
echo "== build and probe done at $(since) s"
python3 -m pip install -q --no-index --no-deps --no-compile --target /tmp/site .whl/*.whl && export PYTHONPATH=/tmp/site
export SCPACK_CAMPAIGN_ROOT=/tmp/small SCPACK_SC_JAM=$PWD/build-gpu/tools/sc_jam/sc_jam
export SCPACK_THREADS=${SMALL_THREADS:-2} # omp backend: threads per job
python3 campaigns/small/init.py --backend "${SMALL_BACKEND:-cuda}" --protocol "${SMALL_PROTOCOL:-hessian}" ${SMALL_ALPHAS:+--alphas "$SMALL_ALPHAS"}
budget=$(( END - $(since) - 60 ))
setsid python3 campaigns/small/project.py run --parallel "${SMALL_PARALLEL:-6}" > "$OUT/small_run.log" 2>&1 &
prun=$!
while kill -0 $prun 2>/dev/null && [ "$(since)" -lt $(( END - 60 )) ]; do sleep 2; done
if kill -0 $prun 2>/dev/null; then kill -TERM -- -$prun; sleep 10; kill -KILL -- -$prun 2>/dev/null; fi
wait $prun
echo "== campaign ended at $(since) s (budget $budget s)"
find /tmp/small/workspace -name 'packing*.h5' | sed 's|.*/workspace/||' | sort > "$OUT/small_rungs.txt"
echo "rung files: $(wc -l < "$OUT/small_rungs.txt")"
for j in /tmp/small/workspace/*/; do echo "== $j"; cat "$j/signac_statepoint.json"; echo; grep -E "^sc_jam: rung|hessian|error|not reached|warning" "$j/sc_jam.log" | cut -c1-3000; done > "$OUT/small_logs.txt" 2>&1
python3 campaigns/timings.py /tmp/small --json "$OUT/small_timings.json" > "$OUT/small_timings.txt" 2>&1
SCPACK_PLOT=0 bash campaigns/small/analyze.sh build-gpu/tools/sc_analyze/sc_analyze > "$OUT/small_summary.txt" 2>&1
tail -30 "$OUT/small_summary.txt"
cp /tmp/small/results/analysis.json "$OUT/small_analysis.json" 2>/dev/null
[ -f "$OUT/small_analysis.json" ] && python3 campaigns/compare_paper.py "$OUT/small_analysis.json" --md "$OUT/small_comparison.md"
REBUILD=0 bash benchmarks/gpu_session.sh bundle
echo "== all done at $(since) s"
