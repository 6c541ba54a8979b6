#pragma once
// Thrust backend: the same functors as the OpenMP backend, launched through Thrust.
//
// One source, two builds:
//   * nvcc, THRUST_DEVICE_SYSTEM = CUDA: device memory, kernels on a private stream, the
//     per-step reduction through cub::DeviceReduce straight into device memory (no host
//     round trip), and a batch of steps captured once into a CUDA graph and replayed.
//   * g++, THRUST_DEVICE_SYSTEM = OMP: Thrust's OpenMP device system, so CI runs this very
//     code path on a CPU.
// The host sees device state only through read()/download(), i.e. at convergence checks.

#include <thrust/copy.h>
#include <thrust/device_vector.h>
#include <thrust/execution_policy.h>
#include <thrust/for_each.h>
#include <thrust/iterator/counting_iterator.h>
#include <thrust/iterator/transform_iterator.h>
#include <thrust/transform_reduce.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#if THRUST_DEVICE_SYSTEM == THRUST_DEVICE_SYSTEM_CUDA
#include <cub/device/device_reduce.cuh>
#include <cuda_runtime.h>
#define SCPACK_THRUST_CUDA 1
#else
#include <omp.h>
#include <thrust/system/omp/execution_policy.h>
#define SCPACK_THRUST_CUDA 0
#endif

namespace scpack::backends
{

#if SCPACK_THRUST_CUDA
namespace detail
{
// Shuffle a trivially copyable value down a tile, word by word.
template <class T> __device__ T shfl_down_pod(T const& v, int delta, int width)
{
    static_assert(sizeof(T) % 4 == 0, "shuffled partials must be a whole number of words");
    constexpr int words = int(sizeof(T) / 4);
    unsigned int w[words];
    memcpy(w, &v, sizeof(T));
#pragma unroll
    for (int k = 0; k < words; ++k)
        w[k] = __shfl_down_sync(0xffffffffu, w[k], delta, width);
    T out;
    memcpy(&out, w, sizeof(T));
    return out;
}

// One tile of G threads per index: partial sums, a tree reduction by shuffles (fixed order,
// so deterministic), and the tile's first lane finishes. Every thread of a warp reaches the
// shuffles: threads past the end only carry an empty partial.
template <int G, class F> __global__ void grouped_kernel(long long n, F f)
{
    long long const tid = static_cast<long long>(blockIdx.x) * blockDim.x + threadIdx.x;
    long long const i = tid / G;
    int const lane = int(tid % G);
    bool const active = i < n;
    typename F::Partial p{};
    if (active)
        p = f.partial(int(i), lane, G);
#pragma unroll
    for (int d = G / 2; d > 0; d /= 2)
        p = F::combine(p, shfl_down_pod(p, d, G));
    if (active && lane == 0)
        f.finish(int(i), p);
}
} // namespace detail

inline void cuda_check(cudaError_t e, char const* what)
{
    if (e != cudaSuccess)
        throw std::runtime_error(std::string("scpack::backends::Thrust: ") + what + ": " + cudaGetErrorString(e));
}
#endif

class Thrust
{
  public:
    template <class T> using vector = thrust::device_vector<T>;

    // threads: OpenMP threads of the OMP device system (ignored on CUDA).
    // use_graphs: capture each batch of steps in a CUDA graph (CUDA only).
    explicit Thrust(int threads = 0, bool use_graphs = true) : res_(std::make_shared<Resources>())
    {
#if SCPACK_THRUST_CUDA
        (void)threads;
        res_->use_graphs = use_graphs;
        cuda_check(cudaStreamCreate(&res_->stream), "cudaStreamCreate");
#else
        (void)use_graphs;
        threads_ = threads > 0 ? threads : omp_get_max_threads();
#endif
    }

    // Execution policy of every launch: the private stream, no implicit synchronisation.
    auto policy() const
    {
#if SCPACK_THRUST_CUDA
        return thrust::cuda::par_nosync.on(res_->stream);
#else
        return thrust::omp::par;
#endif
    }

    static std::string name() { return SCPACK_THRUST_CUDA ? "cuda" : "thrust-omp"; }

