// Periodic / Lees-Edwards box: minimum image against a brute-force search over lattice images,
// wrapping, affine maps. The cell matrix is written out here independently of the header:
//   H = L [[1, gamma, 0], [0, 1, 0], [0, 0, 1]]  (columns: the three box vectors).
#include "catch_compat.hpp"

#include <cmath>

#include "scpack/box/periodic_box.hpp"
#include "scpack/init/random_packing.hpp"

using scpack::Vec3;
using scpack::box::PeriodicBox;

namespace
{
Vec3<double> H_times(double L, double g, Vec3<double> n) { return {L * (n.x + g * n.y), L * n.y, L * n.z}; }
Vec3<double> H_inv_times(double L, double g, Vec3<double> r) { return {(r.x - g * r.y) / L, r.y / L, r.z / L}; }

// Shortest lattice translate of dr over the images (-2..2)^3 around its nearest-integer start.
Vec3<double> brute_min_image(double L, double g, Vec3<double> dr)
{
    Vec3<double> const f = H_inv_times(L, g, dr);
    Vec3<double> const f0{std::round(f.x), std::round(f.y), std::round(f.z)};
    Vec3<double> best = dr;
    double bn = 1e300;
    for (int a = -2; a <= 2; ++a)
        for (int b = -2; b <= 2; ++b)
            for (int c = -2; c <= 2; ++c)
            {
                Vec3<double> const r = dr - H_times(L, g, f0 + Vec3<double>{double(a), double(b), double(c)});
                if (norm(r) < bn)
                {
                    bn = norm(r);
                    best = r;
                }
            }
    return best;
}

bool is_integer(double x, double tol) { return std::abs(x - std::round(x)) < tol; }
} // namespace

TEST_CASE("min_image is the shortest image (brute force over the tilted lattice)", "[box]")
{
    scpack::init::SplitMix64 rng(5);
    double const L = 7.3;
    int checked_short = 0;
    for (double g : {0.0, 0.1, -0.1, 0.3, -0.3, 0.2371})
    {
        PeriodicBox<double> box;
        box.edge = L;
        box.strain = g;
        for (int k = 0; k < 3000; ++k)
        {
            // separations up to a few box lengths, and many near the cell boundary
            double const span = k % 2 ? 3.0 * L : 1.1 * L;
            Vec3<double> const dr{span * (2 * rng.uniform() - 1), span * (2 * rng.uniform() - 1),
                                  span * (2 * rng.uniform() - 1)};
            Vec3<int> img;
            Vec3<double> const r = box.min_image(dr, &img);
            // the image shift reproduces the vector: r = dr - H image
            Vec3<double> const back = dr - H_times(L, g, {double(img.x), double(img.y), double(img.z)});
            REQUIRE(norm(r - back) < 1e-12 * L);
            // the result is a lattice translate of dr (independently of the returned image)
            Vec3<double> const n = H_inv_times(L, g, dr - r);
            REQUIRE(is_integer(n.x, 1e-9));
            REQUIRE(is_integer(n.y, 1e-9));
            REQUIRE(is_integer(n.z, 1e-9));
            // Below the documented reach the result is the true nearest image.
            Vec3<double> const bf = brute_min_image(L, g, dr);
            if (norm(bf) < box.max_min_image_reach())
            {
                ++checked_short;
                INFO("gamma " << g << " dr " << dr.x << " " << dr.y << " " << dr.z);
                REQUIRE(norm(r - bf) < 1e-9 * L);
            }
            // never shorter than the true nearest image
            REQUIRE(norm(r) >= norm(bf) - 1e-9 * L);
        }
        // the documented reach: half the distance between the tilted x faces
        CHECK(box.max_min_image_reach() == Approx(0.5 * L / std::sqrt(1 + g * g)).epsilon(1e-14));
    }
    REQUIRE(checked_short > 5000);
}

TEST_CASE("Lees-Edwards image: crossing a y face shifts x by gamma L", "[box]")
{
    PeriodicBox<double> box;
    box.edge = 10;
    box.strain = 0.25;
    // j sits just below the top y face, i just above the bottom one: the interacting image of j
    // is one box length down in y and gamma L = 2.5 left in x.
    Vec3<double> const ri{3.0, 0.2, 5.0}, rj{3.0, 9.9, 5.0};
    Vec3<int> img;
    Vec3<double> const r = box.min_image(ri - rj, &img);
    CHECK(r.x == Approx(2.5).margin(1e-12));
    CHECK(r.y == Approx(0.3).margin(1e-12));
    CHECK(r.z == Approx(0.0).margin(1e-12));
    CHECK(img.y == -1);
}

