// K and mu against the response tolerance and the strain step (benchmarks/RESULTS.md,
// "Moduli"): jam a random start with the default tolerances, then run the bulk and shear
// protocols from it with the given residual tolerance and dgamma, and print one JSON line
// with both fits, the steps' statuses, the largest residual reached, FIRE steps and seconds.
//
//   bench_moduli_omp N ALPHA PHI RULE RESIDUAL_TOL DGAMMA [LARGE_FRACTION [SEED [BOTH_SIGNS]]]
//   RULE: exact | linear_theta | smooth_theta | lateral_miss
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "scpack/analysis/modulus_fit.hpp"
#include "scpack/backends/openmp.hpp"
#include "scpack/protocol/quasistatic_response.hpp"
#include "scpack/scpack.hpp"

using namespace scpack;

int main(int argc, char** argv)
{
    if (argc < 7)
    {
        std::fprintf(stderr, "usage: %s N ALPHA PHI RULE RESIDUAL_TOL DGAMMA [LARGE_FRACTION [SEED [BOTH_SIGNS]]]\n", argv[0]);
        return 2;
    }
    init::RandomPackingSpec spec;
    spec.n = std::atoi(argv[1]);
    spec.alpha = std::atof(argv[2]);
    spec.phi = std::atof(argv[3]);
    std::string const rule = argv[4];
    double const tol = std::atof(argv[5]);
    protocol::ResponseParams rp;
    rp.dgamma = std::atof(argv[6]);
    if (argc > 7)
        spec.large_fraction = std::atof(argv[7]);
    if (argc > 8)
        spec.seed = std::strtoull(argv[8], nullptr, 10);
    if (argc > 9)
        rp.both_signs = std::atoi(argv[9]) != 0;
    minimize::MinimizeParams<double> prm;
    auto& np = prm.contact.near_parallel.rule;
    if (rule == "exact") np = geometry::NearParallelRule::exact;
    else if (rule == "linear_theta") np = geometry::NearParallelRule::linear_theta;
    else if (rule == "smooth_theta") np = geometry::NearParallelRule::smooth_theta;
    else if (rule == "lateral_miss") np = geometry::NearParallelRule::lateral_miss;
    else { std::fprintf(stderr, "unknown rule %s\n", rule.c_str()); return 2; }

    auto const t0 = std::chrono::steady_clock::now();
    backends::OpenMP be;
    minimize::Minimizer<backends::OpenMP, double> jam(be, init::random_packing(spec), prm);
    auto const jr = jam.minimize();
    auto const o = observables::compute_observables(jam.packing(), jam.contacts(), 1.0);
    double const t_jam = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Packing<double> start = jam.packing();
    start.vel.clear(), start.angmom.clear(); // as sc_jam's file holds it
    minimize::Minimizer<backends::OpenMP, double> m(be, start, protocol::response_minimize_params(prm, tol));
    protocol::QuasistaticResponse<decltype(m)> q(m, rp);
    std::printf("{\"N\":%d,\"alpha\":%g,\"phi\":%g,\"rule\":\"%s\",\"residual_tol\":%g,\"dgamma\":%g,\"both_signs\":%d,"
                "\"threads\":%d,\"jam\":\"%s\",\"jam_steps\":%lld,\"jam_seconds\":%.3f,\"z\":%.5f,\"dz\":%.5f,\"p\":%.6e",
                spec.n, spec.alpha, spec.phi, rule.c_str(), tol, rp.dgamma, int(rp.both_signs), be.threads(),
                minimize::to_string(jr.status), jr.steps, t_jam, o.z, o.dz, o.p);
    for (auto kind : {box::Deformation::bulk, box::Deformation::shear})
    {
        auto const s = q.run(kind);
        auto const f = analysis::fit_modulus(protocol::strain_points(s));
        int converged = 0;
        double worst = 0;
        for (auto const& st : s.steps)
            converged += st.status == minimize::Status::converged, worst = std::max(worst, st.residual_force);
        char const* k = box::to_string(kind);
        std::printf(",\"%s\":{\"modulus\":%.8e,\"err\":%.3e,\"side\":%.8e,\"side_err\":%.3e,\"r2\":%.8f,\"n_fit\":%d,"
                    "\"rearranged\":%d,\"converged\":%d,\"points\":%zu,\"max_residual\":%.2e,\"fire_steps\":%lld,"
                    "\"seconds\":%.3f}",
                    k, f.modulus, f.modulus_err, f.side, f.side_err, f.r2, f.n_fit, f.first_rearranged, converged,
                    s.steps.size(), worst, s.fire_steps, s.wall_seconds);
    }
    std::printf("}\n");
}
