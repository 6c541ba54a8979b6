#pragma once
// The two atomic operations the neighbour build needs, written once for device and host.
// Device code uses CUDA's atomics; host code (OpenMP, Thrust-OMP) the GCC/Clang builtins.

#include "scpack/core/macros.hpp"

namespace scpack
{

SCPACK_INLINE int atomic_fetch_add(int* p, int v)
{
#if defined(__CUDA_ARCH__)
    return atomicAdd(p, v);
#else
    return __atomic_fetch_add(p, v, __ATOMIC_RELAXED);
#endif
}

SCPACK_INLINE void atomic_fetch_or(int* p, int v)
{
#if defined(__CUDA_ARCH__)
    atomicOr(p, v);
#else
    __atomic_fetch_or(p, v, __ATOMIC_RELAXED);
#endif
}

} // namespace scpack

namespace scpack
{

SCPACK_INLINE void atomic_fetch_and(int* p, int v)
{
#if defined(__CUDA_ARCH__)
    atomicAnd(p, v);
#else
    __atomic_fetch_and(p, v, __ATOMIC_RELAXED);
#endif
}

} // namespace scpack
