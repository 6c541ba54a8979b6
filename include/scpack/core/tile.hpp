#pragma once
// A "tile": the group of threads a backend gives one index of a tiled functor.
//
// Tiled functors (kernels/neighbor_kernels.hpp: BuildVerlet) are written once against this
// small interface and run with
//   * SerialTile (here): one thread, rank 0, size 1 -- the OpenMP backend and Thrust's OMP
//     device system;
//   * a CUDA cooperative-groups tile of 4..32 threads (backends/scpack/backends/thrust.hpp).
// Interface: rank() in [0, size()), size(), ballot(pred) -> bit r set iff lane r's pred is
// true. Every lane of a tile must reach every ballot() (uniform control flow per tile).

#include "scpack/core/macros.hpp"

namespace scpack
{

struct SerialTile
{
    SCPACK_INLINE int rank() const { return 0; }
    SCPACK_INLINE int size() const { return 1; }
    SCPACK_INLINE unsigned ballot(bool pred) const { return pred ? 1u : 0u; }
};

// Number of set bits of `mask` below bit `rank`: where lane `rank` writes in a compaction.
SCPACK_INLINE int bits_below(unsigned mask, int rank)
{
    unsigned const below = mask & ((1u << rank) - 1u);
#if defined(__CUDA_ARCH__)
    return __popc(below);
#else
    return __builtin_popcount(below);
#endif
}

SCPACK_INLINE int bit_count(unsigned mask)
{
#if defined(__CUDA_ARCH__)
    return __popc(mask);
#else
    return __builtin_popcount(mask);
#endif
}

} // namespace scpack
