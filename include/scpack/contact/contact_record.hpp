#pragma once
// One contact of a packing as the observables and the files see it (each pair once, i < j).

#include "scpack/contact/pair_contact.hpp"
#include "scpack/contact/pair_geometry.hpp"
#include "scpack/core/vec.hpp"

namespace scpack::contact
{

template <class Real> struct ContactRecord
{
    int i, j;
    Real overlap;       // delta_ij
    Vec3<Real> normal;  // n_ij, from j to i
    Real s_i, s_j;      // contact location used by the model
    int end_i, end_j;   // +1 / -1: at that end of the rod, 0: side
    Vec3<Real> force;   // f_ij, force on i
    Vec3<Real> com_sep; // R_ij of the interacting images
    Vec3<int> image;    // image shift (R_ij = R_i - R_j - H image)
};

// The record of a described contact (PairContact after its rule's describe()); h_i, h_j the
// half-lengths, on which end or side is judged.
template <class Real>
SCPACK_HD inline ContactRecord<Real> make_record(int i, int j, PairContact<Real> const& c, Real h_i, Real h_j)
{
    ContactRecord<Real> r;
    r.i = i;
    r.j = j;
    r.overlap = c.overlap;
    r.normal = c.normal;
    r.s_i = c.s_i;
    r.s_j = c.s_j;
    r.end_i = end_flag(c.s_i, h_i);
    r.end_j = end_flag(c.s_j, h_j);
    r.force = c.force;
    r.com_sep = c.com_sep;
    r.image = c.image;
    return r;
}

} // namespace scpack::contact
