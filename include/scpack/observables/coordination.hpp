#pragma once
// The contact-counting rules of one packing (docs/conventions.md, "Observables of one packing"),
// in one place for the engine's observables (contact_stats.hpp) and for sc_analyze, which
// recounts them from the contacts stored in a packing file. Host code.
//
//   N_r  rattlers: rods without contacts (the paper's rule)
//   z    = 2 N_c / (N - N_r);  z_e end incidences per non-rattler;  z_s = z - z_e
//   N_ec rods with contacts at both ends;  f = N_ec / (N - N_r);  z_c = 8 + 2 f;  dz = z - z_c
// With no non-rattler, z, z_e, z_s and f stay 0 (and z_c = 8, dz = -8).

#include <cstddef>
#include <vector>

namespace scpack::observables
{

struct Coordination
{
    long long n = 0;
    long long contacts = 0;      // N_c
    long long rattlers = 0;      // N_r
    long long both_end_rods = 0; // N_ec
    double z = 0, z_e = 0, z_s = 0;
    double f = 0, z_c = 0, dz = 0;
};

// Contacts are added one by one; end_i is where the contact sits on rod i: +1 or -1 at its plus
// or minus end cap, 0 on its cylindrical side.
class CoordinationCounter
{
  public:
    explicit CoordinationCounter(std::size_t n) : degree_(n, 0), plus_end_(n, 0), minus_end_(n, 0) {}

    void add(std::size_t i, int end_i, std::size_t j, int end_j)
    {
        ++contacts_;
        count(i, end_i);
        count(j, end_j);
    }

    Coordination result() const
    {
        Coordination c;
        std::size_t const n = degree_.size();
        c.n = static_cast<long long>(n);
        c.contacts = contacts_;
        for (std::size_t i = 0; i < n; ++i)
        {
            c.rattlers += degree_[i] == 0;
            c.both_end_rods += plus_end_[i] > 0 && minus_end_[i] > 0;
        }
        double const active = double(c.n - c.rattlers);
        if (active > 0)
        {
            c.z = 2.0 * double(c.contacts) / active;
            c.z_e = double(end_incidences_) / active;
            c.z_s = c.z - c.z_e;
            c.f = double(c.both_end_rods) / active;
        }
        c.z_c = 8.0 + 2.0 * c.f;
        c.dz = c.z - c.z_c;
        return c;
    }

  private:
    void count(std::size_t i, int end)
    {
        degree_[i] += 1;
        if (end == 0)
            return;
        ++end_incidences_;
        (end > 0 ? plus_end_ : minus_end_)[i] += 1;
    }

    std::vector<int> degree_, plus_end_, minus_end_;
    long long contacts_ = 0, end_incidences_ = 0;
};

} // namespace scpack::observables
