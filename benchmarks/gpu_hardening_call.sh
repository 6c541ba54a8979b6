#!/usr/bin/env bash
# Issue 17's GPU items alone, for a call with little device time left: the soak (200 packings
# in one process) as soon as its one source is built, the CUDA test suite compiled meanwhile,
# then compute-sanitizer memcheck (+ racecheck when a minute is left) on a subset of the CUDA
# tests beside the soak; then one bundle. Everything ends by END s from the start.
#   END=115 bash benchmarks/gpu_hardening_call.sh 2>&1 | tee $OUT/session.log   (timeout_s END+25)
# The steps are benchmarks/gpu_session.sh's (soak, sanitize, bundle). A soak cut by its timeout
# still leaves its per-packing lines (soak_cuda.jsonl: host heap, resident set, device memory
# after each packing); the sanitizer logs list each finished test case (Catch's --durations).
set -uo pipefail
OUT=${OUT:-/tmp/out}; mkdir -p "$OUT"
S=$(date +%s); END=${END:-115}
since() { echo $(( $(date +%s) - S )); }
gs() { REBUILD=0 bash benchmarks/gpu_session.sh "$@"; }

# the soak first (one source), running while the test suite compiles; the sanitizer gets what is left
TARGETS="bench_soak_cuda" bash benchmarks/gpu_session.sh > "$OUT/step_build.log" 2>&1
echo "== soak build rc=$? at $(since) s"; tail -3 "$OUT/step_build.log"
(SOAK_TIMEOUT=$(( END - $(since) - 8 )) gs soak > "$OUT/step_soak.log" 2>&1) &
p_soak=$!
cmake --build build-gpu -j16 --target scpack_tests_cuda > "$OUT/step_build_tests.log" 2>&1
echo "== test build rc=$? at $(since) s"; tail -3 "$OUT/step_build_tests.log"
left=$(( END - $(since) - 8 ))
tools="memcheck racecheck"; [ "$left" -lt 60 ] && tools=memcheck
p_san=
[ "$left" -ge 15 ] && { (SAN_TOOLS=$tools SAN_TIMEOUT=$(( left / $(wc -w <<< "$tools") - 2 )) \
  SAN_TESTS="${SAN_TESTS:-[neighbors],[determinism],[response],[backend]}" gs sanitize > "$OUT/step_sanitize.log" 2>&1) & p_san=$!; }
wait $p_soak; echo "== soak ended at $(since) s"; cat "$OUT/step_soak.log"
if [ -n "$p_san" ]; then wait $p_san; echo "== sanitize ended at $(since) s"; cat "$OUT/step_sanitize.log"
else echo "== no time left for compute-sanitizer ($left s)"; fi
gs bundle
echo "== all done at $(since) s"
