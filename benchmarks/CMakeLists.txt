# One driver source, one executable per backend: NAME_omp (OpenMP), NAME_thrust_omp (the Thrust
# backend on Thrust's OpenMP device system) and NAME_cuda (the same Thrust code compiled by nvcc,
# through a generated .cu that includes the source). bench_backend.hpp picks the backend from
# SCPACK_BENCH_THRUST. OMP_FLAGS: extra compile options for the OpenMP executable only.
function(scpack_bench_on_backends name src)
  cmake_parse_arguments(arg "" "" "OMP_FLAGS" ${ARGN})
  add_executable(${name}_omp ${src})
  target_link_libraries(${name}_omp PRIVATE scpack::scpack)
  if(arg_OMP_FLAGS)
    target_compile_options(${name}_omp PRIVATE ${arg_OMP_FLAGS})
  endif()
  if(TARGET scpack_thrust_omp)
    add_executable(${name}_thrust_omp ${src})
    target_link_libraries(${name}_thrust_omp PRIVATE scpack_thrust_omp)
    target_compile_definitions(${name}_thrust_omp PRIVATE SCPACK_BENCH_THRUST)
  endif()
  if(TARGET scpack_thrust_cuda)
    set(cu ${CMAKE_CURRENT_BINARY_DIR}/${name}_cuda.cu)
    file(CONFIGURE OUTPUT ${cu} CONTENT "#include \"${CMAKE_CURRENT_SOURCE_DIR}/${src}\"\n")
    add_executable(${name}_cuda ${cu})
    target_link_libraries(${name}_cuda PRIVATE scpack_thrust_cuda)
    target_compile_definitions(${name}_cuda PRIVATE SCPACK_BENCH_THRUST)
  endif()
endfunction()

# FIRE's time per step and the speed-accuracy study
scpack_bench_on_backends(bench_fire bench_fire.cpp OMP_FLAGS -march=native)
# the soak (issue 17): packings back to back in one process, host and device memory after each
scpack_bench_on_backends(bench_soak bench_soak.cpp)

# K and mu against the response tolerance and dgamma (Eigen for the fits)
include(${PROJECT_SOURCE_DIR}/cmake/scpack_eigen.cmake)
add_executable(bench_moduli_omp bench_moduli.cpp)
target_link_libraries(bench_moduli_omp PRIVATE scpack::scpack scpack_eigen)

# The linear response of one packing file: stiffness assembly, LU, solves, moduli and the Newton
# polish, timed (reads sc_jam's files: needs the tools)
if(TARGET sc_jam_front)
  add_executable(bench_hessian bench_hessian.cpp)
  target_link_libraries(bench_hessian PRIVATE sc_jam_front scpack_eigen)
endif()
