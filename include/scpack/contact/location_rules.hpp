#pragma once
// The pair rule of the near-parallel rules that move the contact location (exact,
// linear_theta, smooth_theta, lateral_miss: geometry/segment_distance.hpp): one harmonic
// contact at the location the rule picks. Registered in contact/pair_rules.hpp.

#include "scpack/box/periodic_box.hpp"
#include "scpack/contact/harmonic_contact.hpp"
#include "scpack/core/views.hpp"

namespace scpack::contact
{

struct LocationRules
{
    static constexpr bool serves(geometry::NearParallelRule r)
    {
        using R = geometry::NearParallelRule;
        return r == R::exact || r == R::linear_theta || r == R::smooth_theta || r == R::lateral_miss;
    }

    // One contact point, so the normal velocity term (c_n > 0) is defined.
    static constexpr bool damps = true;

    // Rods i and j touching at contact distance d: false when they do not.
    template <bool Damped, class Real>
    SCPACK_HD static bool evaluate(ParticleView<Real> const& p, int i, int j, Real d, box::PeriodicBox<Real> const& box,
                                   ContactParams<Real> const& prm, PairContact<Real>& c)
    {
        PairGeometry<Real> g;
        if (!pair_geometry(i, j, p.pos, p.axis, p.half_len, d, box, prm.near_parallel, g))
            return false;
        Real v_n = Real(0);
        if constexpr (Damped)
            v_n = contact_normal_velocity(p, i, j, g);
        c = harmonic_contact<Damped>(prm, g, d, p.axis[i], v_n);
        return true;
    }

    // A single harmonic contact is described by evaluate() already.
    template <class Real> SCPACK_HD static void describe(ContactParams<Real> const&, PairContact<Real>&) {}
};

} // namespace scpack::contact
