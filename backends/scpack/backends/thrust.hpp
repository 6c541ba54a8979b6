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

#include "scpack/backends/backend_concept.hpp"
#include <thrust/copy.h>
#include <thrust/device_vector.h>
#include <thrust/execution_policy.h>
#include <thrust/for_each.h>
#include <thrust/iterator/counting_iterator.h>
#include <thrust/iterator/transform_iterator.h>
#include <thrust/transform_reduce.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "scpack/core/error.hpp"

#if THRUST_DEVICE_SYSTEM == THRUST_DEVICE_SYSTEM_CUDA
#include <cuda_runtime.h>
#define SCPACK_THRUST_CUDA 1
#else
#include <omp.h>
#include <thrust/system/omp/execution_policy.h>
#define SCPACK_THRUST_CUDA 0
#endif

#if SCPACK_THRUST_CUDA
#include "scpack/backends/thrust/cuda_graphs.hpp"
#include "scpack/backends/thrust/cuda_kernels.hpp"
#include "scpack/backends/thrust/cuda_launches.hpp"
#include "scpack/backends/thrust/cuda_resources.hpp"
#endif
#include "scpack/backends/thrust/omp_thread_scope.hpp"
#include "scpack/backends/thrust/system_namespace.hpp"

namespace scpack::backends
{
SCPACK_THRUST_SYSTEM_BEGIN // thrust_cuda or thrust_omp (system_namespace.hpp says why)

class Thrust
{
  public:
    template <class T> using vector = thrust::device_vector<T>;

    // threads: OpenMP threads of every launch of the OMP device system; <= 0: OpenMP's
    // default (OMP_NUM_THREADS, else the core count). Ignored on CUDA.
    // use_graphs: capture each batch of steps in a CUDA graph (CUDA only).
    // Throws scpack::Error on CUDA when no GPU is visible.
    explicit Thrust(int threads = 0, bool use_graphs = true) : res_(std::make_shared<Resources>())
    {
#if SCPACK_THRUST_CUDA
        (void)threads;
        require_cuda_device();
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
        [[maybe_unused]] auto const scope = thread_scope();
        v.resize(n);
    }
    template <class T> void upload(std::vector<T> const& src, vector<T>& dst) const
    {
        synchronize();
        [[maybe_unused]] auto const scope = thread_scope();
        dst = src;
    }
    template <class T> void download(vector<T> const& src, std::vector<T>& dst) const
    {
        synchronize();
        [[maybe_unused]] auto const scope = thread_scope();
        dst.resize(src.size());
        thrust::copy(src.begin(), src.end(), dst.begin());
    }
    template <class T> void copy(vector<T> const& src, vector<T>& dst) const
    {
        if (dst.size() != src.size())
            resize(dst, src.size());
        [[maybe_unused]] auto const scope = thread_scope();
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
        static_assert(launchable_v<F>, "a functor run by a backend must be trivially copyable");
#if SCPACK_THRUST_CUDA
        if (!res_->thrust_for_each)
            return detail::launch_for_each(*res_, n, f);
#endif
        [[maybe_unused]] auto const scope = thread_scope();
        thrust::for_each_n(policy(), thrust::counting_iterator<int>(0), static_cast<long long>(n), f);
    }

    // for_each through Thrust's for_each_n (CUB's two indices per thread) instead of one
    // thread per index (CUDA; off by default, for comparison).
    void set_thrust_for_each(bool on)
    {
#if SCPACK_THRUST_CUDA
        detail::set_graph_option(*res_, &Resources::thrust_for_each, on);
#else
        (void)on;
#endif
    }

    // Grouped functor (partial/combine/finish): on CUDA a tile of group_size threads per index.
    template <class F> void for_each_grouped(std::size_t n, F const& f) const
    {
        static_assert(launchable_v<F>, "a functor run by a backend must be trivially copyable");
#if SCPACK_THRUST_CUDA
        detail::launch_grouped(*res_, n, f);
#else
        for_each(n, f);
#endif
    }

    // Tiled functor (core/tile.hpp). On CUDA a tile of 4..32 threads per index: lanes_hint
    // (the functor's natural width, a power of two) raised until the launch fills the GPU.
    template <class F> void for_each_tiled(std::size_t n, int lanes_hint, F const& f) const
    {
        static_assert(launchable_v<F>, "a functor run by a backend must be trivially copyable");
#if SCPACK_THRUST_CUDA
        if (n == 0)
            return;
        if (res_->tile_lanes == 1)
        {
            for_each(n, f); // one thread per index (for comparison)
            return;
        }
        detail::launch_tiled(*res_, n, lanes_hint, f);
#else
        (void)lanes_hint;
        for_each(n, f);
#endif
    }

