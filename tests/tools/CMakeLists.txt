# End-to-end tests of sc_jam (included from tests/CMakeLists.txt when SCPACK_ENABLE_TOOLS).
set(tools_src ${CMAKE_CURRENT_SOURCE_DIR})
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)

add_executable(sc_jam_h5_roundtrip h5_roundtrip.cpp)
target_link_libraries(sc_jam_h5_roundtrip PRIVATE sc_jam_front scpack::scpack)
add_executable(sc_jam_h5_compare h5_compare.cpp)
target_link_libraries(sc_jam_h5_compare PRIVATE sc_jam_front)

add_test(NAME sc_jam_bad_configs
  COMMAND bash ${tools_src}/bad_configs.sh $<TARGET_FILE:sc_jam> ${tools_src}/bad_configs.txt ${work}/bad)

add_test(NAME sc_jam_cli
  COMMAND bash -c "set -e; cd '${work}' 2>/dev/null || mkdir -p '${work}' && cd '${work}'
    '$<TARGET_FILE:sc_jam>' --help | grep -q min_box_over_length
    '$<TARGET_FILE:sc_jam>' --print-default-config > default.json
    '$<TARGET_FILE:sc_jam>' --print-default-config | grep -q _doc
    printf '{\"scene\":{\"n\":128,\"alpha\":2,\"large_fraction\":0,\"phi\":0.75},\"output\":{\"path\":\"cli.h5\"}}' > cli.json
    '$<TARGET_FILE:sc_jam>' cli.json --json --threads 1 > cli_summary.json
    grep -q '\"status\":\"converged\"' cli_summary.json
    test -f cli.h5
    ! '$<TARGET_FILE:sc_jam>' --no-such-flag 2>/dev/null
    '$<TARGET_FILE:sc_jam>' --no-such-flag 2>/dev/null || test $? -eq 2
    # thread counts: a negative one and one far above the cores are refused, naming the option
    ! '$<TARGET_FILE:sc_jam>' cli.json --threads -1 -o t.h5 2> t.err
    grep -q -- '--threads = -1: must be >= 0' t.err
    ! '$<TARGET_FILE:sc_jam>' cli.json --threads 65536 -o t.h5 2> t.err
    grep -q 'execution.threads = 65536: must be at most' t.err
    test ! -e t.h5")

# docs/config_reference.md's table is the one sc_jam generates from its key table (docs stay true)
add_test(NAME sc_jam_readme_table
  COMMAND bash -c "set -e; '$<TARGET_FILE:sc_jam>' --print-config-reference > '${CMAKE_CURRENT_BINARY_DIR}/reference.md'
    missing=$(grep -v -x -F -f '${scpack_SOURCE_DIR}/docs/config_reference.md' '${CMAKE_CURRENT_BINARY_DIR}/reference.md' || true)
    if [ -n \"$missing\" ]; then echo \"docs/config_reference.md lacks these lines of sc_jam --print-config-reference:\"; echo \"$missing\"; exit 1; fi")

# write a tiny packing, then read it back with our own reader
add_test(NAME sc_jam_h5_roundtrip
  COMMAND bash -c "set -e; mkdir -p '${work}/rt' && cd '${work}/rt'
    printf '{\"scene\":{\"n\":128,\"alpha\":2,\"large_fraction\":0,\"phi\":0.75,\"seed\":3}}' > cfg.json
    '$<TARGET_FILE:sc_jam>' cfg.json --output rt.h5 --quiet --threads 1
    '$<TARGET_FILE:sc_jam_h5_roundtrip>' rt.h5")

add_test(NAME sc_jam_kill_resume
  COMMAND bash ${tools_src}/kill_resume.sh $<TARGET_FILE:sc_jam> $<TARGET_FILE:sc_jam_h5_compare> ${work}/resume)

add_test(NAME sc_jam_protocol
  COMMAND bash ${tools_src}/protocol.sh $<TARGET_FILE:sc_jam> ${work}/protocol)

if(TARGET sc_analyze)
  add_test(NAME scpack_version
    COMMAND bash ${tools_src}/version.sh ${scpack_SOURCE_DIR} ${PROJECT_VERSION} $<TARGET_FILE:sc_jam>
            $<TARGET_FILE:sc_analyze> ${work}/version)
  set_tests_properties(scpack_version PROPERTIES LABELS tools)
  add_test(NAME sc_jam_pressure
    COMMAND bash ${tools_src}/pressure.sh $<TARGET_FILE:sc_jam> $<TARGET_FILE:sc_analyze> ${work}/pressure)
  set_tests_properties(sc_jam_pressure PROPERTIES LABELS tools TIMEOUT 900) # ~30 s alone here; the sanitizer build is slower
endif()

# with scpack._core built: the installed Python package too (python/CMakeLists.txt)
set(consumer_python "")
if(TARGET scpack_python_core)
  set(consumer_python ${SCPACK_PYTHON_INTERPRETER} ${SCPACK_PYTHON_INSTALL_DIR})
endif()
add_test(NAME sc_jam_consumer
  COMMAND bash ${tools_src}/consumer.sh ${PROJECT_BINARY_DIR} ${tools_src}/consumer ${work}/consumer ${consumer_python})

# fire.policy = fire2 runs FIRE 2.0 (another trajectory than FIRE's), converges, and the file
# says so; the reader checks the file and that its resolved config is a fixed point
add_test(NAME sc_jam_fire2
  COMMAND bash -c "set -e; mkdir -p '${work}/fire2' && cd '${work}/fire2'
    printf '{\"scene\":{\"n\":128,\"alpha\":2,\"large_fraction\":0,\"phi\":0.75}}' > fire.json
    printf '{\"scene\":{\"n\":128,\"alpha\":2,\"large_fraction\":0,\"phi\":0.75},\"fire\":{\"policy\":\"fire2\"}}' > fire2.json
    '$<TARGET_FILE:sc_jam>' fire2.json --output fire2.h5 --json --threads 1 > fire2_summary.json
    grep -q '\"status\":\"converged\"' fire2_summary.json
    h5dump -d /config/resolved fire2.h5 | grep -q '\"policy\": \"fire2\"'
    '$<TARGET_FILE:sc_jam_h5_roundtrip>' fire2.h5
    '$<TARGET_FILE:sc_jam>' fire.json --output fire.h5 --json --threads 1 > fire_summary.json
    steps_fire=$(grep -o '\"steps\":[0-9]*' fire_summary.json); steps_fire2=$(grep -o '\"steps\":[0-9]*' fire2_summary.json)
    echo \"FIRE $steps_fire, FIRE 2.0 $steps_fire2\"; test \"$steps_fire\" != \"$steps_fire2\"")

# --max-steps overrides run.max_steps (the file's resolved config says so) and is validated
# like it: exit 2 and no file for 0
add_test(NAME sc_jam_max_steps
  COMMAND bash -c "mkdir -p '${work}/max_steps' && cd '${work}/max_steps' && rm -f ms.h5 bad.h5 || exit 1
    '$<TARGET_FILE:sc_jam>' --max-steps 10 --json --output ms.h5 > ms.json; rc=$?; cat ms.json
    test $rc -eq 3 && grep -q '\"status\":\"not_converged\"' ms.json && grep -q '\"steps\":10,' ms.json || exit 1
    h5dump -d /config/resolved ms.h5 | grep -q '\"max_steps\": 10,' || { echo 'resolved config lacks max_steps 10'; exit 1; }
    '$<TARGET_FILE:sc_jam>' --max-steps 0 --output bad.h5 2> err.txt; rc=$?; cat err.txt
    test $rc -eq 2 && grep -q 'run.max_steps = 0' err.txt && test ! -e bad.h5")

# the human summary has the contact split and the side-contact pressure (as --json has)
add_test(NAME sc_jam_summary
  COMMAND bash -c "set -e; mkdir -p '${work}/summary' && cd '${work}/summary'
    printf '{\"scene\":{\"n\":128,\"alpha\":2,\"large_fraction\":0,\"phi\":0.75}}' > cfg.json
    '$<TARGET_FILE:sc_jam>' cfg.json --output summary.h5 --threads 1 > summary.txt; cat summary.txt
    for k in z z_e z_s f z_c dz p p_s; do grep -q -E \"[ (]$k [-0-9]\" summary.txt || { echo \"summary lacks $k\"; exit 1; }; done")

set_tests_properties(sc_jam_bad_configs sc_jam_protocol sc_jam_cli sc_jam_readme_table sc_jam_h5_roundtrip sc_jam_kill_resume sc_jam_consumer
                     sc_jam_fire2 sc_jam_max_steps sc_jam_summary
  PROPERTIES LABELS tools TIMEOUT 120)
set_tests_properties(sc_jam_consumer PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")

# --threads on thrust-omp: the run's thread count, its summary and its provenance
if(TARGET sc_jam_thrust_omp)
  add_test(NAME sc_jam_thrust_threads COMMAND bash ${tools_src}/thrust_threads.sh $<TARGET_FILE:sc_jam> ${work}/threads)
  set_tests_properties(sc_jam_thrust_threads PROPERTIES LABELS tools TIMEOUT 120 PROCESSORS 2)
endif()

# --backend cuda where no GPU is visible: exit 1, a plain message, no file. Skipped (77)
# without the cuda backend or with a GPU.
add_test(NAME sc_jam_cuda_no_gpu
  COMMAND bash -c "mkdir -p '${work}/nogpu' && cd '${work}/nogpu' && rm -f nogpu.h5 nogpu.h5.ckpt || exit 1
    '$<TARGET_FILE:sc_jam>' --help | grep -q 'backend: .*cuda' || { echo 'no cuda backend in this build: skipped'; exit 77; }
    nvidia-smi -L > /dev/null 2>&1 && { echo 'a GPU is visible: skipped'; exit 77; }
    '$<TARGET_FILE:sc_jam>' --backend cuda --output nogpu.h5 2> err.txt; rc=$?; cat err.txt
    test $rc -eq 1 && grep -q '^sc_jam: run failed: .*no CUDA GPU found' err.txt && test ! -e nogpu.h5 && test ! -e nogpu.h5.ckpt")
set_tests_properties(sc_jam_cuda_no_gpu PROPERTIES LABELS tools TIMEOUT 120 SKIP_RETURN_CODE 77)

# The CUDA and the OpenMP-system Thrust backends in one sc_jam: no shared symbol may name the
# backend, or the linker runs one system's code for both (thrust/system_namespace.hpp)
if(TARGET sc_jam_thrust_omp AND TARGET sc_jam_cuda)
  add_test(NAME sc_jam_thrust_odr
    COMMAND bash ${tools_src}/thrust_odr.sh $<TARGET_OBJECTS:sc_jam_thrust_omp> -- $<TARGET_OBJECTS:sc_jam_cuda>)
  set_tests_properties(sc_jam_thrust_odr PROPERTIES LABELS tools TIMEOUT 60)
endif()

# SIGTERM/SIGINT: a checkpoint at the next check window, exit 143/130, no packing and no
# temporary file; --resume ends with the uninterrupted packing bit for bit; the protocols exit
# the same way with nothing written
add_test(NAME sc_jam_signal_resume
  COMMAND bash ${tools_src}/signal_resume.sh $<TARGET_FILE:sc_jam> $<TARGET_FILE:sc_jam_h5_compare> ${work}/signal)
set_tests_properties(sc_jam_signal_resume PROPERTIES LABELS tools TIMEOUT 180)

# The Python package (python/scpack): load vs h5py, GSD read back by gsd and OVITO, a PNG,
# bad input, sc_analyze's JSON. Needs the venv of scripts/bootstrap.sh; exit 77 (skipped) without it.
if(TARGET sc_analyze)
  set(python_package_analyze $<TARGET_FILE:sc_analyze>)
endif()
add_test(NAME python_package
  COMMAND bash ${tools_src}/python_package.sh $<TARGET_FILE:sc_jam> ${work}/python ${python_package_analyze})
set_tests_properties(python_package PROPERTIES LABELS python TIMEOUT 180 SKIP_RETURN_CODE 77 ENVIRONMENT "OMP_NUM_THREADS=1")

# The compiled core (scpack._core): scpack.jam and scpack.respond equal sc_jam's files bit for
# bit at 1 thread; bad configs raise ValueError. Exit 77 (skipped) without the venv or the module.
add_test(NAME python_bindings
  COMMAND bash ${tools_src}/python_bindings.sh $<TARGET_FILE:sc_jam> ${work}/python_bindings)
set_tests_properties(python_bindings PROPERTIES LABELS python TIMEOUT 120 SKIP_RETURN_CODE 77 ENVIRONMENT "OMP_NUM_THREADS=1")

# faults while writing: output or checkpoint directory missing or read-only, the disk full (a
# file-size limit; a tiny tmpfs where a mount namespace is allowed), the checkpoint on another
# filesystem, an output that is an input; sc_jam (jam, --from, --resume) and sc_analyze
add_test(NAME sc_jam_faults
  COMMAND bash ${tools_src}/faults.sh $<TARGET_FILE:sc_jam> $<TARGET_FILE:sc_analyze> $<TARGET_FILE:sc_jam_h5_compare> ${work}/faults)
set_tests_properties(sc_jam_faults PROPERTIES LABELS tools TIMEOUT 120)

# hostile inputs beside the config table: deep JSON, config files that are devices, FIFOs or
# too large, -o "", --max-steps out of range, names over NAME_MAX, stale temporary files
add_test(NAME sc_jam_hostile_inputs COMMAND bash ${tools_src}/hostile_inputs.sh $<TARGET_FILE:sc_jam> ${work}/hostile_inputs)
set_tests_properties(sc_jam_hostile_inputs PROPERTIES LABELS tools TIMEOUT 120)
# the same for Python: FIFOs, loops of links, 2e8 rods declared, config devices, save() on a full disk
add_test(NAME python_hostile_inputs
  COMMAND bash ${tools_src}/python_hostile_inputs.sh $<TARGET_FILE:sc_jam> ${work}/python_hostile_inputs)
set_tests_properties(python_hostile_inputs PROPERTIES LABELS python TIMEOUT 180 SKIP_RETURN_CODE 77 ENVIRONMENT "OMP_NUM_THREADS=1")

# hostile files for every reader (--from, --resume, sc_analyze): the bad-input table
add_executable(sc_jam_hostile_files hostile_files.cpp)
target_link_libraries(sc_jam_hostile_files PRIVATE sc_jam_front)
add_test(NAME sc_jam_hostile_files
  COMMAND bash ${tools_src}/hostile_files.sh $<TARGET_FILE:sc_jam> $<TARGET_FILE:sc_analyze>
          $<TARGET_FILE:sc_jam_hostile_files> ${PROJECT_SOURCE_DIR}/docs/hostile_files.md ${work}/hostile 17)
set_tests_properties(sc_jam_hostile_files PROPERTIES LABELS tools TIMEOUT 300)

# a seeded mutation fuzz loop over the config parser and the three file readers, 24 s
add_executable(sc_fuzz fuzz.cpp)
target_link_libraries(sc_fuzz PRIVATE sc_jam_front sc_analyze_lib)
add_test(NAME sc_fuzz
  COMMAND bash ${tools_src}/fuzz.sh $<TARGET_FILE:sc_jam> $<TARGET_FILE:sc_fuzz> ${work}/fuzz 24 1)
set_tests_properties(sc_fuzz PROPERTIES LABELS tools TIMEOUT 120)

# the same for Python's scpack.load (fuzz_python.py: bytes and, through h5py, structure), 4 s;
# needs the venv (exit 77, skipped, without it)
add_test(NAME python_fuzz
  COMMAND bash ${tools_src}/fuzz_python.sh $<TARGET_FILE:sc_jam> ${work}/python_fuzz 4 1)
set_tests_properties(python_fuzz PROPERTIES LABELS python TIMEOUT 120 SKIP_RETURN_CODE 77 ENVIRONMENT "OMP_NUM_THREADS=1")
