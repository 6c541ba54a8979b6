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

Response respond_omp(Settings const& s, scpack::Packing<double> const& start)
{
    scpack::backends::OpenMP be(s.threads);
    Response r = run_response(be, s, start);
    r.threads = be.threads();
    return r;
}

} // namespace scjam
