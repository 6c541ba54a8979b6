#pragma once
// The registry of sc_jam backends (`--backend NAME`). Each entry's run function lives in its
// own translation unit, run_<name>.cpp (or .cu), which instantiates run_jam<Backend> from
// run.hpp. To add one: write run_<name>.cpp, declare it below, add it under its #if in
// backends.cpp, and compile that file into sc_jam with the define (tools/sc_jam/CMakeLists.txt).

#include <string>
#include <vector>

#include "settings.hpp"

namespace scjam
{

using RunFunction = Outcome (*)(Settings const&, Hooks const&);
using RespondFunction = Response (*)(Settings const&, scpack::Packing<double> const&); // the protocols

struct BackendEntry
{
    char const* name;
    char const* description;
    RunFunction run;
    RespondFunction respond_on_backend; // the protocols' minimisations and series

    // The protocols on `start`: the backend's part, then the Hessian's moduli where
    // protocol.run asks for them (host code: response_io.cpp's complete_hessian).
    Response respond(Settings const& s, scpack::Packing<double> const& start) const;
};

std::vector<BackendEntry> const& backend_registry();
BackendEntry const* find_backend(std::string const& name);
std::string backend_names(); // "omp|..."

Outcome run_omp(Settings const&, Hooks const&);
Response respond_omp(Settings const&, scpack::Packing<double> const&);
#if SCJAM_HAVE_THRUST_OMP
Outcome run_thrust_omp(Settings const&, Hooks const&);
Response respond_thrust_omp(Settings const&, scpack::Packing<double> const&);
#endif
#if SCJAM_HAVE_CUDA
Outcome run_cuda(Settings const&, Hooks const&);
Response respond_cuda(Settings const&, scpack::Packing<double> const&);
#endif

} // namespace scjam
