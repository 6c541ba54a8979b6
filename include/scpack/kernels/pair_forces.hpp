#pragma once
// Contact forces, torques and energies: one thread per rod over its full neighbour list, so
// thread i writes only slot i (no atomics); each pair is evaluated by both participants in
// canonical order (contact/pair_geometry.hpp), so f_ji = -f_ij exactly.

#include "scpack/contact/harmonic_contact.hpp"
#include "scpack/core/atomic.hpp"
#include "scpack/core/error.hpp"
#include "scpack/core/views.hpp"
#include "scpack/minimize/fire_state.hpp"

namespace scpack::kernels
{

// Damped: whether c_n != 0 (the velocity term is compiled out otherwise).
// KickAfter: fuse the second half kick (only without damping: damping reads j's velocity).
template <class Real, bool Damped, bool KickAfter> struct PairForces
{
    ParticleView<Real> p;
    NeighborView nbrs;
    box::PeriodicBox<Real> box;
    contact::ContactParams<Real> params;
    minimize::FireState<Real> const* fire; // dt for the fused kick
    Real inv_mass;
    int* flags; // thread 0 counts the rebuild and clears REBUILD_NEEDED: every build kernel has run

    SCPACK_HD void operator()(int i) const
    {
        static_assert(!(Damped && KickAfter), "damping reads neighbours' velocities: kick separately");
        if (i == 0 && (flags[0] & REBUILD_NEEDED))
        {
            flags[1] += 1; // rebuild counter, read by the host
            atomic_fetch_and(flags, ~int(REBUILD_NEEDED));
        }
        Vec3<Real> F{0, 0, 0}, T{0, 0, 0};
        Real e = Real(0);
        Real const di = p.diam[i];
        Vec3<Real> const ui = p.axis[i];
        int const m = nbrs.count[i];
        int const* list = nbrs.list + i * nbrs.stride;
        for (int k = 0; k < m; ++k)
        {
            int const j = list[k];
            Real const dij = contact::pair_contact_distance(di, p.diam[j]);
            contact::PairGeometry<Real> g;
            if (!contact::pair_geometry(i, j, p.pos, p.axis, p.half_len, dij, box, params.near_parallel, g))
                continue;
            Real const overlap = dij - g.dist;
            Real fn = params.k_n * overlap;
            if constexpr (Damped)
            {
                Vec3<Real> const wi = p.inv_inertia[i] * p.angmom[i];
                Vec3<Real> const wj = p.inv_inertia[j] * p.angmom[j];
                Vec3<Real> const vc = p.vel[i] + cross(wi, g.s_i * ui) - p.vel[j] - cross(wj, g.s_j * p.axis[j]);
                fn -= params.c_n * dot(vc, g.normal);
            }
            Vec3<Real> const f = fn * g.normal;
            F += f;
            T += cross(g.s_i * ui, f);
            e += Real(0.25) * params.k_n * overlap * overlap; // half of k delta^2 / 2
        }
        p.force[i] = F;
        p.torque[i] = T;
        p.energy[i] = e;
        if constexpr (KickAfter)
        {
            Real const h = Real(0.5) * fire->dt;
            p.vel[i] += (h * inv_mass) * F;
            p.angmom[i] += h * T;
        }
    }
};

} // namespace scpack::kernels
