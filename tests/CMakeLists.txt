# Catch2 v3 where available (GPU machine), else Debian's v2.13.
find_package(Catch2 3 QUIET)
if(Catch2_FOUND)
  set(SCPACK_CATCH_MAIN Catch2::Catch2WithMain)
  set(SCPACK_CATCH_MAIN_SRC "")
else()
  find_package(Catch2 2 REQUIRED)
  # v2's main() is the single header compiled whole (about 25 s here): once, into a library that
  # every test executable links, not once per executable
  add_library(scpack_catch_main STATIC catch_main.cpp)
  target_link_libraries(scpack_catch_main PUBLIC Catch2::Catch2)
  # Catch2's runner is not what the tests test: unoptimised and, in the sanitizer build, not
  # instrumented (11 s to compile instead of 25 s at -O2 and 48 s at -O1 under ASan here)
  target_compile_options(scpack_catch_main PRIVATE -O0 -fno-sanitize=all)
  set(SCPACK_CATCH_MAIN scpack_catch_main)
  set(SCPACK_CATCH_MAIN_SRC "")
endif()

# One translation unit per test executable: every test source of the CUDA suite instantiates the
# whole engine on the Thrust backend again (33-60 s of nvcc each here, 440 s for the ten; 81 s as
# one), and the host suites likewise. A fresh build (CI, a new machine) is minutes shorter; an
# edit to one test file then recompiles its whole executable: turn it off to iterate on a test.
# The sources keep their helpers in tests/harness/ or under distinct names so that they can share
# one translation unit.
option(SCPACK_TESTS_ONE_TU "Compile each test executable's sources as one translation unit" ON)
function(scpack_test_one_tu target)
  if(SCPACK_TESTS_ONE_TU)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
endfunction()

# Tests of the backend-free core (geometry, box, evaluators): one executable.
set(SCPACK_CORE_TESTS
  test_geometry.cpp
  test_two_point_rule.cpp
  test_box.cpp
  test_shape.cpp
  test_backend_contract.cpp
  test_collapse.cpp
  test_minimizer_params.cpp
  test_pressure_search.cpp
  test_stiffness.cpp
  test_spectrum.cpp
)
# Tests that run the engine: built once per enabled backend.
set(SCPACK_BACKEND_TESTS
  test_minimize.cpp
  test_stability.cpp
  test_forces.cpp
  test_neighbors.cpp
  test_pressure.cpp
  test_two_point_engine.cpp
  test_exact_geometry.cpp
  test_response.cpp
  test_pressure_target.cpp
  test_rule_dispatch.cpp
)
# Backend tests that need Eigen (the fits): host compilers only (omp, thrust-omp).
set(host_only_srcs test_moduli.cpp test_hessian_response.cpp test_zero_modes.cpp test_segment_cells.cpp)
include(${PROJECT_SOURCE_DIR}/cmake/scpack_eigen.cmake)

