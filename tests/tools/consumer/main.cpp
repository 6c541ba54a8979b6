// The embedding example of docs/embedding.md: jam a small random packing and print its observables.
#include <cstdio>

#include <scpack/backends/openmp.hpp>
#include <scpack/scpack.hpp>

int main()
{
    scpack::init::RandomPackingSpec spec;
    spec.n = 128, spec.alpha = 2, spec.large_fraction = 0, spec.phi = 0.75, spec.seed = 1;
    auto start = scpack::init::random_packing<double>(spec);

    scpack::minimize::Minimizer<scpack::backends::OpenMP, double> m(scpack::backends::OpenMP(), start, {});
    auto result = m.minimize();
    auto obs = scpack::observables::compute_observables(m.packing(), m.contacts(), 1.0);

    std::printf("%s after %lld steps: z = %.3f, dz = %.3f, p = %.3e, E/N = %.3e\n",
                scpack::minimize::to_string(result.status), result.steps, obs.z, obs.dz, obs.p,
                obs.energy_per_particle);
    return result.status == scpack::minimize::Status::converged ? 0 : 1;
}
