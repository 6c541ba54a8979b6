// The linear response of packing files, timed part by part (docs/linear_response.md):
//
//   bench_hessian FILE... [threads=1]
//
// Per file, one JSON line: N, contacts, the contacts' listing, the stiffness assembly (forward-
// mode duals), the LU factorisation and the two solves, the moduli and residuals, at the file's
// configuration as it is (no minimisation).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <Eigen/SparseLU>

#include "input.hpp"
#include "scpack/backends/openmp.hpp"
#include "scpack/linear_response/hessian_moduli.hpp"
#include "scpack/minimize/minimizer.hpp"
#include "scpack/protocol/quasistatic_response.hpp"

namespace
{
double since(std::chrono::steady_clock::time_point t)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
} // namespace

int main(int argc, char** argv)
{
    using namespace scpack;
    int threads = 1;
    std::vector<std::string> files;
    for (int k = 1; k < argc; ++k)
    {
        std::string const a = argv[k];
        if (a.rfind("threads=", 0) == 0)
            threads = std::atoi(a.c_str() + 8);
        else
            files.push_back(a);
    }
    for (auto const& path : files)
    {
        scjam::PackingFile const f = scjam::read_packing_file(path);
        scjam::ParsedConfig const pc = scjam::read_stored_config(path, f.config_resolved, f.packing.size());
        minimize::Minimizer<backends::OpenMP, double> m(backends::OpenMP(threads), f.packing, pc.settings.params);
        auto t = std::chrono::steady_clock::now();
        auto const contacts = m.contacts();
        auto const packing = m.packing();
        double const t_contacts = since(t);
        t = std::chrono::steady_clock::now();
        auto const sys = linear_response::stiffness_system(packing, contacts, pc.settings.params.contact);
        double const t_assembly = since(t);
        t = std::chrono::steady_clock::now();
        auto const h = linear_response::hessian_moduli(sys);
        double const t_moduli = since(t);
        std::printf("{\"file\": \"%s\", \"N\": %zu, \"contacts\": %lld, \"dofs\": %lld, \"nonzeros\": %lld, "
                    "\"t_contacts\": %.4f, \"t_assembly\": %.4f, \"t_lu_solves\": %.4f, \"K\": %.8g, \"K_affine\": %.6g, "
                    "\"mu\": %.8g, \"mu_affine\": %.6g, \"p\": %.6g, \"residual_bulk\": %.3g, \"residual_shear\": %.3g, "
                    "\"refinements\": [%d, %d], \"asymmetry\": %.3g}\n",
                    path.c_str(), packing.size(), h.contacts, h.dofs, h.nonzeros, t_contacts, t_assembly, t_moduli, h.K,
                    h.K_affine, h.mu, h.mu_affine, h.p, h.residual_bulk, h.residual_shear, h.refinements_bulk,
                    h.refinements_shear, h.asymmetry);
    }
}
