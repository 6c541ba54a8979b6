#pragma once
// The atomic operations the neighbour build needs, written once for device and host.
// Device code (nvcc's device pass) uses CUDA's atomics; host code (OpenMP, Thrust-OMP, and
// nvcc's host pass) the GCC/Clang builtins, relaxed: only the counts matter, not an order.

#include "scpack/core/macros.hpp"

namespace scpack
{

#if defined(__CUDA_ARCH__)
SCPACK_INLINE int atomic_fetch_add(int* p, int v) { return atomicAdd(p, v); }
SCPACK_INLINE void atomic_fetch_or(int* p, int v) { atomicOr(p, v); }
SCPACK_INLINE void atomic_fetch_and(int* p, int v) { atomicAnd(p, v); }
#else
SCPACK_INLINE int atomic_fetch_add(int* p, int v) { return __atomic_fetch_add(p, v, __ATOMIC_RELAXED); }
SCPACK_INLINE void atomic_fetch_or(int* p, int v) { __atomic_fetch_or(p, v, __ATOMIC_RELAXED); }
SCPACK_INLINE void atomic_fetch_and(int* p, int v) { __atomic_fetch_and(p, v, __ATOMIC_RELAXED); }
#endif

} // namespace scpack
