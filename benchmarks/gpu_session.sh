#!/usr/bin/env bash
# One device call: configure and build everything with CUDA (sm_90), run the whole test suite
# (CPU backends and the CUDA one), then the requested benchmark suite. Output under $OUT.
#   bash benchmarks/gpu_session.sh [probe] [soak] [bg-build] ... [bundle] [tests] [sanitize] [profile] [profile-warm] [moduli] [moduli-probe] [paper] [study | study-full | study=ALPHAS[:BUDGET_S]] [suite ...]
#   suites: see benchmarks/run_all.py. REBUILD=0 skips even the incremental build of an existing build-gpu; DEADLINE=S
#   gives a study without a budget the time left of S seconds from the start; SKIP="a.jsonl ..."
#   continues a study, skipping the runs those files hold. moduli: MODULI_PHI, MODULI_RULES,
#   MODULI_FROM_OMP=0 (no --from on the CPU). TARGETS="a b" builds only those
#   targets (e.g. "scpack_tests_cuda bench_fire_cuda" with the step tests-cuda: the GPU suite
#   alone, when little device time is left; CI runs the CPU ones).
#   accuracy: issue 16's ensembles of every near-parallel rule (benchmarks/accuracy.py; its ACC_*
#   variables in its case below).
set -uo pipefail
OUT=${OUT:-/tmp/out}; mkdir -p "$OUT"
T0=$(date +%s)
# DEADLINE=seconds: a study without an explicit budget stops starting runs 30 s before it
left() { echo $(( ${DEADLINE:-0} > 0 ? DEADLINE - ($(date +%s) - T0) - 30 : 0 )); }
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee "$OUT/gpu.txt"
# incremental: on a warm machine (build-gpu kept from the call before) this takes seconds
# SCPACK_TESTS_ONE_TU off: 16 cores compile the CUDA suite's ten sources side by side (about a
# minute) sooner than nvcc compiles them as one
if [ "${REBUILD:-1}" = 1 ] || [ ! -d build-gpu ]; then
  cmake -S . -B build-gpu -DCMAKE_BUILD_TYPE=Release -DSCPACK_ENABLE_TESTS=ON -DSCPACK_ENABLE_BENCHMARKS=ON \
    -DSCPACK_ENABLE_THRUST_OMP=ON -DSCPACK_ENABLE_CUDA=ON -DSCPACK_ENABLE_PYTHON=OFF -DSCPACK_TESTS_ONE_TU=OFF > "$OUT/configure.log" 2>&1 || { tail -30 "$OUT/configure.log"; exit 1; }
  cmake --build build-gpu -j16 ${TARGETS:+--target $TARGETS} > "$OUT/build.log" 2>&1 || { grep -E "error" "$OUT/build.log" | head -30; exit 1; }