    std::string device() const
    {
#if SCPACK_THRUST_CUDA
        int dev = 0;
        cudaDeviceProp prop{};
        cuda_check(cudaGetDevice(&dev), "cudaGetDevice");
        cuda_check(cudaGetDeviceProperties(&prop, dev), "cudaGetDeviceProperties");
        return std::string(prop.name) + " (CUDA device " + std::to_string(dev) + ")";
#else
        return "cpu (" + std::to_string(threads_) + " OpenMP threads, Thrust OMP device system)";
#endif
    }
    int threads() const
    {
#if SCPACK_THRUST_CUDA
        return 1;
#else
        return threads_;
#endif
    }

    template <class T> static T* data(vector<T>& v) { return thrust::raw_pointer_cast(v.data()); }
    template <class T> static T const* data(vector<T> const& v) { return thrust::raw_pointer_cast(v.data()); }
    template <class T> static std::size_t size(vector<T> const& v) { return v.size(); }

    template <class T> void resize(vector<T>& v, std::size_t n) const
    {
        synchronize();
        v.resize(n);
    }
    template <class T> void upload(std::vector<T> const& src, vector<T>& dst) const
    {
        synchronize();
        dst = src;
    }
    template <class T> void download(vector<T> const& src, std::vector<T>& dst) const
    {
        synchronize();
        dst.resize(src.size());
        thrust::copy(src.begin(), src.end(), dst.begin());
    }
    template <class T> void copy(vector<T> const& src, vector<T>& dst) const
    {
        if (dst.size() != src.size())
            resize(dst, src.size());
        thrust::copy(policy(), src.begin(), src.end(), dst.begin());
    }

    template <class T> T read(T const* p) const
    {
#if SCPACK_THRUST_CUDA
        T v;
        cuda_check(cudaMemcpyAsync(&v, p, sizeof(T), cudaMemcpyDeviceToHost, res_->stream), "read");
        cuda_check(cudaStreamSynchronize(res_->stream), "read sync");
        return v;
#else
        return *p;
#endif
    }
    template <class T> void write(T* p, T const& v) const
    {
#if SCPACK_THRUST_CUDA
        T tmp = v;
        cuda_check(cudaMemcpyAsync(p, &tmp, sizeof(T), cudaMemcpyHostToDevice, res_->stream), "write");
        cuda_check(cudaStreamSynchronize(res_->stream), "write sync");
#else
        *p = v;
#endif
    }

    void synchronize() const
    {
#if SCPACK_THRUST_CUDA
        cuda_check(cudaStreamSynchronize(res_->stream), "cudaStreamSynchronize");
#endif
    }

    template <class F> void for_each(std::size_t n, F const& f) const
    {
        thrust::for_each_n(policy(), thrust::counting_iterator<int>(0), static_cast<long long>(n), f);
    }

    // Grouped functor (partial/combine/finish): on CUDA a tile of group_size threads per index.
    template <class F> void for_each_grouped(std::size_t n, F const& f) const
    {
#if SCPACK_THRUST_CUDA
        if (n == 0)
            return;
        int const g = res_->group_size;
        long long const threads = static_cast<long long>(n) * g;
        int const block = 256;
        unsigned const blocks = unsigned((threads + block - 1) / block);
        switch (g)
        {
        case 1: detail::grouped_kernel<1><<<blocks, block, 0, res_->stream>>>((long long)n, f); break;
        case 2: detail::grouped_kernel<2><<<blocks, block, 0, res_->stream>>>((long long)n, f); break;
        case 4: detail::grouped_kernel<4><<<blocks, block, 0, res_->stream>>>((long long)n, f); break;
        case 16: detail::grouped_kernel<16><<<blocks, block, 0, res_->stream>>>((long long)n, f); break;
        case 32: detail::grouped_kernel<32><<<blocks, block, 0, res_->stream>>>((long long)n, f); break;
        default: detail::grouped_kernel<8><<<blocks, block, 0, res_->stream>>>((long long)n, f); break;
        }
        cuda_check(cudaGetLastError(), "grouped kernel launch");
#else
        for_each(n, f);
#endif
    }

    // Threads per rod in grouped kernels (CUDA): 1, 2, 4, 8, 16 or 32.
    void set_group_size(int g)
    {
#if SCPACK_THRUST_CUDA
        res_->group_size = g;
#else
        (void)g;
#endif
    }

