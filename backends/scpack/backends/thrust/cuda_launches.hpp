#pragma once
// The CUDA build of the Thrust backend's launches (nvcc only): how each kind of functor is put
// on the GPU (one thread per index, a tile or a group of threads per index, the reductions)
// on the backend's stream. thrust.hpp calls these; the kernels are in cuda_kernels.hpp.

#include <cub/device/device_reduce.cuh>
#include <cuda_runtime.h>
#include <thrust/iterator/counting_iterator.h>
#include <thrust/iterator/transform_iterator.h>

#include <algorithm>
#include <cstddef>
#include <utility>

#include "scpack/backends/thrust/cuda_kernels.hpp"
#include "scpack/backends/thrust/cuda_resources.hpp"

namespace scpack::backends::detail
{

// One thread per index.
template <class F> void launch_for_each(CudaResources& res, std::size_t n, F const& f)
{
    if (n == 0)
        return;
    long long const m = static_cast<long long>(n);
    unsigned const blocks = unsigned((m + kForEachBlock - 1) / kForEachBlock);
    for_each_kernel<<<blocks, kForEachBlock, 0, res.stream>>>(m, f);
    cuda_check(cudaGetLastError(), "for_each kernel launch");
}

// A grouped functor (partial/combine/finish) on a tile of res.group_size threads per index.
template <class F> void launch_grouped(CudaResources& res, std::size_t n, F const& f)
{
    if (n == 0)
        return;
    int const g = res.group_size;
    unsigned const blocks = blocks_for(n, g);
    with_width(g, [&](auto width) {
        grouped_kernel<decltype(width)::value><<<blocks, kBlock, 0, res.stream>>>((long long)n, f);
    });
    cuda_check(cudaGetLastError(), "grouped kernel launch");
}

// Lanes per index of a tiled launch: the hint (4..32) raised until the launch fills the GPU,
// unless set_tile_lanes fixed it.
inline int tile_width(CudaResources& res, std::size_t n, int lanes_hint)
{
    int g = lanes_hint < 4 ? 4 : (lanes_hint > 32 ? 32 : lanes_hint);
    while (g < 32 && static_cast<long long>(n) * g < res.resident_threads())
        g *= 2;
    if (res.tile_lanes > 1)
        g = res.tile_lanes;
    return g;
}

// A tiled functor (core/tile.hpp) on tile_width() lanes per index (res.tile_lanes != 1).
template <class F> void launch_tiled(CudaResources& res, std::size_t n, int lanes_hint, F const& f)
{
    if (n == 0)
        return;
    int const g = tile_width(res, n, lanes_hint);
    unsigned const blocks = blocks_for(n, g);
    with_width(g, [&](auto width) {
        tiled_kernel<decltype(width)::value><<<blocks, kBlock, 0, res.stream>>>((long long)n, f);
    });
    cuda_check(cudaGetLastError(), "tiled kernel launch");
}

// The reduction of f(i) with op into *out (device memory) by cub::DeviceReduce.
template <class T, class F, class Op>
void cub_reduce_into(CudaResources& res, std::size_t n, F const& f, T init, Op const& op, T* out)
{
    auto it = thrust::make_transform_iterator(thrust::counting_iterator<int>(0), f);
    std::size_t bytes = 0;
    cuda_check(cub::DeviceReduce::Reduce(nullptr, bytes, it, out, static_cast<long long>(n), op, init, res.stream),
               "cub reduce (size)");
    res.reserve(res.temp, res.temp_bytes, bytes);
    cuda_check(cub::DeviceReduce::Reduce(res.temp, bytes, it, out, static_cast<long long>(n), op, init, res.stream),
               "cub reduce");
}

// The one-kernel reduction's chunks: about two blocks per SM, each a whole number of
// block-widths (kReduceBlock) of indices.
inline std::pair<long long, unsigned> reduce_layout(CudaResources& res, std::size_t n)
{
    constexpr long long block = kReduceBlock;
    long long const m = static_cast<long long>(n);
    long long const max_blocks = std::max(1LL, res.resident_threads() / 1024);
    long long chunk = ((m + max_blocks - 1) / max_blocks + block - 1) / block * block;
    chunk = chunk < block ? block : chunk;
    return {chunk, unsigned(m > 0 ? (m + chunk - 1) / chunk : 1)};
}

// The reduction, then then(0) on one thread once *out is written, in one kernel
// (reduce_then_kernel; res.fuse_reductions).
template <class T, class F, class Op, class Then>
void launch_reduce_then(CudaResources& res, std::size_t n, F const& f, T init, Op const& op, T* out,
                        Then const& then)
{
    constexpr int block = kReduceBlock;
    long long const m = static_cast<long long>(n);
    auto const [chunk, blocks] = reduce_layout(res, n);
    std::size_t const bytes = std::size_t(blocks) * sizeof(T);
    res.reserve(res.partials, res.partial_bytes, bytes);
    reduce_then_kernel<block><<<blocks, block, 0, res.stream>>>(m, chunk, f, init, op, out, then,
                                                                static_cast<T*>(res.partials), res.ticket_word());
    cuda_check(cudaGetLastError(), "reduce-then kernel launch");
}

} // namespace scpack::backends::detail
