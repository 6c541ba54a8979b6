// sc_jam on the Thrust backend; included by run_thrust_omp.cpp (g++, Thrust's OpenMP device
// system) and run_cuda.cu (nvcc, CUDA): one source for both device systems.
#include "scpack/backends/thrust.hpp"

#include "backends.hpp"
#include "run.hpp"

namespace scjam
{

Outcome SCJAM_THRUST_RUN_NAME(Settings const& s, Hooks const& h)
{
    scpack::backends::Thrust be(s.threads);
    Outcome o = run_jam(be, s, h);
    o.threads = be.threads();
    return o;
}

Response SCJAM_THRUST_RESPOND_NAME(Settings const& s, scpack::Packing<double> const& start)
{
    scpack::backends::Thrust be(s.threads);
    Response r = run_response(be, s, start);
    r.threads = be.threads();
    return r;
}

} // namespace scjam
