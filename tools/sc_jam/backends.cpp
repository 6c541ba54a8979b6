#include "backends.hpp"

#include "response_io.hpp"

namespace scjam
{

std::vector<BackendEntry> const& backend_registry()
{
    static std::vector<BackendEntry> const r = {
        {"omp", "OpenMP on the host (threads: --threads)", &run_omp, &respond_omp},
#if SCJAM_HAVE_THRUST_OMP
        {"thrust-omp", "Thrust on its OpenMP device system (the GPU code path on the CPU)", &run_thrust_omp, &respond_thrust_omp},
#endif
#if SCJAM_HAVE_CUDA
        {"cuda", "Thrust on CUDA (the first visible GPU)", &run_cuda, &respond_cuda},
#endif
    };
    return r;
}

BackendEntry const* find_backend(std::string const& name)
{
    for (auto const& e : backend_registry())
        if (name == e.name)
            return &e;
    return nullptr;
}

Response BackendEntry::respond(Settings const& s, scpack::Packing<double> const& start) const
{
    Response r = respond_on_backend(s, start);
    complete_hessian(r, s);
    return r;
}

std::string backend_names()
{
    std::string s;
    for (auto const& e : backend_registry())
        s += (s.empty() ? "" : "|") + std::string(e.name);
    return s;
}

} // namespace scjam
