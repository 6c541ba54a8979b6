// The OpenMP backend's Verlet list from sub-segment cells (neighbor/segment_cells.hpp) against an
// all-pairs search written here (every rod pair, the nearest of the lattice images, backbone
// distance below d_ij + skin), and against the device passes of the same VerletList: the same
// set of neighbours per rod, each once, in ascending order; the same whatever the thread count.
// Scenes: long bidisperse rods (alpha 10, the pieces' cells well inside the box), the same
// box sheared (Lees-Edwards tilt), spheres with rods, and a box too small for the full stencil.
#include "catch_compat.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "harness/scenes.hpp"
#include "scpack/backends/openmp.hpp"
#include "scpack/scpack.hpp"

using namespace scpack;

namespace
{
using Be = backends::OpenMP;
using List = neighbor::VerletList<Be, double>;

struct Scene
{
    Packing<double> p;
    std::vector<Vec3<double>> pos, axis, vel, angmom, force, torque;
    std::vector<Quat<double>> quat;
    std::vector<double> energy, diam, half, inv_inertia;

    explicit Scene(Packing<double> const& in) : p(in)
    {
        std::size_t const n = p.size();
        for (std::size_t i = 0; i < n; ++i)
        {
            pos.push_back(p.box.wrap(p.pos[i]));
            quat.push_back(normalized(p.quat[i]));
            axis.push_back(body_axis(quat.back()));
            diam.push_back(p.diam[i]);
            half.push_back(0.5 * p.length[i]);
        }
        vel.assign(n, {0, 0, 0});
        angmom = force = torque = vel;
        energy.assign(n, 0);
        inv_inertia.assign(n, 1);
    }
    ParticleView<double> view()
    {
        return {pos.data(),    quat.data(),   axis.data(), vel.data(),  angmom.data(),     force.data(),
                torque.data(), energy.data(), diam.data(), half.data(), inv_inertia.data()};
    }
};

using Lists = std::vector<std::vector<int>>;

Lists build(Scene& s, double skin, bool segments, int threads)
{
    Be be(threads);
    std::size_t const n = s.p.size();
    double const h_max = 0.5 * s.p.max_length();
    double const d_max = *std::max_element(s.diam.begin(), s.diam.end());
    List list;
    list.set_segment_cells(segments);
    list.setup(be, s.p.box, n, h_max, d_max, skin);
    list.reference_pos_array().resize(n);
    list.reference_axis_array().resize(n);
    ParticleView<double> const v = s.view();
    do
    {
        list.flag_rebuild(be);
        list.build(be, v);
        be.for_each(n, list.epilogue(be)); // the force pass's share of the rebuild: clear the cells
        be.for_each(1, list.finish(be));
    } while (list.grow_if_overflowed(be));
    REQUIRE(list.segment_cells() == segments);
    NeighborView const nv = list.view(be);
    Lists out(n);
    for (std::size_t i = 0; i < n; ++i)
        out[i].assign(nv.list + i * std::size_t(nv.stride), nv.list + i * std::size_t(nv.stride) + nv.count[i]);
    return out;
}

// Rod pairs within d_ij + skin, and those within 1e-9 of it (either answer right).
void all_pairs(Scene const& s, double skin, Lists& near, Lists& marginal)
{
    std::size_t const n = s.p.size();
    near.assign(n, {});
    marginal.assign(n, {});
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j)
        {
            if (i == j)
                continue;
            Vec3<double> const r0 = test_harness::brute_image(s.p.box.edge, s.p.box.strain, s.pos[i] - s.pos[j]);
            double const cut = 0.5 * (s.diam[i] + s.diam[j]) + skin;
            auto const c = geometry::closest_points_exact(r0, s.axis[i], s.half[i], s.axis[j], s.half[j]);
            double const dist = std::sqrt(c.dist2);
            if (std::abs(dist - cut) < 1e-9)
                marginal[i].push_back(int(j));
            else if (dist < cut)
                near[i].push_back(int(j));
        }
}

void check_scene(Packing<double> const& p, double skin, bool expect_full_stencil)
{
    Scene s(p);
    Lists const seg = build(s, skin, true, 1), seg2 = build(s, skin, true, 2), dev = build(s, skin, false, 1);
    Lists near, marginal;
    all_pairs(s, skin, near, marginal);
    neighbor::SegmentCells<double> cells;
    cells.setup(p.box, 0.5 * p.max_length(), *std::max_element(s.diam.begin(), s.diam.end()), skin);
    CHECK(cells.grid().full_stencil() == expect_full_stencil);
    std::size_t entries = 0, missing = 0, extra = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        INFO("rod " << i);
        REQUIRE(std::is_sorted(seg[i].begin(), seg[i].end()));
        REQUIRE(std::adjacent_find(seg[i].begin(), seg[i].end()) == seg[i].end()); // each once
        REQUIRE(seg[i] == seg2[i]); // the thread count changes nothing
        std::vector<int> d = dev[i];
        std::sort(d.begin(), d.end());
        REQUIRE(seg[i] == d); // the same set as the device passes
        for (int j : near[i])
            missing += !std::binary_search(seg[i].begin(), seg[i].end(), j);
        for (int j : seg[i])
            extra += !std::binary_search(near[i].begin(), near[i].end(), j) &&
                     std::find(marginal[i].begin(), marginal[i].end(), j) == marginal[i].end();
        entries += seg[i].size();
    }
    INFO("list entries " << entries);
    REQUIRE(entries > 4 * p.size()); // a scene with neighbours to find
    CHECK(missing == 0);
    CHECK(extra == 0);
}

init::RandomPackingSpec long_rods()
{
    init::RandomPackingSpec s;
    s.n = 700;
    s.alpha = 10;
    s.phi = 0.3;
    s.seed = 5;
    return s;
}
} // namespace

TEST_CASE("sub-segment cells list every rod within the skin: alpha 10, bidisperse", "[neighbors][segments]")
{
    check_scene(init::random_packing(long_rods()), 0.8, true);
}

TEST_CASE("sub-segment cells in a sheared (Lees-Edwards) box", "[neighbors][segments]")
{
    Packing<double> p = init::random_packing(long_rods());
    p.box.strain = 0.37; // the rows of cells lean; a row's y and z stay those of its cells
    check_scene(p, 0.5, true);
}

TEST_CASE("sub-segment cells with spheres among the rods", "[neighbors][segments]")
{
    init::RandomPackingSpec s;
    s.n = 600;
    s.alpha = 3;
    s.phi = 0.5;
    s.seed = 2;
    Packing<double> p = init::random_packing(s);
    for (std::size_t i = 0; i < p.size(); i += 3)
        p.length[i] = 0; // a sphere is one piece, its centre
    check_scene(p, 0.3, true);
}

TEST_CASE("sub-segment cells in a box of fewer than five cells a side", "[neighbors][segments]")
{
    init::RandomPackingSpec s;
    s.n = 240; // edge ~16: twice the pair reach (the minimum image holds), 4 piece cells a side
    s.alpha = 4;
    s.phi = 0.4;
    s.seed = 7;
    check_scene(init::random_packing(s), 0.8, false);
}
