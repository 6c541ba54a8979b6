#pragma once
// The contract between Minimizer and an execution backend, checked at compile time
// (static_assert in minimize/minimizer.hpp and at the end of each backend's header).
// openmp.hpp is the reference implementation; the CUDA/Thrust one is thrust.hpp.
//
// A backend owns buffers and runs functors over indices; it knows no physics:
//   vector<T>, data, size, resize, upload/download (host <-> backend), copy, read/write one
//   element; for_each(n, f) runs f(i) for i < n; transform_reduce_into(n, f, init, op, out)
//   reduces f(i) with op into *out (on the backend); run_if(flag, mask, body) runs body when
//   (*flag & mask) may be set (a backend may run it always: the body checks the flag itself);
//   run_steps(count, generation, step) runs step() count times (a backend may capture and
//   replay them while `generation` is unchanged); name(), device(), threads().
// The grouped and tiled launches (for_each_grouped, for_each_tiled,
// for_each_grouped_reduce_then, transform_reduce_then) take functors with a richer interface
// (kernels/pair_forces.hpp, core/tile.hpp); their use in Minimizer checks them.
// Every functor a backend runs must be trivially copyable: it is copied to the device by value.
// Optional: `static constexpr bool host_segment_lists = true` makes the Verlet list build on the
// host from sub-segment cells (neighbor/segment_cells.hpp; the OpenMP backend) instead of by the
// device passes (the Thrust backend, CUDA or OpenMP system): the same neighbours, in ascending
// order instead of stencil order. Both evaluate the full list (every pair from both sides).

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace scpack::backends
{

namespace contract
{
// Stand-ins for the functors the contract is stated with (declared only: never run).
struct IndexFn
{
    void operator()(int) const;
};
struct ValueFn
{
    double operator()(int) const;
};
struct Plus
{
    double operator()(double, double) const;
};
struct Body
{
    void operator()() const;
};
} // namespace contract

// Every compiler of the build is C++20, nvcc included (cmake/scpack_thrust.cmake), so the
// concept is checked for OpenMP, Thrust on its OpenMP device system and Thrust on CUDA (the
// Thrust test executables assert SCPACK_HAVE_BACKEND_CONCEPT). SCPACK_CHECK_BACKEND is a no-op
// only for a consumer that compiles the headers without concepts.
#if defined(__cpp_concepts) && __cpp_concepts >= 201907L
#define SCPACK_HAVE_BACKEND_CONCEPT 1
template <class B>
concept ExecutionBackend =
    std::copy_constructible<B> &&
    requires(B b, B const cb, typename B::template vector<double> v, typename B::template vector<double> const cv,
             std::vector<double> host, std::vector<double> const chost, double* p, double const* cp, std::size_t n,
             int const* flag, std::uint64_t generation) {
        { B::name() } -> std::convertible_to<std::string>;
        { cb.device() } -> std::convertible_to<std::string>;
        { cb.threads() } -> std::convertible_to<int>;
        { b.data(v) } -> std::same_as<double*>;
        { b.data(cv) } -> std::same_as<double const*>;
        { b.size(cv) } -> std::convertible_to<std::size_t>;
        b.resize(v, n);
        b.upload(chost, v);
        b.download(cv, host);
        b.copy(cv, v);
        { b.read(cp) } -> std::same_as<double>;
        b.write(p, 1.0);
        cb.for_each(n, contract::IndexFn{});
        cb.transform_reduce_into(n, contract::ValueFn{}, 0.0, contract::Plus{}, p);
        cb.run_if(flag, 1, contract::Body{});
        cb.run_steps(1, generation, contract::Body{});
    };
#define SCPACK_CHECK_BACKEND(B) \
    static_assert(::scpack::backends::ExecutionBackend<B>, #B " does not meet the backend contract (backend_concept.hpp)")
#else
#define SCPACK_CHECK_BACKEND(B) static_assert(true, "")
#endif

// For the launches: a functor must be trivially copyable (copied to the device by value).
template <class F> inline constexpr bool launchable_v = std::is_trivially_copyable_v<F>;

} // namespace scpack::backends
