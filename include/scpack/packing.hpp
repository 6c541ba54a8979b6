#pragma once
// Host-side description of a configuration: the box and the rods' state. This is what
// initialisers produce, what the minimiser uploads and downloads, and what tools write.

#include <cstddef>
#include <vector>

#include "scpack/box/periodic_box.hpp"
#include "scpack/core/vec.hpp"
#include "scpack/geometry/spherocylinder.hpp"

namespace scpack
{

template <class Real> struct Packing
{
    box::PeriodicBox<Real> box{};
    std::vector<Vec3<Real>> pos;   // centres
    std::vector<Quat<Real>> quat;  // orientations (axis = body z)
    std::vector<Real> diam;        // d_i
    std::vector<Real> length;      // cylinder length l_i
    std::vector<Vec3<Real>> vel;   // optional: empty means at rest
    std::vector<Vec3<Real>> angmom; // optional: lab-frame angular momentum

    std::size_t size() const { return pos.size(); }

    double solid_volume() const
    {
        double v = 0;
        for (std::size_t i = 0; i < size(); ++i)
            v += geometry::sc_volume(double(diam[i]), double(length[i]));
        return v;
    }

    double volume_fraction() const { return solid_volume() / double(box.volume()); }

    Real max_length() const
    {
        Real m = 0;
        for (Real l : length)
            m = l > m ? l : m;
        return m;
    }
    Real max_diam() const
    {
        Real m = 0;
        for (Real d : diam)
            m = d > m ? d : m;
        return m;
    }
};

} // namespace scpack
