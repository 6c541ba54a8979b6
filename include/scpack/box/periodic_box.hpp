#pragma once
// Cubic periodic box of edge L with an optional Lees-Edwards shear strain gamma.
//
// Lees-Edwards boundaries are expressed as a tilted (triclinic) box, as in HOOMD's BoxDim:
// the cell matrix is H = L [[1, gamma, 0], [0, 1, 0], [0, 0, 1]], so the image across the
// y faces is shifted by gamma L along x (the shear flow is x, gradient y). Fractional
// coordinates f = H^-1 r live in [0, 1)^3. A shear step is "x += dgamma y" together with
// gamma += dgamma, which keeps every particle's fractional coordinates fixed.

#include <cmath>

#include "scpack/core/macros.hpp"
#include "scpack/core/vec.hpp"

namespace scpack::box
{

template <class Real> struct PeriodicBox
{
    Real edge = Real(1);  // L
    Real strain = Real(0); // gamma (Lees-Edwards tilt xy)

    SCPACK_INLINE Real volume() const { return edge * edge * edge; }

    // Cartesian -> fractional
    SCPACK_INLINE Vec3<Real> fractional(Vec3<Real> r) const
    {
        Real const inv = Real(1) / edge;
        return {(r.x - strain * r.y) * inv, r.y * inv, r.z * inv};
    }

    // fractional -> cartesian
    SCPACK_INLINE Vec3<Real> cartesian(Vec3<Real> f) const
    {
        return {edge * (f.x + strain * f.y), edge * f.y, edge * f.z};
    }

    // Minimum image of a separation vector; `image` receives the integer lattice shift that was
    // subtracted (in units of the box vectors), so dr_out = dr - H image.
    SCPACK_INLINE Vec3<Real> min_image(Vec3<Real> dr, Vec3<int>* image = nullptr) const
    {
        using std::rint; // unqualified: core/dual.hpp's Dual brings its own
        Real const inv = Real(1) / edge;
        // y first: crossing a y face also shifts x by gamma L (the Lees-Edwards offset)
        Real const ny = rint(dr.y * inv);
        dr.y -= ny * edge;
        dr.x -= ny * strain * edge;
        Real const nx = rint(dr.x * inv);
        dr.x -= nx * edge;
        Real const nz = rint(dr.z * inv);
        dr.z -= nz * edge;
        if (image)
            *image = {int(nx), int(ny), int(nz)};
        return dr;
    }

    // Wrap a position into the primary cell (fractional coordinates in [0, 1)).
    SCPACK_INLINE Vec3<Real> wrap(Vec3<Real> r) const
    {
        Vec3<Real> f = fractional(r);
        f.x -= std::floor(f.x);
        f.y -= std::floor(f.y);
        f.z -= std::floor(f.z);
        // floor can leave exactly 1 after round-off of a tiny negative value
        if (f.x >= Real(1)) f.x = Real(0);
        if (f.y >= Real(1)) f.y = Real(0);
        if (f.z >= Real(1)) f.z = Real(0);
        return cartesian(f);
    }

    // Largest pair reach for which min_image is the true nearest image: half the shortest
    // distance between opposite faces of the tilted cell.
    SCPACK_INLINE Real max_min_image_reach() const
    {
        return Real(0.5) * edge / std::sqrt(Real(1) + strain * strain);
    }
};

// Affine maps of a centre under box deformations (orientations and lengths unchanged).
template <class Real> SCPACK_INLINE Vec3<Real> affine_compress(Vec3<Real> r, Real scale)
{
    return scale * r;
}

template <class Real> SCPACK_INLINE Vec3<Real> affine_shear(Vec3<Real> r, Real dgamma)
{
    return {r.x + dgamma * r.y, r.y, r.z};
}

} // namespace scpack::box