foreach(src IN LISTS SCPACK_CORE_TESTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
    list(APPEND core_srcs ${src})
  endif()
endforeach()
foreach(src IN LISTS SCPACK_BACKEND_TESTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
    list(APPEND backend_srcs ${src})
  endif()
endforeach()

add_executable(scpack_tests_core ${core_srcs} ${SCPACK_CATCH_MAIN_SRC})
target_link_libraries(scpack_tests_core PRIVATE scpack::scpack scpack_eigen ${SCPACK_CATCH_MAIN})
target_include_directories(scpack_tests_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME core COMMAND scpack_tests_core)

add_executable(scpack_tests_omp ${backend_srcs} ${host_only_srcs} ${SCPACK_CATCH_MAIN_SRC})
target_link_libraries(scpack_tests_omp PRIVATE scpack::scpack scpack_eigen ${SCPACK_CATCH_MAIN})
target_include_directories(scpack_tests_omp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
scpack_test_one_tu(scpack_tests_omp)
# The OpenMP backend at 1 and 2 threads (results must not depend on it). The slowest cases
# (single precision near jamming, 52 s at 1 thread here; the near-parallel stall, 24 s; the
# pressure ladder, 53 s at 2 threads) run at 2 threads and on Thrust-OMP only, to keep CI short.
add_test(NAME omp_1thread COMMAND scpack_tests_omp "~single precision*" "~near-parallel contacts*" "~[ladder]")
set_tests_properties(omp_1thread PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME omp_2threads COMMAND scpack_tests_omp)
# Short spins: libgomp's default spin at every barrier beside another test (ctest -j) costs
# whole time slices per parallel region (docs/sc_jam.md, Threads); it is read at start-up.
# PROCESSORS 2: `ctest -j` runs it on two cores of its own (two of these side by side on two
# cores took 8x as long; RESULTS.md, "CI's time") while the one-thread tests share the cores
set_tests_properties(omp_2threads PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;GOMP_SPINCOUNT=1000" PROCESSORS 2)

# The soak (benchmarks/bench_soak.cpp, issue 17) at a tiny scene: 20 packings back to back in
# one process, one thread; after the warm-up the heap in use must not change by a byte (glibc's
# per-thread cache off: it holds freed chunks as in use) and the resident set by 1 MiB. ~5 s.
add_executable(scpack_soak ${PROJECT_SOURCE_DIR}/benchmarks/bench_soak.cpp)
target_link_libraries(scpack_soak PRIVATE scpack::scpack)
add_test(NAME soak COMMAND scpack_soak 20 64 1 0.75 ${CMAKE_CURRENT_BINARY_DIR}/soak.jsonl large_fraction=0 threads=1
                           heap_limit_kib=0)
set_tests_properties(soak PROPERTIES LABELS soak TIMEOUT 60
                     ENVIRONMENT "OMP_NUM_THREADS=1;GLIBC_TUNABLES=glibc.malloc.tcache_count=0")

# Thrust against the OpenMP backend: only in the Thrust executables.
set(thrust_only_srcs test_cross_backend.cpp)

if(TARGET scpack_thrust_omp)
  add_executable(scpack_tests_thrust_omp ${backend_srcs} ${thrust_only_srcs} ${host_only_srcs} ${SCPACK_CATCH_MAIN_SRC})
  target_link_libraries(scpack_tests_thrust_omp PRIVATE scpack_thrust_omp scpack_eigen ${SCPACK_CATCH_MAIN})
  target_include_directories(scpack_tests_thrust_omp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  scpack_test_one_tu(scpack_tests_thrust_omp)
  target_compile_definitions(scpack_tests_thrust_omp PRIVATE SCPACK_TEST_BACKEND_THRUST)
  add_test(NAME thrust_omp COMMAND scpack_tests_thrust_omp)
  set_tests_properties(thrust_omp PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;GOMP_SPINCOUNT=1000" PROCESSORS 2)
endif()

if(TARGET scpack_thrust_cuda)
  # the same test sources, compiled by nvcc: one generated .cu per source, or one for them all
  # (SCPACK_TESTS_ONE_TU; written here, since CMake's own unity build does not cover CUDA in
  # every version we build with)
  set(all_cu "")
  foreach(src IN LISTS backend_srcs thrust_only_srcs)
    get_filename_component(stem ${src} NAME_WE)
    set(cu ${CMAKE_CURRENT_BINARY_DIR}/cuda/${stem}.cu)
    file(CONFIGURE OUTPUT ${cu} CONTENT "#include \"${CMAKE_CURRENT_SOURCE_DIR}/${src}\"\n")
    string(APPEND all_cu "#include \"${CMAKE_CURRENT_SOURCE_DIR}/${src}\"\n")
    list(APPEND cuda_srcs ${cu})
  endforeach()
  if(SCPACK_TESTS_ONE_TU)
    set(cuda_srcs ${CMAKE_CURRENT_BINARY_DIR}/cuda/all_tests.cu)
    file(CONFIGURE OUTPUT ${cuda_srcs} CONTENT "${all_cu}")
  endif()
  add_executable(scpack_tests_cuda ${cuda_srcs} ${SCPACK_CATCH_MAIN_SRC})
  target_link_libraries(scpack_tests_cuda PRIVATE scpack_thrust_cuda ${SCPACK_CATCH_MAIN})
  target_include_directories(scpack_tests_cuda PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(scpack_tests_cuda PRIVATE SCPACK_TEST_BACKEND_THRUST)
  add_test(NAME cuda COMMAND scpack_tests_cuda)
  set_tests_properties(cuda PROPERTIES LABELS gpu)
endif()

# end-to-end tests of the tools (sc_jam): their own CMakeLists
if(SCPACK_ENABLE_TOOLS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/CMakeLists.txt)
  add_subdirectory(tools)
endif()

# sc_analyze on hand-made, planted and bad files, and on sc_jam's output
if(SCPACK_ENABLE_TOOLS)
  add_subdirectory(analyze)
endif()

# the top-level README's commands, run as written (tests/docs/, docs/testing.md)
if(SCPACK_ENABLE_TOOLS)
  add_subdirectory(docs)
endif()

# The small campaign's CI-sized variant end to end (signac-flow): init, run, interrupt, resume,
# sc_analyze, figures, and a check that the plotted numbers are the analysed ones. Needs the
# venv of scripts/bootstrap.sh (.venv); exit 77 (skipped) without it.
if(SCPACK_ENABLE_TOOLS)
  add_test(NAME campaign_tiny
    COMMAND bash ${PROJECT_SOURCE_DIR}/campaigns/small/ci_test.sh $<TARGET_FILE:sc_jam> $<TARGET_FILE:sc_analyze>)
  set_tests_properties(campaign_tiny PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS campaign)
endif()