fi
# the end of a bg-build: its last lines, or a stop if it is still running (called by bundle and at the end)
finish_bg() {
  [ -n "${bgpid:-}" ] || return 0
  if kill -0 "$bgpid" 2>/dev/null; then echo "bg-build unfinished at $(( $(date +%s) - T0 )) s: stopped"; pkill -TERM -P "$bgpid"; kill "$bgpid" 2>/dev/null
  else tail -2 "$OUT/bg_build.log"; fi
  bgpid=
}
for s in "$@"; do
  case $s in
    tests) echo "build done at $(( $(date +%s) - T0 )) s"; (cd build-gpu && OMP_NUM_THREADS=16 ctest --output-on-failure -j4 > "$OUT/ctest.log" 2>&1; tail -25 "$OUT/ctest.log");;
    tests-cuda) echo "build done at $(( $(date +%s) - T0 )) s"; (cd build-gpu && ctest -R '^cuda$' --output-on-failure > "$OUT/ctest.log" 2>&1; tail -25 "$OUT/ctest.log");;
    sanitize) # issue 17: compute-sanitizer over the CUDA tests (the executable `ctest -R '^cuda$'`
      # runs, scpack_tests_cuda): memcheck with the leak check, then racecheck (shared-memory
      # hazards), one log each in $OUT, the summaries printed; exit 86 of a tool = errors found.
      # The tools slow kernels 10-100x and the suite takes ~3 min plain: SAN_TESTS (Catch test
      # specs separated by ';', ANDed; default: all but the four slowest cases, as
      # scripts/sanitize.sh does on the CPU) and SAN_TIMEOUT (s per tool, default 270) keep one
      # call within the device's 10 minutes; TARGETS="scpack_tests_cuda" builds only them.
      # SAN_TOOLS="memcheck racecheck" (the default) may add synccheck or initcheck.
      cs=$(command -v compute-sanitizer || echo "${CUDA_HOME:-/usr/local/cuda}/bin/compute-sanitizer")
      [ -x "$cs" ] || { echo "sanitize: no compute-sanitizer (looked for $cs)"; continue; }
      if [ -n "${SAN_TESTS:-}" ]; then IFS=';' read -ra spec <<< "$SAN_TESTS"
      else spec=("~quaternions stay normalised*" "~single precision*" "~near-parallel contacts*" "~a random start far above jamming*"); fi
      for tool in ${SAN_TOOLS:-memcheck racecheck}; do
        extra=(); [ "$tool" = memcheck ] && extra=(--leak-check full)
        [ "$tool" = racecheck ] && extra=(--racecheck-report all)
        t=$(date +%s)
        OMP_NUM_THREADS=16 timeout "${SAN_TIMEOUT:-270}" "$cs" --tool "$tool" "${extra[@]}" --error-exitcode 86 --print-limit 100 \
          build-gpu/tests/scpack_tests_cuda --durations yes "${spec[@]}" > "$OUT/sanitize_$tool.log" 2>&1
        rc=$?; echo "compute-sanitizer $tool: exit $rc after $(( $(date +%s) - t )) s (124: timed out; 86: errors found), $(grep -c ' s: ' "$OUT/sanitize_$tool.log") test cases finished"
        grep -E "ERROR SUMMARY|RACECHECK SUMMARY|LEAK SUMMARY|All tests passed|test cases:|assertions:" "$OUT/sanitize_$tool.log" | tail -6
      done;;
    profile) # per-kernel GPU times (Nsight Compute, clocks left alone) of ~20 steps after 1000
      for sc in "6144 10 0.40" "6144 20 0.24"; do
        f="$OUT/ncu_$(echo $sc | tr ' ' '_').csv"
        timeout 150 ncu --clock-control none --metrics gpu__time_duration.sum --csv --launch-skip 6000 --launch-count 120 \
          build-gpu/benchmarks/bench_fire_cuda steps $sc 1100 100 > "$f" 2>&1
        python3 benchmarks/ncu_summary.py "$f"
      done;;
    profile-warm) # the plan in RESULTS.md, "GPU step": the steady step at 6144 with warm caches, and the
      # 1e6 rebuild's BuildVerlet (throughput and stall sections); not yet run
      f="$OUT/ncu_warm_6144_20.csv"
      timeout 150 ncu --clock-control none --cache-control none --metrics gpu__time_duration.sum --csv \
        --launch-skip 6000 --launch-count 120 build-gpu/benchmarks/bench_fire_cuda steps 6144 20 0.24 1100 100 > "$f" 2>&1
      python3 benchmarks/ncu_summary.py "$f"
      timeout 240 ncu --clock-control none --cache-control none --kernel-name-base demangled --kernel-name regex:BuildVerlet --launch-skip 2 \
        --launch-count 2 --section SpeedOfLight --section WarpStateStats --section Occupancy \
        build-gpu/benchmarks/bench_fire_cuda steps 1000000 10 0.45 20 10 > "$OUT/ncu_build_1e6.txt" 2>&1
      grep -E "Duration|Throughput|Stall|Occupancy|Registers" "$OUT/ncu_build_1e6.txt" | head -40;;
    moduli) # issue 13: jam + bulk,shear on CUDA at paper scale (N 3072, alpha 10, near jamming and
      # above it), the paper's blend and the C1 weight; then the same packing's --from on the
      # CPU threads of this machine (time per modulus, CUDA against OpenMP on one packing)
      for rule in ${MODULI_RULES:-linear_theta smooth_theta}; do for phi in ${MODULI_PHI:-0.42 0.45}; do
        tag="a10_${phi}_${rule}"
        printf '{"scene":{"n":3072,"alpha":10,"phi":%s,"seed":1},"contact":{"near_parallel_rule":"%s"}}' "$phi" "$rule" > "$OUT/moduli_$tag.json"
        timeout 240 build-gpu/tools/sc_jam/sc_jam "$OUT/moduli_$tag.json" --backend cuda --protocol bulk,shear \
          -o "$OUT/moduli_$tag.h5" --json > "$OUT/moduli_$tag.jsonl" 2> "$OUT/moduli_$tag.err"; echo "$tag rc=$?"
        cut -c1-900 "$OUT/moduli_$tag.jsonl"
      done; done
      f="$OUT/moduli_a10_0.45_smooth_theta.h5"
      [ -f "$f" ] && [ "${MODULI_FROM_OMP:-1}" = 1 ] && { timeout 200 build-gpu/tools/sc_jam/sc_jam --from "$f" --protocol bulk,shear --backend omp --threads 16 \
        -o "$OUT/moduli_from_omp16.h5" --json > "$OUT/moduli_from_omp16.jsonl"; echo "omp16 --from rc=$?"; cut -c1-900 "$OUT/moduli_from_omp16.jsonl"; }
      [ -f "$f" ] && { timeout 100 build-gpu/tools/sc_jam/sc_jam --from "$f" --protocol bulk,shear --backend cuda \
        -o "$OUT/moduli_from_cuda.h5" --json > "$OUT/moduli_from_cuda.jsonl"; echo "cuda --from rc=$?"; cut -c1-900 "$OUT/moduli_from_cuda.jsonl"; };;
    probe) # the default scene's jam + bulk,shear through sc_jam on cuda and on thrust-omp (16
      # threads): the summary must name the backend that ran, and the times tell the two apart
      for be in cuda thrust-omp; do t=$(date +%s)
        timeout 90 build-gpu/tools/sc_jam/sc_jam --backend $be --threads 16 --protocol bulk,shear \
          -o "$OUT/probe_$be.h5" --json > "$OUT/probe_$be.jsonl" 2> "$OUT/probe_$be.err"
        echo "probe $be rc=$? $(( $(date +%s) - t )) s"; cut -c1-900 "$OUT/probe_$be.jsonl"; tail -3 "$OUT/probe_$be.err"
      done;;
    soak) # issue 17: SOAK_COUNT (200) packings back to back in one process on CUDA
      # (benchmarks/bench_soak.cpp: N 384, alpha 4, phi 0.65, bulk,shear every 10th; glibc's tcache
      # off so the heap in use is exact), host and device memory after each; the per-packing lines
      # in $OUT/soak_cuda.jsonl, the summary (growth after the 10-packing warm-up, pass) printed.
      # SOAK_TIMEOUT (s, 400); SOAK_ARGS: more key=value options (e.g. respond_every=20);
      # TARGETS="bench_soak_cuda" builds it alone. Timed out: the 10th and the last line instead.
      t=$(date +%s)
      GLIBC_TUNABLES=glibc.malloc.tcache_count=0 timeout "${SOAK_TIMEOUT:-400}" build-gpu/benchmarks/bench_soak_cuda \
        "${SOAK_COUNT:-200}" 384 4 0.65 "$OUT/soak_cuda.jsonl" ${SOAK_ARGS:-} > "$OUT/soak_cuda.summary" 2> "$OUT/soak_cuda.err"
      echo "soak cuda rc=$? $(( $(date +%s) - t )) s (124: timed out; 1: failed), $(cat "$OUT/soak_cuda.jsonl" 2>/dev/null | wc -l) packings"
      if [ -s "$OUT/soak_cuda.summary" ]; then cat "$OUT/soak_cuda.summary"; else sed -n '10p;$p' "$OUT/soak_cuda.jsonl" 2>/dev/null; fi
      tail -3 "$OUT/soak_cuda.err";;
    bg-build) # build BG_TARGETS (default: the CUDA tests and benchmarks) at low priority while the
      # steps after this one run; killed at the end of the call if unfinished (a warm machine keeps
      # the objects for the next call)
      (nice -n 10 cmake --build build-gpu -j8 --target ${BG_TARGETS:-scpack_tests_cuda bench_fire_cuda} > "$OUT/bg_build.log" 2>&1; echo "bg-build rc=$?" >> "$OUT/bg_build.log") < /dev/null &
      bgpid=$!;;
    moduli-probe) # issue 13: the protocols on CUDA took > 3 min at paper scale where the CPU takes 1
      # (session 8, H200): the default scene's bulk,shear on cuda and on thrust-omp with a step cap
      # of 20,000 per strain step, the files kept for their per-step steps, status and residuals;
      # then the paper scale with the same cap in the time left
      printf '{"protocol":{"max_steps_per_step":20000}}' > "$OUT/probe.json"
      for be in cuda thrust-omp; do t=$(date +%s)
        timeout 150 build-gpu/tools/sc_jam/sc_jam "$OUT/probe.json" --backend $be --threads 16 --protocol bulk,shear \
          -o "$OUT/probe_$be.h5" --json > "$OUT/probe_$be.jsonl" 2> "$OUT/probe_$be.err"
        echo "probe $be rc=$? $(( $(date +%s) - t )) s"; cut -c1-700 "$OUT/probe_$be.jsonl"; tail -3 "$OUT/probe_$be.err"
      done
      printf '{"scene":{"n":3072,"alpha":10,"phi":0.45,"seed":1},"contact":{"near_parallel_rule":"smooth_theta"},"protocol":{"max_steps_per_step":20000}}' > "$OUT/probe_a10.json"
      t=$(date +%s); timeout "$(left)" build-gpu/tools/sc_jam/sc_jam "$OUT/probe_a10.json" --backend cuda --protocol bulk,shear \
        -o "$OUT/probe_a10.h5" --json > "$OUT/probe_a10.jsonl" 2> "$OUT/probe_a10.err"
      echo "probe a10 cuda rc=$? $(( $(date +%s) - t )) s"; cut -c1-1500 "$OUT/probe_a10.jsonl"; tail -3 "$OUT/probe_a10.err";;
    paper) # issue 14: a slice of campaigns/paper on CUDA through signac-flow. The GPU machine has no
      # signac: carry .whl (git-ignored via .git/info/exclude), made here with `python3 -m pip download
      # --no-deps --only-binary=:all: --python-version 3.12 --implementation cp --platform
      # manylinux_2_17_x86_64 -d .whl signac==2.4.1 signac-flow==0.29.1 synced_collections==1.0.1
      # deprecation==2.1.0 jsonschema==4.26.0 referencing==0.37.0 rpds-py==2026.9.1
      # jsonschema-specifications==2025.9.1`, and run with carry [".whl"].
      # PAPER_ALPHAS (10,20,40), PAPER_SEEDS (1); PAPER_PARALLEL jobs share the GPU (4); each job at
      # most PAPER_JOB_TIMEOUT s (150); no job starts after PAPER_BUDGET s (default: what DEADLINE
      # leaves less 60 s, else 300), running ones get
      # SIGTERM (a checkpoint) 10 s later. Then sc_analyze; back: the analysis, the timings, the packings.
      python3 -m pip install -q --no-index --no-deps --no-compile --target /tmp/site .whl/*.whl && export PYTHONPATH=/tmp/site
      export SCPACK_CAMPAIGN_ROOT=/tmp/paper SCPACK_SC_JAM=$PWD/build-gpu/tools/sc_jam/sc_jam SCPACK_JAM_TIMEOUT=${PAPER_JOB_TIMEOUT:-150}
      # PAPER_ALPHAS may name waves separated by spaces ("10,20,40 15,30", or with their own seeds
      # "10,20,40@1 15,30@1 10,20,40@2,3"): a wave's jobs are
      # created and run only once the wave before it has ended, so a cut budget leaves whole alphas
      budget=${PAPER_BUDGET:-$(( ${DEADLINE:-0} > 0 ? $(left) - 60 : 300 ))}; echo "paper: budget $budget s"
      tp=$(date +%s)
      for wave in ${PAPER_ALPHAS:-10,20,40}; do
        [ $(( $(date +%s) - tp )) -lt "$budget" ] || break
        wa=${wave%@*}; ws=${PAPER_SEEDS:-1}; [ "$wa" != "$wave" ] && ws=${wave#*@}
        python3 campaigns/paper/init.py --alphas "$wa" --seeds "$ws"
        setsid python3 campaigns/paper/project.py run --parallel "${PAPER_PARALLEL:-4}" >> "$OUT/paper_run.log" 2>&1 &
        prun=$!
        while kill -0 $prun 2>/dev/null && [ $(( $(date +%s) - tp )) -lt "$budget" ]; do sleep 2; done
        if kill -0 $prun 2>/dev/null; then kill -TERM -- -$prun; sleep 10; kill -KILL -- -$prun 2>/dev/null; fi
        wait $prun; echo "paper wave $wave ended at $(( $(date +%s) - tp )) s"
      done
      python3 campaigns/timings.py /tmp/paper --json "$OUT/paper_timings.json" | tee "$OUT/paper_timings.txt"
      SCPACK_PLOT=0 bash campaigns/small/analyze.sh build-gpu/tools/sc_analyze/sc_analyze > "$OUT/paper_summary.txt" 2>&1
      tail -20 "$OUT/paper_summary.txt"; cp /tmp/paper/results/analysis.json "$OUT/paper_analysis.json"
      tar czf "$OUT/paper_jobs.tar.gz" -C /tmp/paper --exclude '*.ckpt*' --exclude '*.h5' workspace
      # the packings too where they fit what a call brings back (16 MiB a file)
      tar czf /tmp/paper_packings.tar.gz -C /tmp/paper --exclude '*.ckpt*' workspace
      sz=$(stat -c %s /tmp/paper_packings.tar.gz); echo "packings tar: $sz bytes"
      [ "$sz" -lt 16000000 ] && mv /tmp/paper_packings.tar.gz "$OUT/";;
    bundle) # last: every small file under $OUT into one tar (a call brings back 8 files at most);
      # session.log (the tee of the call's output), tars and the .h5 files stay as they are
      finish_bg; (cd "$OUT" && find . -maxdepth 1 -type f ! -name '*.tar.gz' ! -name '*.h5' ! -name session.log -printf '%P\n' > /tmp/bundle.list \
        && tar czf session_files.tar.gz -T /tmp/bundle.list && xargs rm -f < /tmp/bundle.list && ls -la);;
    study) python3 benchmarks/study.py run --bench build-gpu/benchmarks/bench_fire_cuda --quick --out "$OUT/study.jsonl" 2>&1 | tail -5;;
    accuracy) # issue 16: the near-parallel rules against the exact geometry, ensembles over seeds
      # on the four scenes of benchmarks/accuracy.py (alpha 4, 10, 20, 40), ACC_JOBS bench_fire_cuda at
      # once on the GPU (4). ACC_VARIANTS (comma-separated; default below; they run in accuracy.py's
      # ORDER, cheap first, so a budget cut keeps whole ensembles), ACC_SEEDS (1,2,3), ACC_ALPHAS
      # (all), ACC_SCENES ("ALPHA:N:PHI ...", instead of the four), ACC_MAX_STEPS FIRE steps per run
      # (200000; ACC_REF_MAX_STEPS, 400000, for the reference's runs: two_point below 0.1 rad, each
      # annealed stage), ACC_TIMEOUT s per run (90), ACC_OMP_THREADS per process (2); no run
      # starts after ACC_BUDGET s (default: what DEADLINE leaves, less 15 s for the table; else 240),
      # and one still running 10 s later is stopped. SKIP continues an earlier accuracy.jsonl.
      # Needs build-gpu/benchmarks/bench_fire_cuda. Back: accuracy.jsonl, accuracy_run.log,
      # accuracy.md (the table and the target per scene), accuracy_ref_residual.md (the same, capped
      # reference runs with residuals below ACC_REF_RESIDUAL counted), accuracy.png where matplotlib is.
      ab=${ACC_BUDGET:-$(( ${DEADLINE:-0} > 0 ? $(left) - 15 : 240 ))}; [ "$ab" -le 0 ] && ab=1
      [ -x build-gpu/benchmarks/bench_fire_cuda ] || { echo "accuracy: no build-gpu/benchmarks/bench_fire_cuda"; continue; }
      echo "accuracy: budget $ab s, ${ACC_JOBS:-4} jobs"; t=$(date +%s)
      # host-side OpenMP of K processes at once: few threads each, idle ones not spinning (docs/sc_jam.md, Threads)
      OMP_NUM_THREADS=${ACC_OMP_THREADS:-2} GOMP_SPINCOUNT=1000 \
      python3 benchmarks/accuracy.py run --bench build-gpu/benchmarks/bench_fire_cuda --out "$OUT/accuracy.jsonl" \
        --jobs "${ACC_JOBS:-4}" --seeds "${ACC_SEEDS:-1,2,3}" ${ACC_ALPHAS:+--alphas "$ACC_ALPHAS"} --budget "$ab" \
        --variants "${ACC_VARIANTS:-linear 0.1,smooth 0.1,miss 0.1,two_point 0.1,two_point 0.03,two_point 0.01,exact,two_point 0.1>0.03>0.01,linear 0.1>two_point 0.03>0.01}" \
        --max-steps "${ACC_MAX_STEPS:-200000}" --ref-max-steps "${ACC_REF_MAX_STEPS:-400000}" --timeout "${ACC_TIMEOUT:-90}" \
        $(for f in ${SKIP:-}; do echo --skip "$f"; done) $(for sc in ${ACC_SCENES:-}; do echo --scene "$sc"; done) 2> "$OUT/accuracy_run.log"
      echo "accuracy run: $(( $(date +%s) - t )) s, $(wc -l < "$OUT/accuracy.jsonl") runs"; tail -2 "$OUT/accuracy_run.log" | cut -c1-200
      python3 benchmarks/accuracy.py table --in "$OUT/accuracy.jsonl" --md "$OUT/accuracy.md" --png "$OUT/accuracy.png" 2>&1 | cut -c1-400 | tail -30
      # the same with reference runs that reached their cap at residuals below ACC_REF_RESIDUAL (0.05)
      python3 benchmarks/accuracy.py table --in "$OUT/accuracy.jsonl" --md "$OUT/accuracy_ref_residual.md" \
        --ref-residual "${ACC_REF_RESIDUAL:-0.05}" > /dev/null 2>&1; grep -h "^Reference" "$OUT/accuracy.md" "$OUT/accuracy_ref_residual.md" | cut -c1-300;;
    study-full) python3 benchmarks/study.py run --bench build-gpu/benchmarks/bench_fire_cuda --out "$OUT/study.jsonl" 2>&1 | tail -5;;
    study=*) # study=ALPHAS[:BUDGET_S]: the full study on those alphas, seeds 1 and 2
      spec=${s#study=}; al=${spec%%:*}; bud=${spec#*:}; [ "$bud" = "$spec" ] && bud=$(left); [ "$bud" -le 0 ] && bud=1
      python3 benchmarks/study.py run --bench build-gpu/benchmarks/bench_fire_cuda --alphas "$al" --seeds 1,2 \
        --budget "$bud" --timeout 120 --max-steps 200000 $(for f in ${SKIP:-}; do echo --skip "$f"; done) --out "$OUT/study.jsonl" 2>&1 | tail -3 | cut -c1-300;;
    *) python3 benchmarks/run_all.py --build build-gpu --suite "$s" --threads 16 --timeout 120 --out "$OUT/bench_$s.jsonl" 2>&1 | tail -40;;
  esac
done
finish_bg
