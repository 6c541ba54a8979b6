#pragma once
// The rods of one packing on a backend: the per-rod device arrays, their upload (with or
// without canonicalisation), their download in the caller's order, the batch snapshot that an
// overflowing batch is repeated from, and the gather that puts them in another order
// (neighbor/rod_order.hpp). It knows no step and no list: Minimizer composes it with them.

#include <algorithm>
#include <cstddef>
#include <sstream>
#include <vector>

#include "scpack/core/error.hpp"
#include "scpack/core/views.hpp"
#include "scpack/geometry/spherocylinder.hpp"
#include "scpack/kernels/reorder.hpp"
#include "scpack/kernels/rigid_body.hpp"
#include "scpack/neighbor/rod_order.hpp"
#include "scpack/packing.hpp"

namespace scpack::minimize
{

// The sizes a packing's rods span, read on the host before anything is uploaded (the skin and
// the minimum-image check need them).
template <class Real> struct RodExtent
{
    std::size_t n = 0;
    Real h_max = 0, d_max = 0, d_min = 1; // largest half-length, largest and smallest diameter
    double lever = 1; // mean half-length (mean radius for spheres): the torque residual's lever

    Real reach_without_skin() const { return Real(2) * h_max + d_max; }
};

template <class Real> RodExtent<Real> rod_extent(Packing<Real> const& p)
{
    std::size_t const n = p.size();
    SCPACK_REQUIRE(n >= 2, "scpack::Minimizer: the packing needs at least 2 rods");
    SCPACK_REQUIRE(p.quat.size() == n && p.diam.size() == n && p.length.size() == n,
                   "scpack::Minimizer: pos, quat, diam and length must have the same size");
    RodExtent<Real> e;
    e.n = n;
    e.d_min = p.diam[0];
    double h_sum = 0, d_sum = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
        SCPACK_REQUIRE(p.diam[i] > 0 && p.length[i] >= 0, "scpack::Minimizer: rod diameters must be > 0 and lengths >= 0");
        Real const half = Real(0.5) * p.length[i];
        e.h_max = std::max(e.h_max, half);
        e.d_max = std::max(e.d_max, p.diam[i]);
        e.d_min = std::min(e.d_min, p.diam[i]);
        h_sum += half;
        d_sum += p.diam[i];
    }
    e.lever = h_sum > 0 ? h_sum / double(n) : 0.5 * d_sum / double(n);
    return e;
}

// The minimum image (each pair interacts through one image at most) needs half the box edge
// above l_max + d_max + skin.
template <class Real> void require_minimum_image(RodExtent<Real> const& e, box::PeriodicBox<Real> const& box, Real skin)
{
    Real const reach = e.reach_without_skin() + skin;
    if (reach < box.max_min_image_reach())
        return;
    std::ostringstream os;
    os << "scpack::Minimizer: box edge " << box.edge << " is too small for rods of length " << 2 * e.h_max
       << " and diameter " << e.d_max << " with skin " << skin
       << ": the minimum image needs half the edge above l_max + d_max + skin = " << reach;
    throw Error(os.str());
}

