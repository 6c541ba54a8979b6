#pragma once
// OpenMP backend: host memory, `#pragma omp parallel for` launches.
//
// The reference implementation of the Backend interface that Minimizer uses. Reductions are
// deterministic whatever the thread count: the index range is cut into fixed chunks, each
// chunk is reduced in order, and the chunk results are combined in order on one thread.

#include "scpack/backends/backend_concept.hpp"
#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace scpack::backends
{

class OpenMP
{
  public:
    template <class T> using vector = std::vector<T>;

    // threads <= 0: OpenMP's default (OMP_NUM_THREADS or the core count)
    explicit OpenMP(int threads = 0) : threads_(threads > 0 ? threads : omp_get_max_threads()) {}

    // Neighbour lists are built on the host from sub-segment cells (neighbor/segment_cells.hpp),
    // not by the device passes.
    static constexpr bool host_segment_lists = true;

    static std::string name() { return "omp"; }
    std::string device() const { return "cpu (" + std::to_string(threads_) + " OpenMP threads)"; }
    int threads() const { return threads_; }

    template <class T> static T* data(vector<T>& v) { return v.data(); }
    template <class T> static T const* data(vector<T> const& v) { return v.data(); }
    template <class T> static std::size_t size(vector<T> const& v) { return v.size(); }
    template <class T> static void resize(vector<T>& v, std::size_t n) { v.resize(n); }
    template <class T> static void upload(std::vector<T> const& src, vector<T>& dst) { dst = src; }
    template <class T> static void download(vector<T> const& src, std::vector<T>& dst) { dst = src; }
    template <class T> static void copy(vector<T> const& src, vector<T>& dst) { dst = src; }
    template <class T> static T read(T const* p) { return *p; }
    template <class T> static void write(T* p, T const& v) { *p = v; }
    static void synchronize() {}

    template <class F> void for_each(std::size_t n, F const& f) const
    {
        static_assert(launchable_v<F>, "a functor run by a backend must be trivially copyable");
        long long const m = static_cast<long long>(n);
        if (m == 1)
        {
            f(0);
            return;
        }
#pragma omp parallel for schedule(static) num_threads(threads_)
        for (long long i = 0; i < m; ++i)
            f(int(i));
    }

    // A grouped functor (partial/combine/finish) run with one thread per index.
    template <class F> void for_each_grouped(std::size_t n, F const& f) const { for_each(n, f); }

    // A tiled functor (core/tile.hpp) run with a one-thread tile per index.
    template <class F> void for_each_tiled(std::size_t n, int /*lanes_hint*/, F const& f) const { for_each(n, f); }

    template <class T, class F, class Op>
    void transform_reduce_into(std::size_t n, F const& f, T init, Op const& op, T* out) const
    {
        static_assert(launchable_v<F> && launchable_v<Op>, "a functor run by a backend must be trivially copyable");
        constexpr std::size_t chunk = 2048;
        std::size_t const chunks = (n + chunk - 1) / chunk;
        partial_.resize(chunks * sizeof(T));
        T* part = reinterpret_cast<T*>(partial_.data());
        long long const mc = static_cast<long long>(chunks);
#pragma omp parallel for schedule(static) num_threads(threads_)
        for (long long c = 0; c < mc; ++c)
        {
            std::size_t const lo = std::size_t(c) * chunk, hi = std::min(n, lo + chunk);
            T acc = f(int(lo));
            for (std::size_t i = lo + 1; i < hi; ++i)
                acc = op(acc, f(int(i)));
            part[c] = acc;
        }
        T acc = init;
        for (std::size_t c = 0; c < chunks; ++c)
            acc = op(acc, part[c]);
        *out = acc;
    }

    // The reduction, then then(0) (the CUDA backend fuses the two into one kernel).
    template <class T, class F, class Op, class Then>
    void transform_reduce_then(std::size_t n, F const& f, T init, Op const& op, T* out, Then const& then) const
    {
        static_assert(launchable_v<Then>, "a functor run by a backend must be trivially copyable");
        transform_reduce_into(n, f, init, op, out);
        then(0);
    }

    // The grouped pass, then the reduction (the CUDA backend fuses all three into one kernel).
    template <class F, class G, class T, class Op, class Then>
    void for_each_grouped_reduce_then(std::size_t n, F const& f, G const& g, T init, Op const& op, T* out,
                                      Then const& then) const
    {
        for_each_grouped(n, f);
        transform_reduce_then(n, g, init, op, out, then);
    }

    // Launches that only matter when (*flag & mask) != 0 and check it themselves: on the host
    // they simply run (the CUDA backend can skip them inside a graph).
    template <class Body> void run_if(int const* /*flag*/, int /*mask*/, Body const& body) const { body(); }

    // A batch of identical steps: on the host simply a loop.
    template <class Step> void run_steps(int count, std::uint64_t /*generation*/, Step const& step) const
    {
        for (int k = 0; k < count; ++k)
            step();
    }

  private:
    int threads_;
    mutable std::vector<unsigned char> partial_;
};

SCPACK_CHECK_BACKEND(OpenMP);

} // namespace scpack::backends
