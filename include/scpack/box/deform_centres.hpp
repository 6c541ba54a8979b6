#pragma once
// One affine step of a packing's box and centres on a backend (deformation.hpp): the box is
// mapped on the host, checked against the pair reach, and the centres are mapped on the
// device, where the rods are also put at rest. Orientations are untouched. The caller owns
// everything that follows the box (the cell grid, the forces).

#include <cstddef>
#include <sstream>

#include "scpack/box/deformation.hpp"
#include "scpack/core/error.hpp"

namespace scpack::box
{

// The box after the step. Throws scpack::Error, before anything moved, if the minimum image
// would no longer hold for rods that interact up to `pair_reach` (l_max + d_max + skin).
template <class Backend, class Real>
PeriodicBox<Real> deform_centres(Backend const& be, AffineStep<Real> const& step, PeriodicBox<Real> const& box,
                                 Real pair_reach, std::size_t n, Vec3<Real>* pos, Vec3<Real>* vel, Vec3<Real>* angmom)
{
    PeriodicBox<Real> const deformed = step.apply(box);
    if (!(pair_reach < deformed.max_min_image_reach()))
    {
        std::ostringstream os;
        os << "scpack::Minimizer::deform: after " << to_string(step.kind) << " by " << double(step.dgamma)
           << " (edge " << double(deformed.edge) << ", strain " << double(deformed.strain)
           << ") the minimum image no longer holds for the pair reach " << double(pair_reach);
        throw Error(os.str());
    }
    Real const shear = step.kind == Deformation::shear ? step.dgamma : Real(0);
    be.for_each(n, AffineMapCentres<Real>{pos, vel, angmom, deformed, step.scale(), shear});
    return deformed;
}

} // namespace scpack::box
