#pragma once
// Affine box deformations of the quasistatic protocols (docs/moduli.md), as a host map of the
// box and a device kernel over the centres:
//
//   bulk:  dV/V = -dgamma. The edge and every centre are scaled by s = (1 - dgamma)^(1/3),
//          so the fractional coordinates are unchanged.
//   shear: x += dgamma y with the Lees-Edwards strain raised by dgamma (the tilt of the cell
//          matrix), which again leaves every fractional coordinate unchanged.
//
// Orientations and lengths are unchanged. The deformed rods start the next minimisation at
// rest: velocities and angular momenta are zeroed (a quasistatic step has no inertia).

#include <cmath>

#include "scpack/box/periodic_box.hpp"
#include "scpack/core/macros.hpp"
#include "scpack/core/vec.hpp"

namespace scpack::box
{

enum class Deformation
{
    bulk,  // dV/V = -dgamma (compression for dgamma > 0)
    shear, // x += dgamma y (Lees-Edwards)
};

inline char const* to_string(Deformation d) { return d == Deformation::bulk ? "bulk" : "shear"; }

// One affine step: the box after it and the map of a centre.
template <class Real> struct AffineStep
{
    Deformation kind = Deformation::bulk;
    Real dgamma = 0;

    // scale of centres and edge under bulk (1 under shear)
    Real scale() const { return kind == Deformation::bulk ? Real(std::cbrt(1.0 - double(dgamma))) : Real(1); }

    PeriodicBox<Real> apply(PeriodicBox<Real> b) const
    {
        if (kind == Deformation::bulk)
            b.edge *= scale();
        else
            b.strain += dgamma;
        return b;
    }
};

// Device kernel: map centre i affinely into the deformed box, wrap it (round-off can leave a
// centre a few ulps outside the primary cell), and put the rod at rest.
template <class Real> struct AffineMapCentres
{
    Vec3<Real>* pos;
    Vec3<Real>* vel;
    Vec3<Real>* angmom;
    PeriodicBox<Real> deformed; // the box after the step
    Real scale;                 // bulk: s; shear: 1
    Real dgamma_shear;          // shear: dgamma; bulk: 0

    SCPACK_HD void operator()(int i) const
    {
        Vec3<Real> const r = pos[i];
        Vec3<Real> const m = dgamma_shear != Real(0) ? affine_shear(r, dgamma_shear) : affine_compress(r, scale);
        pos[i] = deformed.wrap(m);
        vel[i] = Vec3<Real>{0, 0, 0};
        angmom[i] = Vec3<Real>{0, 0, 0};
    }
};

} // namespace scpack::box