    // Lanes per index in tiled kernels (CUDA): 0 = automatic, 1 = one thread per index, or
    // 4, 8, 16, 32 fixed.
    void set_tile_lanes(int g)
    {
#if SCPACK_THRUST_CUDA
        if (g != 0 && g != 1 && g != 4 && g != 8 && g != 16 && g != 32)
            throw std::invalid_argument("scpack::backends::Thrust: tile lanes must be 0, 1, 4, 8, 16 or 32");
        res_->tile_lanes = g;
#else
        (void)g;
#endif
    }

    // Threads per rod in grouped kernels (CUDA): 1, 2, 4, 8, 16 or 32.
    void set_group_size(int g)
    {
        if (g != 1 && g != 2 && g != 4 && g != 8 && g != 16 && g != 32)
            throw std::invalid_argument("scpack::backends::Thrust: group size must be 1, 2, 4, 8, 16 or 32");
#if SCPACK_THRUST_CUDA
        res_->group_size = g;
#else
        (void)g;
#endif
    }

    template <class T, class F, class Op>
    void transform_reduce_into(std::size_t n, F const& f, T init, Op const& op, T* out) const
    {
        static_assert(launchable_v<F> && launchable_v<Op>, "a functor run by a backend must be trivially copyable");
#if SCPACK_THRUST_CUDA
        detail::cub_reduce_into(*res_, n, f, init, op, out);
#else
        [[maybe_unused]] auto const scope = thread_scope();
        *out = thrust::transform_reduce(policy(), thrust::counting_iterator<int>(0),
                                        thrust::counting_iterator<int>(static_cast<int>(n)), f, init, op);
#endif
    }

    // transform_reduce_into(), then then(0) on one thread once *out is written. On CUDA one
    // kernel (detail::reduce_then_kernel); elsewhere the reduction and a one-index launch.
    // `init` must be the identity of `op` (every block starts from it).
    template <class T, class F, class Op, class Then>
    void transform_reduce_then(std::size_t n, F const& f, T init, Op const& op, T* out, Then const& then) const
    {
        static_assert(launchable_v<F> && launchable_v<Op> && launchable_v<Then>,
                      "a functor run by a backend must be trivially copyable");
#if SCPACK_THRUST_CUDA
        if (res_->fuse_reductions)
            return detail::launch_reduce_then(*res_, n, f, init, op, out, then);
#endif
        transform_reduce_into(n, f, init, op, out);
        for_each(1, then);
    }

    // for_each_grouped(n, f), then transform_reduce_then(n, g, ...), where g(i) may read what
    // f.finish(i) wrote for index i: the two launches.
    template <class F, class G, class T, class Op, class Then>
    void for_each_grouped_reduce_then(std::size_t n, F const& f, G const& g, T init, Op const& op, T* out,
                                      Then const& then) const
    {
        for_each_grouped(n, f);
        transform_reduce_then(n, g, init, op, out, then);
    }

    // Fuse reduction and decision into one kernel (CUDA; default on; off for comparison).
    void set_fuse_reductions(bool on)
    {
#if SCPACK_THRUST_CUDA
        res_->fuse_reductions = on;
#else
        (void)on;
#endif
    }

    // Launches (`body`) that only matter when (*flag & mask) != 0 and check it themselves:
    // launched as they are (the body's kernels return at once without a rebuild).
    template <class Body> void run_if(int const* flag, int mask, Body const& body) const
    {
        (void)flag;
        (void)mask;
        body();
    }

    // A batch of `count` identical steps: on CUDA captured in graphs and replayed
    // (thrust/cuda_graphs.hpp), elsewhere a loop.
    template <class Step> void run_steps(int count, std::uint64_t generation, Step const& step) const
    {
#if SCPACK_THRUST_CUDA
        detail::run_steps_in_graphs(*res_, count, generation, step);
#else
        (void)generation;
        for (int k = 0; k < count; ++k)
            step();
#endif
    }

  private:
    // Shared by copies of the backend (the Minimizer holds one by value).
#if SCPACK_THRUST_CUDA
    using Resources = detail::CudaResources;
#else
    struct Resources
    {
    };
#endif

    // Held for the duration of each launch that may reach an OpenMP loop (see OmpThreadScope).
    OmpThreadScope thread_scope() const { return OmpThreadScope(threads()); }

    std::shared_ptr<Resources> res_;
#if !SCPACK_THRUST_CUDA
    int threads_ = 1;
#endif
};

SCPACK_CHECK_BACKEND(Thrust);

SCPACK_THRUST_SYSTEM_END
} // namespace scpack::backends
