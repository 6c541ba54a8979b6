#pragma once
// Random initial configuration (docs/conventions.md, "Random start"): uniform centres, orientations uniform on the
// sphere, the paper's bidisperse mixture, box edge from the target volume fraction. Overlaps
// are allowed (soft particles). The generator is splitmix64 with our own uniform map, so the
// same seed gives the same start on every platform and compiler.

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <string>

#include "scpack/core/error.hpp"
#include "scpack/core/param_check.hpp"
#include "scpack/packing.hpp"

namespace scpack::init
{

struct RandomPackingSpec
{
    int n = 256;              // number of rods
    double alpha = 4.0;       // aspect ratio l / d, the same for both species
    double d_small = 1.0;     // diameter of the first species
    double d_large = 1.4;     // diameter of the second species
    double large_fraction = 0.5; // number fraction of the second species
    double phi = 0.3;         // target volume fraction
    std::uint64_t seed = 1;
};

class SplitMix64
{
  public:
    explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
    std::uint64_t next()
    {
        std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return double(next() >> 11) * 0x1.0p-53; } // [0, 1)

  private:
    std::uint64_t state_;
};

// Every field; throws scpack::Error "<field> = <value>: <why>" with the field named as in
// sc_jam's config (scene.*), which calls this too (core/param_check.hpp).
inline void validate(RandomPackingSpec const& s)
{
    require_param(s.n >= 2, "scene.n", s.n, "need at least 2 rods");
    require_param(s.alpha >= 0 && std::isfinite(s.alpha), "scene.alpha", s.alpha, "must be >= 0");
    require_param(s.d_small > 0 && std::isfinite(s.d_small), "scene.d_small", s.d_small, "must be > 0");
    require_param(s.d_large > 0 && std::isfinite(s.d_large), "scene.d_large", s.d_large, "must be > 0");
    require_param(s.large_fraction >= 0 && s.large_fraction <= 1, "scene.large_fraction", s.large_fraction,
                  "must be in [0, 1]");
    require_param(s.phi > 0 && s.phi < 1, "scene.phi", s.phi, "must be in (0, 1)");
}

template <class Real = double> Packing<Real> random_packing(RandomPackingSpec const& s)
{
    validate(s);
    Packing<Real> p;
    int const n_large = int(std::lround(s.large_fraction * s.n));
    double solid = 0;
    p.diam.resize(s.n);
    p.length.resize(s.n);
    // first n - n_large small, then n_large large; positions are random, so order is irrelevant
    for (int i = 0; i < s.n; ++i)
    {
        double const d = i < s.n - n_large ? s.d_small : s.d_large;
        p.diam[i] = Real(d);
        p.length[i] = Real(s.alpha * d);
        solid += geometry::sc_volume(d, s.alpha * d);
    }
    double const edge = std::cbrt(solid / s.phi);
    p.box.edge = Real(edge);
    p.box.strain = Real(0);
    SplitMix64 rng(s.seed);
    p.pos.resize(s.n);
    p.quat.resize(s.n);
    for (int i = 0; i < s.n; ++i)
    {
        double const x = rng.uniform() * edge, y = rng.uniform() * edge, z = rng.uniform() * edge;
        double const cz = 2.0 * rng.uniform() - 1.0;
        double const ph = 2.0 * geometry::pi * rng.uniform();
        double const sz = std::sqrt(std::max(0.0, 1.0 - cz * cz));
        p.pos[i] = {Real(x), Real(y), Real(z)};
        p.quat[i] = quat_from_axis(Vec3<Real>{Real(sz * std::cos(ph)), Real(sz * std::sin(ph)), Real(cz)});
    }
    return p;
}

} // namespace scpack::init