template <class Backend, class Real> class ParticleState
{
    template <class T> using DVec = typename Backend::template vector<T>;

    // The arrays a step changes: what the batch snapshot keeps.
    struct Moving
    {
        DVec<Vec3<Real>> pos, axis, vel, angmom, force, torque;
        DVec<Quat<Real>> quat;
        DVec<Real> energy;
    };
    // f(a.x, b.x) for each array of Moving, in one fixed order.
    template <class A, class B, class F> static void pairwise(A& a, B& b, F const& f)
    {
        f(a.pos, b.pos);
        f(a.quat, b.quat);
        f(a.axis, b.axis);
        f(a.vel, b.vel);
        f(a.angmom, b.angmom);
        f(a.force, b.force);
        f(a.torque, b.torque);
        f(a.energy, b.energy);
    }

  public:
    std::size_t size() const { return diam_host_.size(); }
    neighbor::RodPermutation const& order() const { return order_; }

    // canonicalise: wrap centres, renormalise quaternions, drop axial angular momentum (a new
    // packing); false uploads the arrays bit for bit (a checkpoint written by this class). The
    // layout is the caller's order afterwards.
    void upload(Backend const& be, Packing<Real> const& p, Real mass, bool canonicalise)
    {
        std::size_t const n = p.size();
        diam_host_ = p.diam;
        length_host_ = p.length;
        std::vector<Vec3<Real>> pos(n), axis(n), vel(n), L(n); // vel, L: at rest unless given
        std::vector<Quat<Real>> quat(n);
        std::vector<Real> half(n), inv_i(n);
        for (std::size_t i = 0; i < n; ++i)
        {
            pos[i] = canonicalise ? p.box.wrap(p.pos[i]) : p.pos[i];
            quat[i] = canonicalise ? normalized(p.quat[i]) : p.quat[i];
            axis[i] = body_axis(quat[i]);
            half[i] = Real(0.5) * p.length[i];
            auto const in = geometry::sc_inertia(double(mass), double(p.diam[i]), double(p.length[i]));
            inv_i[i] = Real(1.0 / in.perpendicular);
            if (!p.vel.empty())
                vel[i] = p.vel[i];
            if (!p.angmom.empty())
                L[i] = canonicalise ? kernels::remove_axial(p.angmom[i], axis[i]) : p.angmom[i];
        }
        be.upload(pos, live_.pos);
        be.upload(quat, live_.quat);
        be.upload(axis, live_.axis); // body_axis gives the device's bits on the host (explicit FMAs)
        be.upload(vel, live_.vel);
        be.upload(L, live_.angmom);
        be.upload(half, half_len_);
        be.upload(p.diam, diam_);
        be.upload(inv_i, inv_inertia_);
        be.resize(live_.force, n);
        be.resize(live_.torque, n);
        be.resize(live_.energy, n);
        order_.reset();
    }

    // Positions, orientations, velocities and angular momenta in the caller's order.
    Packing<Real> download(Backend const& be, box::PeriodicBox<Real> const& box) const
    {
        Packing<Real> p;
        p.box = box;
        be.download(live_.pos, p.pos);
        be.download(live_.quat, p.quat);
        be.download(live_.vel, p.vel);
        be.download(live_.angmom, p.angmom);
        order_.to_caller_order(p.pos);
        order_.to_caller_order(p.quat);
        order_.to_caller_order(p.vel);
        order_.to_caller_order(p.angmom);
        p.diam = diam_host_;
        p.length = length_host_;
        return p;
    }

    void download_forces(Backend const& be, std::vector<Vec3<Real>>& f, std::vector<Vec3<Real>>& t) const
    {
        be.download(live_.force, f);
        be.download(live_.torque, t);
        order_.to_caller_order(f);
        order_.to_caller_order(t);
    }

    std::vector<Vec3<Real>> caller_positions(Backend const& be) const
    {
        std::vector<Vec3<Real>> pos;
        be.download(live_.pos, pos);
        order_.to_caller_order(pos);
        return pos;
    }

    ParticleView<Real> view(Backend const& be)
    {
        return {be.data(live_.pos),    be.data(live_.quat),   be.data(live_.axis),   be.data(live_.vel),
                be.data(live_.angmom), be.data(live_.force),  be.data(live_.torque), be.data(live_.energy),
                be.data(diam_),        be.data(half_len_),    be.data(inv_inertia_)};
    }

    // The reference of the neighbour list's skin test starts at the uploaded positions.
    void copy_centres_and_axes(Backend const& be, DVec<Vec3<Real>>& pos, DVec<Vec3<Real>>& axis) const
    {
        be.copy(live_.pos, pos);
        be.copy(live_.axis, axis);
    }

    void snapshot(Backend const& be)
    {
        pairwise(live_, saved_, [&](auto const& from, auto& to) { be.copy(from, to); });
    }
    void restore_snapshot(Backend const& be)
    {
        pairwise(saved_, live_, [&](auto const& from, auto& to) { be.copy(from, to); });
    }

    // Make device slot k hold caller rod order[k]; false if the layout already was `order`.
    // Device slots index the neighbour lists: after a true, the caller rebuilds them.
    bool reorder(Backend const& be, std::vector<int> const& order)
    {
        std::vector<int> const from = order_.gather_from(order);
        if (from.empty())
            return false;
        be.upload(from, reorder_from_);
        snapshot(be); // the batch snapshot's buffers are free between batches: the gather's source
        be.copy(diam_, s_diam_);
        be.copy(half_len_, s_half_len_);
        be.copy(inv_inertia_, s_inv_inertia_);
        be.for_each(size(), kernels::ReorderRods<Real>{view(be), be.data(saved_.pos), be.data(saved_.quat),
                                                       be.data(saved_.axis), be.data(saved_.vel),
                                                       be.data(saved_.angmom), be.data(saved_.force),
                                                       be.data(saved_.torque), be.data(saved_.energy),
                                                       be.data(s_diam_), be.data(s_half_len_),
                                                       be.data(s_inv_inertia_), be.data(diam_), be.data(half_len_),
                                                       be.data(inv_inertia_), be.data(reorder_from_)});
        order_.set(order);
        return true;
    }

  private:
    Moving live_, saved_;
    DVec<Real> diam_, half_len_, inv_inertia_;       // the rods' shapes: fixed but for the order
    DVec<Real> s_diam_, s_half_len_, s_inv_inertia_; // their copies, the gather's source
    DVec<int> reorder_from_;
    std::vector<Real> diam_host_, length_host_;
    neighbor::RodPermutation order_;
};

} // namespace scpack::minimize
