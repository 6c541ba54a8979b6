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
