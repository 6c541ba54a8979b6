#pragma once
// Small helpers shared by the tests: a random start, the brute-force nearest image that the
// neighbour and pressure tests check the engine against, and a bit-for-bit comparison of two
// packings.
#include <cmath>
#include <cstdint>
#include <vector>

#include "scpack/init/random_packing.hpp"
#include "scpack/packing.hpp"

namespace test_harness
{

// A few rods placed by hand in a (sheared) cubic periodic box: the force and energy tests'
// scenes, written down field by field.
struct Rods
{
    double L = 20, gamma = 0;
    std::vector<scpack::Vec3<double>> pos, axis;
    std::vector<double> diam, half;
};

inline scpack::Packing<double> to_packing(Rods const& s)
{
    scpack::Packing<double> p;
    p.box.edge = s.L;
    p.box.strain = s.gamma;
    p.pos = s.pos;
    for (std::size_t i = 0; i < s.pos.size(); ++i)
    {
        p.quat.push_back(scpack::quat_from_axis(s.axis[i]));
        p.diam.push_back(s.diam[i]);
        p.length.push_back(2 * s.half[i]);
    }
    return p;
}

// Whether two packings hold the same rods bit for bit: positions, orientations, velocities,
// angular momenta and shapes (for runs that must be one trajectory: same seed, resumed,
// another launch of the same kernels).
inline bool bit_identical(scpack::Packing<double> const& a, scpack::Packing<double> const& b)
{
    auto same3 = [](scpack::Vec3<double> const& u, scpack::Vec3<double> const& v) {
        return u.x == v.x && u.y == v.y && u.z == v.z;
    };
    if (a.size() != b.size() || a.vel.size() != b.vel.size() || a.angmom.size() != b.angmom.size())
        return false;
    for (std::size_t i = 0; i < a.size(); ++i)
    {
        scpack::Quat<double> const p = a.quat[i], q = b.quat[i];
        if (!same3(a.pos[i], b.pos[i]) || p.w != q.w || p.x != q.x || p.y != q.y || p.z != q.z ||
            a.diam[i] != b.diam[i] || a.length[i] != b.length[i])
            return false;
    }
    for (std::size_t i = 0; i < a.vel.size(); ++i)
        if (!same3(a.vel[i], b.vel[i]))
            return false;
    for (std::size_t i = 0; i < a.angmom.size(); ++i)
        if (!same3(a.angmom[i], b.angmom[i]))
            return false;
    return true;
}

inline scpack::Packing<double> random_scene(int n, double alpha, double phi, std::uint64_t seed)
{
    scpack::init::RandomPackingSpec s;
    s.n = n;
    s.alpha = alpha;
    s.phi = phi;
    s.seed = seed;
    return scpack::init::random_packing(s);
}

// Nearest image over lattice shifts (-2..2, -1..1, -1..1) of H = L [[1, g, 0], [0, 1, 0],
// [0, 0, 1]] of the separation of two wrapped centres (both in the primary cell: the nearest
// image of their difference is one of these shifts for |gamma| <= 0.5).
inline scpack::Vec3<double> brute_image(double L, double g, scpack::Vec3<double> dr)
{
    scpack::Vec3<double> best = dr;
    double bn = 1e300;
    for (int a = -2; a <= 2; ++a)
        for (int b = -1; b <= 1; ++b)
            for (int c = -1; c <= 1; ++c)
            {
                scpack::Vec3<double> const r = dr - scpack::Vec3<double>{L * (a + g * b), L * b, L * c};
                double const n2 = norm2(r);
                if (n2 < bn)
                {
                    bn = n2;
                    best = r;
                }
            }
    return best;
}

// A face-centred cubic crystal of equal spheres (d = 1, l = 0) at nearest-neighbour distance
// a, `cells` cubic cells a side, a quarter cell off the origin so that no sphere sits on a
// face of the box: every sphere is a centre of symmetry (affine response, closed forms).
inline scpack::Packing<double> fcc_crystal(double a, int cells)
{
    scpack::Packing<double> p;
    double const c = a * std::sqrt(2.0); // cubic cell edge
    p.box.edge = cells * c;
    double const basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    for (int i = 0; i < cells; ++i)
        for (int j = 0; j < cells; ++j)
            for (int k = 0; k < cells; ++k)
                for (auto const& b : basis)
                {
                    p.pos.push_back({c * (i + b[0] + 0.25), c * (j + b[1] + 0.25), c * (k + b[2] + 0.25)});
                    p.quat.push_back({1, 0, 0, 0});
                    p.diam.push_back(1.0);
                    p.length.push_back(0.0);
                }
    return p;
}

} // namespace test_harness
