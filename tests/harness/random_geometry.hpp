#pragma once
// Random directions and rotations for the tests' random pairs and scenes.
#include <cmath>

#include "scpack/core/vec.hpp"
#include "scpack/geometry/spherocylinder.hpp"
#include "scpack/init/random_packing.hpp"

namespace test_harness
{
// A direction uniform on the unit sphere (z uniform in [-1, 1], the azimuth uniform).
inline scpack::Vec3<double> random_unit(scpack::init::SplitMix64& g)
{
    double const z = 2 * g.uniform() - 1, ph = 2 * scpack::geometry::pi * g.uniform(), s = std::sqrt(1 - z * z);
    return {s * std::cos(ph), s * std::sin(ph), z};
}

// v rotated by the angle a about the unit axis e (Rodrigues' formula).
inline scpack::Vec3<double> rodrigues(scpack::Vec3<double> v, scpack::Vec3<double> e, double a)
{
    return std::cos(a) * v + std::sin(a) * cross(e, v) + (dot(e, v) * (1 - std::cos(a))) * e;
}
} // namespace test_harness
