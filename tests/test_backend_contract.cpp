// The backend contract (backends/scpack/backends/backend_concept.hpp) holds for the OpenMP
// backend and refuses a backend that lacks part of it: the concept checks something.
#include <cstdint>
#include <string>
#include <vector>

#include "catch_compat.hpp"
#include "scpack/backends/openmp.hpp"
#include "scpack/box/deformation.hpp"
#include "scpack/kernels/contact_tally.hpp"
#include "scpack/kernels/contacts.hpp"
#include "scpack/kernels/integrate.hpp"
#include "scpack/kernels/neighbor_kernels.hpp"
#include "scpack/kernels/pair_forces.hpp"
#include "scpack/kernels/reorder.hpp"

#if SCPACK_HAVE_BACKEND_CONCEPT
namespace
{
// The OpenMP backend's interface without read(): a Minimizer could not download a scalar.
struct NoRead
{
    template <class T> using vector = std::vector<T>;
    static std::string name() { return "no-read"; }
    std::string device() const { return ""; }
    int threads() const { return 1; }
    template <class T> static T* data(vector<T>& v) { return v.data(); }
    template <class T> static T const* data(vector<T> const& v) { return v.data(); }
    template <class T> static std::size_t size(vector<T> const& v) { return v.size(); }
    template <class T> static void resize(vector<T>& v, std::size_t n) { v.resize(n); }
    template <class T> static void upload(std::vector<T> const& s, vector<T>& d) { d = s; }
    template <class T> static void download(vector<T> const& s, std::vector<T>& d) { d = s; }
    template <class T> static void copy(vector<T> const& s, vector<T>& d) { d = s; }
    template <class T> static void write(T* p, T const& v) { *p = v; }
    template <class F> void for_each(std::size_t, F const&) const {}
    template <class T, class F, class Op> void transform_reduce_into(std::size_t, F const&, T, Op const&, T*) const {}
    template <class B> void run_if(int const*, int, B const&) const {}
    template <class S> void run_steps(int, std::uint64_t, S const&) const {}
};
} // namespace

static_assert(scpack::backends::ExecutionBackend<scpack::backends::OpenMP>);
static_assert(!scpack::backends::ExecutionBackend<NoRead>);
static_assert(!scpack::backends::ExecutionBackend<int>);
#endif

// Every functor the step and the observables launch is trivially copyable (backends copy it
// to the device by value); each launch checks its own, this lists them all in one place.
namespace
{
using scpack::backends::launchable_v;
namespace k = scpack::kernels;
namespace c = scpack::contact;
static_assert(launchable_v<k::PairForcesOf<double, false, true, c::LocationRules>> &&
              launchable_v<k::PairForcesOf<double, true, false, c::LocationRules>> &&
              launchable_v<k::PairForcesOf<float, false, false, c::TwoPointRule>>);
static_assert(launchable_v<k::PairForcesOf<double, false, false, c::LocationRules>>);
static_assert(launchable_v<k::TallyContacts<double>> && launchable_v<k::CombineTally<double>> &&
              launchable_v<k::EnumerateContacts<double>> && launchable_v<k::CountNeighbors> && launchable_v<k::SumLL>);
static_assert(launchable_v<k::Drift<double>> && launchable_v<k::Kick<double>> && launchable_v<k::StepSumsOf<double>> &&
              launchable_v<k::CombineStepSums<double>> && launchable_v<k::ReorderRods<double>>);
static_assert(launchable_v<k::ClearCells> && launchable_v<k::BinRods<double>> && launchable_v<k::SortCells> &&
              launchable_v<k::BuildVerlet<double>> && launchable_v<k::RebuildEpilogue> &&
              launchable_v<k::FinishRebuild> && launchable_v<k::AndThen<k::FinishRebuild, k::ClearCells>>);
static_assert(launchable_v<scpack::box::AffineStep<double>> && launchable_v<scpack::box::AffineMapCentres<double>>);
} // namespace

TEST_CASE("backend contract: checked at compile time", "[backend]")
{
    CHECK(SCPACK_HAVE_BACKEND_CONCEPT == 1); // host compilers are C++20: the checks above ran
}