    template <class T, class F, class Op>
    void transform_reduce_into(std::size_t n, F const& f, T init, Op const& op, T* out) const
    {
#if SCPACK_THRUST_CUDA
        auto it = thrust::make_transform_iterator(thrust::counting_iterator<int>(0), f);
        std::size_t bytes = 0;
        cuda_check(cub::DeviceReduce::Reduce(nullptr, bytes, it, out, static_cast<long long>(n), op, init,
                                             res_->stream),
                   "cub reduce (size)");
        if (bytes > res_->temp_bytes)
        {
            // never inside a graph capture: the first (uncaptured) call sizes the buffer
            if (res_->capturing)
                throw std::runtime_error("scpack::backends::Thrust: reduction buffer grew during graph capture");
            synchronize();
            if (res_->temp)
                cuda_check(cudaFree(res_->temp), "cudaFree");
            cuda_check(cudaMalloc(&res_->temp, bytes), "cudaMalloc");
            res_->temp_bytes = bytes;
        }
        cuda_check(cub::DeviceReduce::Reduce(res_->temp, bytes, it, out, static_cast<long long>(n), op, init,
                                             res_->stream),
                   "cub reduce");
#else
        *out = thrust::transform_reduce(policy(), thrust::counting_iterator<int>(0),
                                        thrust::counting_iterator<int>(static_cast<int>(n)), f, init, op);
#endif
    }

    // A batch of `count` identical steps. On CUDA the batch is captured once per
    // (generation, count) into a graph and replayed; `generation` changes whenever buffers or
    // the box change, since the graph holds the kernels' arguments by value.
    template <class Step> void run_steps(int count, std::uint64_t generation, Step const& step) const
    {
#if SCPACK_THRUST_CUDA
        if (!res_->use_graphs || count < 2)
        {
            for (int k = 0; k < count; ++k)
                step();
            return;
        }
        if (generation != res_->graph_generation)
        {
            res_->clear_graphs();
            res_->graph_generation = generation;
        }
        auto found = res_->graphs.find(count);
        if (found == res_->graphs.end())
        {
            step(); // one uncaptured step first: sizes every temporary buffer
            --count;
            if (count < 2)
            {
                for (int k = 0; k < count; ++k)
                    step();
                return;
            }
            found = res_->graphs.find(count);
        }
        if (found == res_->graphs.end())
        {
            cudaGraph_t graph;
            cudaGraphExec_t exec;
            cuda_check(cudaStreamBeginCapture(res_->stream, cudaStreamCaptureModeThreadLocal), "begin capture");
            res_->capturing = true;
            for (int k = 0; k < count; ++k)
                step();
            res_->capturing = false;
            cuda_check(cudaStreamEndCapture(res_->stream, &graph), "end capture");
            cuda_check(cudaGraphInstantiate(&exec, graph, 0), "graph instantiate");
            cudaGraphDestroy(graph);
            found = res_->graphs.emplace(count, exec).first;
        }
        cuda_check(cudaGraphLaunch(found->second, res_->stream), "graph launch");
#else
        (void)generation;
        for (int k = 0; k < count; ++k)
            step();
#endif
    }

  private:
    // Shared by copies of the backend (the Minimizer holds one by value).
    struct Resources
    {
#if SCPACK_THRUST_CUDA
        cudaStream_t stream = nullptr;
        void* temp = nullptr;
        std::size_t temp_bytes = 0;
        bool use_graphs = true;
        bool capturing = false;
        int group_size = 8;
        std::uint64_t graph_generation = ~std::uint64_t(0);
        std::map<int, cudaGraphExec_t> graphs;

        void clear_graphs()
        {
            for (auto& g : graphs)
                cudaGraphExecDestroy(g.second);
            graphs.clear();
        }
        ~Resources()
        {
            clear_graphs();
            if (temp)
                cudaFree(temp);
            if (stream)
                cudaStreamDestroy(stream);
        }
#endif
    };
    std::shared_ptr<Resources> res_;
#if !SCPACK_THRUST_CUDA
    int threads_ = 1;
#endif
};

} // namespace scpack::backends
