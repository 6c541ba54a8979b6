#pragma once
// One undamped FIRE step as data: the functors of its passes, in order. Minimizer::step()
// launches them one backend call each (launch_step below); a backend may instead run many
// steps of the same program inside one kernel (the CUDA backend's persistent steps,
// backends/scpack/backends/thrust.hpp), and must then give what the launches give:
//
//   1. drift(i)                                  for i < n
//   2. if (*flag & mask):  bin(i) for i < n,  sort(t) for t < slots,  build(i, tile) for i < n
//   3. forces: a grouped functor (partial / combine / finish, kernels/pair_forces.hpp), i < n
//   4. *out = the op-sum of init and terms(i) over i < n;  then(0)
//
// with every pass complete before the next one starts. The order of the sum in 4 is the
// backend's (CUDA: chunks, then the chunk totals in chunk order); a backend that runs the
// program must sum in the order its launches do, or trajectories part by round-off. terms(i) may read what forces wrote
// for index i. The passes check the flag themselves (they return at once without a
// rebuild), so running step 2 unconditionally is also correct, only slower.
#include <cstddef>
#include <type_traits>

namespace scpack::minimize
{

template <class Drift, class Bin, class Sort, class Build, class Forces, class Terms, class T, class Op, class Then>
struct StepProgram
{
    using Sum = T;
    std::size_t n;      // rods
    std::size_t slots;  // cells x cell capacity: the indices of `sort`
    int build_lanes;    // the neighbour build's natural tile width (for_each_tiled's hint)
    int const* flag;    // device word whose `mask` bits ask for the neighbour rebuild
    int mask;
    Drift drift;
    Bin bin;
    Sort sort;
    Build build;
    Forces forces;
    Terms terms;
    T init; // the identity of op
    Op op;
    T* out;
    Then then;
};

// Whether a backend has run_program_steps(count, key, program, step): it says so with a
// member type `runs_step_programs` (the CUDA sources are C++17, so no requires-expression).
template <class Backend, class = void> struct runs_step_programs : std::false_type
{
};
template <class Backend>
struct runs_step_programs<Backend, std::void_t<typename Backend::runs_step_programs>> : std::true_type
{
};

// The program as one backend launch per pass (what every backend can do).
template <class Backend, class P> void launch_step(Backend const& be, P const& p)
{
    be.for_each(p.n, p.drift);
    be.run_if(p.flag, p.mask, [&] {
        be.for_each(p.n, p.bin);
        be.for_each(p.slots, p.sort);
        be.for_each_tiled(p.n, p.build_lanes, p.build);
    });
    be.for_each_grouped_reduce_then(p.n, p.forces, p.terms, p.init, p.op, p.out, p.then);
}

} // namespace scpack::minimize