TEST_CASE("wrap puts points in the primary cell and keeps the lattice class", "[box]")
{
    scpack::init::SplitMix64 rng(6);
    double const L = 5.5;
    for (double g : {0.0, 0.3, -0.3, 0.17})
    {
        PeriodicBox<double> box;
        box.edge = L;
        box.strain = g;
        for (int k = 0; k < 3000; ++k)
        {
            Vec3<double> const r{4 * L * (rng.uniform() - 0.5), 4 * L * (rng.uniform() - 0.5),
                                 4 * L * (rng.uniform() - 0.5)};
            Vec3<double> const w = box.wrap(r);
            Vec3<double> const f = H_inv_times(L, g, w);
            REQUIRE(f.x >= -1e-12);
            REQUIRE(f.x < 1 + 1e-12);
            REQUIRE(f.y >= 0);
            REQUIRE(f.y < 1);
            REQUIRE(f.z >= 0);
            REQUIRE(f.z < 1);
            Vec3<double> const n = H_inv_times(L, g, w - r);
            REQUIRE(is_integer(n.x, 1e-9));
            REQUIRE(is_integer(n.y, 1e-9));
            REQUIRE(is_integer(n.z, 1e-9));
            // fractional / cartesian are inverse maps and agree with H
            Vec3<double> const fb = box.fractional(r);
            REQUIRE(norm(fb - H_inv_times(L, g, r)) < 1e-12 * 4);
            REQUIRE(norm(box.cartesian(fb) - r) < 1e-12 * 4 * L);
        }
    }
    // the edge cases: a point on the lower faces stays, a tiny negative coordinate maps into [0, 1)
    PeriodicBox<double> box;
    box.edge = 2;
    Vec3<double> const w = box.wrap({-1e-18, 0.0, 2.0});
    CHECK(w.x >= 0);
    CHECK(w.x < 2);
    CHECK(w.y == 0);
    CHECK(w.z == 0);
}

TEST_CASE("affine shear and compression keep fractional coordinates", "[box]")
{
    scpack::init::SplitMix64 rng(8);
    double const L = 6.0;
    for (int k = 0; k < 500; ++k)
    {
        double const g = 0.6 * rng.uniform() - 0.3, dg = 0.02 * rng.uniform() - 0.01;
        Vec3<double> const r{L * rng.uniform(), L * rng.uniform(), L * rng.uniform()};
        Vec3<double> const f0 = H_inv_times(L, g, r);
        // shear: x += dgamma y with gamma -> gamma + dgamma
        Vec3<double> const rs = scpack::box::affine_shear(r, dg);
        CHECK(rs.x == Approx(r.x + dg * r.y).margin(1e-14));
        REQUIRE(norm(H_inv_times(L, g + dg, rs) - f0) < 1e-13);
        // compression: r -> s r with L -> s L
        double const s = 1 - 0.01 * rng.uniform();
        Vec3<double> const rc = scpack::box::affine_compress(r, s);
        REQUIRE(norm(H_inv_times(s * L, g, rc) - f0) < 1e-13);
        // and the minimum-image vector between two sheared points is the sheared vector
        PeriodicBox<double> b0, b1;
        b0.edge = b1.edge = L;
        b0.strain = g;
        b1.strain = g + dg;
        Vec3<double> const q{L * rng.uniform(), L * rng.uniform(), L * rng.uniform()};
        Vec3<int> img;
        Vec3<double> const d0 = b0.min_image(r - q, &img);
        Vec3<double> const d1s = scpack::box::affine_shear(r, dg) - scpack::box::affine_shear(q, dg) -
                                 H_times(L, g + dg, {double(img.x), double(img.y), double(img.z)});
        REQUIRE(norm(d1s - scpack::box::affine_shear(d0, dg)) < 1e-12);
    }
    // volume
    PeriodicBox<double> b;
    b.edge = 3;
    b.strain = 0.3;
    CHECK(b.volume() == Approx(27.0).epsilon(1e-15));
}
