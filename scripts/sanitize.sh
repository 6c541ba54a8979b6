#!/usr/bin/env bash
# CI's sanitizer step: the core tests and the tool tests (sc_jam, sc_analyze, faults, hostile
# files, a 10 s fuzz loop; the tools run the engine on the OpenMP backend: jams, protocols,
# checkpoints), built with AddressSanitizer and UndefinedBehaviorSanitizer in their own build
# folder (default build-asan; CUDA and Thrust off) and run. SANITIZE_ENGINE=1 adds the engine
# tests (scpack_tests_omp less their four slowest cases): about 4 more minutes here (2 cores),
# which CI's 20-minute budget no longer has room for. Any sanitizer report (ASan's files,
# UBSan's lines in the test logs and work folders) or failed test fails the step. Prints the
# build and run times.
#   bash scripts/sanitize.sh        (after scripts/bootstrap.sh has installed the packages)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${SANITIZE_BUILD:-build-asan}
san="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all"
t0=$(date +%s)
# -O1: a third of -O2's compile time here, and the hot loops still run at a usable speed;
# asserts on (no NDEBUG)
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_CXX_FLAGS="$san" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DSCPACK_ENABLE_TESTS=ON -DSCPACK_ENABLE_THRUST_OMP=OFF -DSCPACK_ENABLE_CUDA=OFF > /dev/null
engine=(); [ "${SANITIZE_ENGINE:-0}" = 1 ] && engine=(scpack_tests_omp)
cmake --build "$dir" -j"$(nproc)" --target scpack_tests_core "${engine[@]}" sc_jam sc_analyze sc_jam_h5_compare \
  sc_jam_h5_roundtrip sc_jam_hostile_files sc_fuzz sc_analyze_fixtures sc_analyze_check
t1=$(date +%s)

reports=$PWD/$dir/sanitizer-reports
rm -rf "$reports" && mkdir -p "$reports"
rm -f "$dir/omp.log"
# ASan writes its reports to files; UBSan (in GCC 12's combined runtime it ignores log_path)
# to stderr, which the tool tests keep in their work folders and ctest in its logs: both are
# searched below. A distinct exit code as well, for tests that expect a tool's exit 1 or 2.
export ASAN_OPTIONS="log_path=$reports/asan:exitcode=86:detect_leaks=1:strict_string_checks=1"
export UBSAN_OPTIONS="halt_on_error=1:exitcode=86:print_stacktrace=1"
status=0
ctest --test-dir "$dir" -R '^core$' --output-on-failure -O "$dir/ctest-core.log" || status=1
# the engine: all but the four slowest cases (1e6 steps, single precision near jamming, the
# near-parallel stall, the far-above-jamming start: two thirds of the time under ASan)
if [ ${#engine[@]} -gt 0 ]; then
  echo "scpack_tests_omp (2 threads), subset:"
  OMP_NUM_THREADS=2 GOMP_SPINCOUNT=1000 "$dir/tests/scpack_tests_omp" "~quaternions stay normalised*" \
    "~single precision*" "~near-parallel contacts*" "~a random start far above jamming*" 2>&1 |
    tee "$dir/omp.log" | tail -3 || status=1
fi
# the tools; not the timing-bound signal test, the install test, the other backends' tests or
# the figures' test (matplotlib on sc_analyze_planted's output, which runs here)
# two at a time on two cores: they run sc_jam at one thread (tests/tools/CMakeLists.txt)
ctest --test-dir "$dir" -L tools --output-on-failure -j"$(nproc)" -O "$dir/ctest-tools.log" \
  -E '^(sc_jam_signal_resume|sc_jam_consumer|sc_jam_thrust_threads|sc_jam_cuda_no_gpu|sc_fuzz|sc_analyze_planted_plot)$' || status=1
# the fuzz loop: its HDF5 crashes in the readers' probe children (h5_probe.hpp) are meant and
# ASan reports them there, so no report files for it; a sanitizer error in the reader itself
# makes the fuzz child exit 86, a failed case
echo "sc_fuzz, 10 s:"
abs=$(cd "$dir" && pwd)
ASAN_OPTIONS="exitcode=86:detect_leaks=1" bash tests/tools/fuzz.sh "$abs/tools/sc_jam/sc_jam" "$abs/tests/tools/sc_fuzz" \
  "$abs/tests/tools/work/fuzz" 10 1 > "$dir/fuzz.log" 2>&1 || status=1
grep -E '^(FAIL|target|config|packing|checkpoint|[0-9]+ cases)' "$dir/fuzz.log" | head -40
t2=$(date +%s)

if compgen -G "$reports/*" > /dev/null; then
  echo "AddressSanitizer reports:"
  for f in "$reports"/*; do echo "== $f"; head -60 "$f"; done
  status=1
fi
logs=("$dir"/ctest-*.log "$dir/fuzz.log" "$dir/tests")
[ -f "$dir/omp.log" ] && logs+=("$dir/omp.log")   # grep exits 2 (not 0) on a missing file
if ub=$(grep -rlI --exclude-dir=CMakeFiles "runtime error:" "${logs[@]}" 2> /dev/null); then
  echo "UndefinedBehaviorSanitizer reports in:"; echo "$ub"
  grep -h -A12 "runtime error:" $ub | head -80
  status=1
fi
echo "sanitize: build $((t1 - t0)) s, tests $((t2 - t1)) s; $( ((status == 0)) && echo passed || echo FAILED)"
exit $status
