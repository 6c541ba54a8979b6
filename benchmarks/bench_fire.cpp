// FIRE benchmark driver, compiled once per backend (omp, thrust-omp, cuda).
//
//   bench_fire steps    N alpha phi warmup timed [threads] [group]
//       steps/s and pair evaluations/s after `warmup` FIRE steps from a random start
//   bench_fire converge N alpha phi max_steps [threads] [group]
//       time from random start to the stopping criteria
// Prints one JSON object per run (collected by benchmarks/run_all.py).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "scpack/scpack.hpp"

#if defined(SCPACK_BENCH_THRUST)
#include "scpack/backends/thrust.hpp"
using Backend = scpack::backends::Thrust;
#else
#include "scpack/backends/openmp.hpp"
using Backend = scpack::backends::OpenMP;
#endif

#if defined(__CUDACC__)
#include <cuda_runtime.h>
static double device_used_gb()
{
    std::size_t free_b = 0, total_b = 0;
    cudaMemGetInfo(&free_b, &total_b);
    return double(total_b - free_b) / 1e9;
}
#else
static double device_used_gb() { return 0; }
#endif

using namespace scpack;

int main(int argc, char** argv)
{
    if (argc < 6)
    {
        std::fprintf(stderr, "usage: bench_fire steps|converge N alpha phi (warmup timed | max_steps) [threads] [group]\n");
        return 2;
    }
    std::string const mode = argv[1];
    init::RandomPackingSpec spec;
    spec.n = std::atoi(argv[2]);
    spec.alpha = std::atof(argv[3]);
    spec.phi = std::atof(argv[4]);
    spec.seed = 1;
    int ai = 5;
    long long warmup = 0, timed = 0, max_steps = 0;
    if (mode == "steps")
    {
        warmup = std::atoll(argv[ai++]);
        timed = std::atoll(argv[ai++]);
    }
    else
        max_steps = std::atoll(argv[ai++]);
    int const threads = argc > ai ? std::atoi(argv[ai]) : 0;
    int const group = argc > ai + 1 ? std::atoi(argv[ai + 1]) : 8;

    double const mem0 = device_used_gb();
    Backend be(threads);
#if defined(SCPACK_BENCH_THRUST)
    be.set_group_size(group);
#else
    (void)group;
#endif
    auto const packing = init::random_packing(spec);
    minimize::MinimizeParams<double> prm;
    if (max_steps > 0)
        prm.max_steps = max_steps;
    using clock = std::chrono::steady_clock;
    auto const t_setup = clock::now();
    minimize::Minimizer<Backend> m(be, packing, prm);
    if (mode == "steps")
    {
        m.run_steps(warmup);
        be.synchronize();
        long long const entries = m.neighbor_entries();
        auto const fs0 = m.fire_state();
        auto const t0 = clock::now();
        m.run_steps(timed);
        auto const fs1 = m.fire_state(); // reads device state: synchronises
        double const secs = std::chrono::duration<double>(clock::now() - t0).count();
        long long const entries1 = m.neighbor_entries();
        double const mem = device_used_gb() - mem0;
        auto const c = m.contacts();
        std::printf("{\"mode\":\"steps\",\"backend\":\"%s\",\"device\":\"%s\",\"threads\":%d,\"group\":%d,"
                    "\"n\":%d,\"alpha\":%g,\"phi\":%g,\"box\":%g,\"grid\":%d,\"steps\":%lld,\"seconds\":%.6g,"
                    "\"steps_per_s\":%.6g,\"us_per_step\":%.4g,\"pair_evals_per_s\":%.6g,\"list_entries\":%lld,"
                    "\"contacts\":%zu,\"e_per_n\":%.6e,\"max_force\":%.3e,\"device_gb\":%.3f}\n",
                    Backend::name().c_str(), be.device().c_str(), be.threads(), group, spec.n, spec.alpha, spec.phi,
                    double(m.box().edge), m.grid().n[0], timed, secs, double(timed) / secs, secs / double(timed) * 1e6,
                    0.5 * double(entries + entries1) * double(timed) / secs, entries, c.size(),
                    double(fs1.energy) / spec.n, std::sqrt(double(fs1.max_force2)), mem);
        (void)fs0;
    }
    else
    {
        auto const r = m.minimize();
        double const total = std::chrono::duration<double>(clock::now() - t_setup).count();
        auto const c = m.contacts();
        auto const o = observables::compute_observables(m.packing(), c, 1.0);
        std::printf("{\"mode\":\"converge\",\"backend\":\"%s\",\"device\":\"%s\",\"threads\":%d,\"n\":%d,"
                    "\"alpha\":%g,\"phi\":%g,\"status\":\"%s\",\"steps\":%lld,\"seconds\":%.6g,\"total_seconds\":%.6g,"
                    "\"steps_per_s\":%.6g,\"e_per_n\":%.6e,\"residual_force\":%.3e,\"residual_torque\":%.3e,"
                    "\"z\":%.4f,\"f\":%.4f,\"dz\":%.4f,\"p\":%.6e,\"rebuilds\":%lld,\"resets\":%lld}\n",
                    Backend::name().c_str(), be.device().c_str(), be.threads(), spec.n, spec.alpha, spec.phi,
                    minimize::to_string(r.status), r.steps, r.wall_seconds, total, r.steps_per_second,
                    r.energy / spec.n, r.residual_force, r.residual_torque, o.z, o.f, o.dz, o.p, r.rebuilds,
                    r.resets);
    }
    return 0;
}
