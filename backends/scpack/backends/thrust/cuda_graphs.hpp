#pragma once
// The CUDA build of the Thrust backend's batches of steps (nvcc only): a batch of `count`
// identical steps is captured once per (generation, count) into a CUDA graph and replayed.
// `generation` changes whenever buffers or the box change, since the graph holds the kernels'
// arguments by value.

#include <cuda_runtime.h>

#include <cstdint>

#include "scpack/backends/thrust/cuda_kernels.hpp" // cuda_check
#include "scpack/backends/thrust/cuda_resources.hpp"

namespace scpack::backends::detail
{

template <class Step> void run_steps_in_graphs(CudaResources& res, int count, std::uint64_t generation, Step const& step)
{
    if (!res.use_graphs || count < 2)
    {
        for (int k = 0; k < count; ++k)
            step();
        return;
    }
    if (generation != res.graph_generation)
    {
        res.clear_graphs();
        res.graph_generation = generation;
    }
    auto found = res.graphs.find(count);
    if (found == res.graphs.end())
    {
        step(); // one uncaptured step first: sizes every temporary buffer
        --count;
        if (count < 2)
        {
            for (int k = 0; k < count; ++k)
                step();
            return;
        }
        found = res.graphs.find(count);
    }
    if (found == res.graphs.end())
    {
        cudaGraph_t graph;
        cudaGraphExec_t exec;
        cuda_check(cudaStreamBeginCapture(res.stream, cudaStreamCaptureModeThreadLocal), "begin capture");
        res.capturing = true;
        for (int k = 0; k < count; ++k)
            step();
        res.capturing = false;
        cuda_check(cudaStreamEndCapture(res.stream, &graph), "end capture");
        cuda_check(cudaGraphInstantiate(&exec, graph, 0), "graph instantiate");
        cudaGraphDestroy(graph);
        found = res.graphs.emplace(count, exec).first;
    }
    cuda_check(cudaGraphLaunch(found->second, res.stream), "graph launch");
}

// Set a switch that changes which kernels a step launches: cached graphs were captured the
// other way, so they go when it changes.
inline void set_graph_option(CudaResources& res, bool CudaResources::*option, bool on)
{
    if (res.*option != on)
        res.clear_graphs();
    res.*option = on;
}

} // namespace scpack::backends::detail
