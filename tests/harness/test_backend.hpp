#pragma once
// The backend a test executable runs on, chosen by CMake (tests/CMakeLists.txt builds every
// backend-dependent test once per enabled backend: omp, thrust-omp, cuda).
#include <string>

#if defined(SCPACK_TEST_BACKEND_THRUST)
#include "scpack/backends/thrust.hpp"
using TestBackend = scpack::backends::Thrust;
inline TestBackend make_test_backend(int threads = 0) { return TestBackend(threads); }
#else
#include "scpack/backends/openmp.hpp"
using TestBackend = scpack::backends::OpenMP;
inline TestBackend make_test_backend(int threads = 0) { return TestBackend(threads); }
#endif

// Relative round-off to which per-rod forces and torques of two backends agree. The same
// compiler and summation order (OpenMP, Thrust-OMP): 1e-12. CUDA: nvcc contracts a*b+c into
// FMAs and the force tiles sum in another order, and the near-parallel closest-point solve
// amplifies rounding by up to 1/sin^2(theta); measured on an H100 (alpha 10, N 1024):
// 3.1e-12 (force) and 4.5e-12 (torque) of the largest -- the bound leaves a factor 10.
#if defined(__CUDACC__)
inline constexpr double kCrossBackendRoundoff = 5e-11;
#else
inline constexpr double kCrossBackendRoundoff = 1e-12;
#endif
