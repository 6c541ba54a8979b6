// The backend a benchmark driver is built for, and the device memory it holds. One source file
// becomes up to three executables (benchmarks/CMakeLists.txt, scpack_bench_on_backends): the
// OpenMP backend by default, the Thrust backend with SCPACK_BENCH_THRUST (on Thrust's OpenMP
// device system, or on CUDA when nvcc compiles it).
#pragma once

#include <cstddef>

#if defined(SCPACK_BENCH_THRUST)
#include "scpack/backends/thrust.hpp"
using Backend = scpack::backends::Thrust;
#else
#include "scpack/backends/openmp.hpp"
using Backend = scpack::backends::OpenMP;
#endif

#if defined(__CUDACC__)
#include <cuda_runtime.h>
#endif

namespace bench
{
// Device memory in use on the current GPU (cudaMemGetInfo: total - free) in bytes; -1 where
// there is no device (the CPU builds), so a caller can print null rather than a made-up 0.
inline long long device_used_bytes()
{
#if defined(__CUDACC__)
    std::size_t free_b = 0, total_b = 0;
    if (cudaMemGetInfo(&free_b, &total_b) != cudaSuccess)
        return -1;
    return static_cast<long long>(total_b - free_b);
#else
    return -1;
#endif
}
} // namespace bench
