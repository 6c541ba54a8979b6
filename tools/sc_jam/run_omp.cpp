// sc_jam on the OpenMP backend.
#include "scpack/backends/openmp.hpp"

#include "backends.hpp"
#include "run.hpp"

namespace scjam
{

Outcome run_omp(Settings const& s, Hooks const& h)
{
    Outcome o = run_jam(scpack::backends::OpenMP(s.threads), s, h);
    o.threads = scpack::backends::OpenMP(s.threads).threads();
    return o;
}

} // namespace scjam
