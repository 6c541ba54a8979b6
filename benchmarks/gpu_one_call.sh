#!/usr/bin/env bash
# Everything the open GPU work needs in ONE device call (when machines are scarce): one build,
# the probe, then side by side on the one GPU: the paper campaign (issue 14), the accuracy
# ensembles (issue 16), the soak and compute-sanitizer (issue 17); then one bundle.
#   bash benchmarks/gpu_one_call.sh            (run's timeout_s 600; carry [".whl"])
# The steps are benchmarks/gpu_session.sh's, each run by its own gpu_session.sh (REBUILD=0) so
# each keeps its own log. They share the GPU and the 16 host cores: the paper's seconds per
# packing and the accuracy runs' seconds are under that sharing (the accuracy chart's cost axis
# is FIRE steps, which sharing does not change); say so wherever they are quoted.
# END (s from the start, default 560): when every step must have ended.
set -uo pipefail
OUT=${OUT:-/tmp/out}; mkdir -p "$OUT"
S=$(date +%s); END=${END:-560}
since() { echo $(( $(date +%s) - S )); }
gs() { REBUILD=0 bash benchmarks/gpu_session.sh "$@"; }
export PYTHONUNBUFFERED=1

TARGETS="sc_jam sc_analyze bench_soak_cuda bench_fire_cuda scpack_tests_cuda" bash benchmarks/gpu_session.sh probe ||
  { echo "== the full build failed: sc_jam and sc_analyze alone"; TARGETS="sc_jam sc_analyze" bash benchmarks/gpu_session.sh probe; }
echo "== build and probe done at $(since) s"

# the parallel phase: each step gets the time left until END (less its own margins)
left_now() { echo $(( END - $(since) )); }
(DEADLINE=$(left_now) PAPER_ALPHAS="${PAPER_ALPHAS:-10,20,40@1 15,30@1 10,20,40@2 15,30@2 10,20,40@3,4 15,30@3,4}" \
  gs paper > "$OUT/step_paper.log" 2>&1) &
p_paper=$!
(ACC_JOBS=${ACC_JOBS:-3} ACC_BUDGET=$(( $(left_now) - 70 )) \
  ACC_VARIANTS="${ACC_VARIANTS:-linear 0.1,smooth 0.1,two_point 0.1,two_point 0.03,two_point 0.1>0.03>0.01,linear 0.1>two_point 0.03>0.01}" \
  gs accuracy > "$OUT/step_accuracy.log" 2>&1) &
p_acc=$!
(SOAK_TIMEOUT=$(( $(left_now) - 60 )) gs soak > "$OUT/step_soak.log" 2>&1) &
p_soak=$!
# compute-sanitizer on a subset that runs the captured steps, the rebuilds, the forces and the
# protocols: memcheck (with leaks), then racecheck, each with its share of the time
san=$(( ($(left_now) - 60) / 2 ))
(SAN_TIMEOUT=$san SAN_TESTS="[neighbors],[determinism],[forces],[response],[backend]" gs sanitize > "$OUT/step_sanitize.log" 2>&1) &
p_san=$!

wait $p_soak; echo "== soak ended at $(since) s"; cat "$OUT/step_soak.log"
wait $p_san; echo "== sanitize ended at $(since) s"; cat "$OUT/step_sanitize.log"
wait $p_acc; echo "== accuracy ended at $(since) s"; tail -40 "$OUT/step_accuracy.log"
wait $p_paper; echo "== paper ended at $(since) s"; tail -45 "$OUT/step_paper.log"
gs bundle
echo "== all done at $(since) s"
