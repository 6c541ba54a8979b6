// Shape of one spherocylinder: volume and moments of inertia against numerical quadrature over
// the solid, excluded volume against Monte Carlo.
#include "catch_compat.hpp"

#include <cmath>

#include "harness/random_geometry.hpp"
#include "scpack/geometry/segment_distance.hpp"
#include "scpack/geometry/spherocylinder.hpp"
#include "scpack/init/random_packing.hpp"

using scpack::Vec3;
using namespace scpack::geometry;

using test_harness::random_unit;

namespace
{
struct Moments
{
    double volume, i_par, i_perp; // i_* per unit density
};

// Midpoint quadrature over the solid (axis z, half-length h, radius a):
//   cylinder |z| < h in cylindrical coordinates (z, rho, phi), volume element rho,
//   each cap in spherical coordinates about its centre (r, psi, phi), element r^2 sin(psi).
// Integrands: rho^2 (axial moment) and y^2 + z^2 (moment about x through the centre).
// No parallel-axis theorem and no hemisphere formula are used.
Moments quadrature(double d, double l, int n)
{
    double const a = 0.5 * d, h = 0.5 * l;
    int const nphi = 8; // the phi dependence is a trig polynomial of degree 2: exact
    Moments m{0, 0, 0};
    double const dphi = 2 * pi / nphi;
    if (h > 0)
    {
        double const dz = 2 * h / n, dr = a / n;
        for (int iz = 0; iz < n; ++iz)
        {
            double const z = -h + (iz + 0.5) * dz;
            for (int ir = 0; ir < n; ++ir)
            {
                double const rho = (ir + 0.5) * dr;
                for (int ip = 0; ip < nphi; ++ip)
                {
                    double const ph = (ip + 0.5) * dphi;
                    double const y = rho * std::sin(ph);
                    double const w = rho * dz * dr * dphi;
                    m.volume += w;
                    m.i_par += w * rho * rho;
                    m.i_perp += w * (y * y + z * z);
                }
            }
        }
    }
    // the two caps are mirror images: integrate the +z cap and double
    double const dr = a / n, dpsi = 0.5 * pi / n;
    for (int ir = 0; ir < n; ++ir)
    {
        double const r = (ir + 0.5) * dr;
        for (int is = 0; is < n; ++is)
        {
            double const psi = (is + 0.5) * dpsi;
            double const rho = r * std::sin(psi), z = h + r * std::cos(psi);
            for (int ip = 0; ip < nphi; ++ip)
            {
                double const ph = (ip + 0.5) * dphi;
                double const y = rho * std::sin(ph);
                double const w = 2 * r * r * std::sin(psi) * dr * dpsi * dphi;
                m.volume += w;
                m.i_par += w * rho * rho;
                m.i_perp += w * (y * y + z * z);
            }
        }
    }
    return m;
}

} // namespace

TEST_CASE("SC volume and inertia match quadrature over the solid", "[shape]")
{
    struct DL
    {
        double d, l;
    };
    for (DL const c : {DL{1.0, 0.0}, DL{1.0, 1.0}, DL{1.4, 5.6}, DL{0.5, 3.0}, DL{1.0, 20.0}})
    {
        Moments const q = quadrature(c.d, c.l, 300);
        double const mass = 2.5;
        Inertia const in = sc_inertia(mass, c.d, c.l);
        INFO("d " << c.d << " l " << c.l << ": V " << q.volume << " I_par " << mass * q.i_par / q.volume
                  << " I_perp " << mass * q.i_perp / q.volume);
        // midpoint error O(1/n^2) ~ 1e-5 relative
        CHECK(sc_volume(c.d, c.l) == Approx(q.volume).epsilon(5e-5));
        CHECK(in.parallel == Approx(mass * q.i_par / q.volume).epsilon(5e-5));
        CHECK(in.perpendicular == Approx(mass * q.i_perp / q.volume).epsilon(5e-5));
        CHECK(sc_volume(float(c.d), float(c.l)) == Approx(q.volume).epsilon(1e-4));
    }
    SECTION("sphere: I = 2/5 m a^2 about every axis")
    {
        Inertia const in = sc_inertia(1.0, 2.0, 0.0);
        CHECK(in.parallel == Approx(0.4).epsilon(1e-14));
        CHECK(in.perpendicular == Approx(0.4).epsilon(1e-14));
        CHECK(sc_volume(2.0, 0.0) == Approx(4.0 / 3.0 * pi).epsilon(1e-14));
    }
    SECTION("thin long rod: I_perp -> m l^2 / 12")
    {
        Inertia const in = sc_inertia(1.0, 1e-3, 10.0);
        CHECK(in.perpendicular == Approx(100.0 / 12.0).epsilon(1e-3));
    }
}

// Orientation-averaged excluded volume of two equal SCs:
//   V_excl = int d^3R < 1[rods at separation R overlap] >_{u_i, u_j}.
// By isotropy u_i = e_z; R uniform in the ball of radius l + d (no overlap beyond), u_j
// uniform on the sphere. Overlap: backbone distance < d (closest points, tested elsewhere).
TEST_CASE("SC excluded volume matches Monte Carlo", "[shape]")
{
    scpack::init::SplitMix64 g(2024);
    struct DL
    {
        double d, l;
    };
    for (DL const c : {DL{1.0, 4.0}, DL{1.0, 1.0}, DL{0.7, 7.0}})
    {
        double const R = c.l + c.d, h = 0.5 * c.l;
        double const v_ball = 4.0 / 3.0 * pi * R * R * R;
        int const samples = 400000;
        long long hits = 0;
        for (int k = 0; k < samples; ++k)
        {
            Vec3<double> r;
            do
                r = {R * (2 * g.uniform() - 1), R * (2 * g.uniform() - 1), R * (2 * g.uniform() - 1)};
            while (norm2(r) > R * R);
            Vec3<double> const uj = random_unit(g);
            auto const cp = closest_points_exact(r, Vec3<double>{0, 0, 1}, h, uj, h);
            hits += cp.dist2 < c.d * c.d;
        }
        double const p = double(hits) / samples;
        double const est = v_ball * p, err = v_ball * std::sqrt(p * (1 - p) / samples);
        double const exact = sc_excluded_volume(c.d, c.l);
        INFO("d " << c.d << " l " << c.l << ": MC " << est << " +- " << err << ", formula " << exact);
        CHECK(std::abs(est - exact) < 4 * err);
        CHECK(err < 0.01 * exact); // the test can see a few-per-cent error
    }
    // spheres: the excluded volume is the ball of radius d
    CHECK(sc_excluded_volume(1.3, 0.0) == Approx(4.0 / 3.0 * pi * 1.3 * 1.3 * 1.3).epsilon(1e-14));
}
