#pragma once
// OmpThreadScope: the thread count of one launch of the Thrust backend on the OpenMP device
// system (nothing to do on CUDA).

#include <thrust/detail/config.h>

#if THRUST_DEVICE_SYSTEM != THRUST_DEVICE_SYSTEM_CUDA
#include <omp.h>
#endif
#include "scpack/backends/thrust/system_namespace.hpp"

namespace scpack::backends
{
SCPACK_THRUST_SYSTEM_BEGIN // the struct differs by system: one name each

#if THRUST_DEVICE_SYSTEM == THRUST_DEVICE_SYSTEM_CUDA
// No OpenMP loops on CUDA: nothing to scope.
struct OmpThreadScope
{
    explicit OmpThreadScope(int) {}
};
#else
// Thrust's omp::par has no thread-count knob: its loops are plain `omp parallel for`, which
// take the calling thread's nthreads ICV (OMP_NUM_THREADS, omp_set_num_threads). Each launch
// sets it to the backend's count for its own duration, so the count holds without changing
// what other OpenMP code in the process sees (another backend with other threads, say).
class OmpThreadScope
{
  public:
    explicit OmpThreadScope(int threads) : saved_(omp_get_max_threads()) { omp_set_num_threads(threads); }
    ~OmpThreadScope() { omp_set_num_threads(saved_); }
    OmpThreadScope(OmpThreadScope const&) = delete;
    OmpThreadScope& operator=(OmpThreadScope const&) = delete;

  private:
    int saved_;
};
#endif

SCPACK_THRUST_SYSTEM_END
} // namespace scpack::backends
