#include "fixture_file.hpp"

#include "../../tools/sc_jam/h5util.hpp"
#include "scpack/observables/contact_stats.hpp"

namespace fixtures
{
namespace
{

namespace h5 = scjam::h5;
using h5::Handle;

void write3(hid_t g, std::string const& name, std::vector<scpack::Vec3<double>> const& v)
{
    std::vector<double> f;
    for (auto const& a : v)
        f.insert(f.end(), {a.x, a.y, a.z});
    h5::write(g, name, f.data(), {hsize_t(v.size()), 3});
}

scpack::Packing<double> packing_of(Fixture const& fx)
{
    scpack::Packing<double> p;
    p.box.edge = fx.edge;
    std::size_t const n = fx.diam.size();
    for (std::size_t i = 0; i < n; ++i) // rods on a diagonal, along z: positions are not analysed
    {
        double const t = fx.edge * (double(i) + 0.5) / double(n);
        p.pos.push_back({t, t, t});
        p.quat.push_back({1, 0, 0, 0});
    }
    p.diam = fx.diam;
    p.length = fx.length;
    return p;
}

void write_contacts(hid_t f, std::vector<Contact> const& cs)
{
    Handle g = h5::create_group(f, "contacts");
    std::vector<int> i, j, ei, ej, img;
    std::vector<double> ov, si, sj;
    std::vector<scpack::Vec3<double>> nrm, frc, sep;
    for (auto const& c : cs)
    {
        i.push_back(c.i), j.push_back(c.j), ei.push_back(c.end_i), ej.push_back(c.end_j);
        img.insert(img.end(), {c.image.x, c.image.y, c.image.z});
        ov.push_back(c.overlap), si.push_back(c.s_i), sj.push_back(c.s_j);
        nrm.push_back(c.normal), frc.push_back(c.force), sep.push_back(c.com_sep);
    }
    h5::write(g, "i", i);
    h5::write(g, "j", j);
    h5::write(g, "overlap", ov);
    write3(g, "normal", nrm);
    h5::write(g, "s_i", si);
    h5::write(g, "s_j", sj);
    h5::write(g, "end_i", ei);
    h5::write(g, "end_j", ej);
    write3(g, "force", frc);
    h5::write(g, "image", img.data(), {hsize_t(cs.size()), 3});
    write3(g, "com_separation", sep);
}

void write_observables(hid_t f, scpack::observables::PackingObservables const& o, double z_scale)
{
    Handle g = h5::create_group(f, "observables");
    h5::attr_string(g, "geometry", "model");
    h5::write_scalar<long long>(g, "N", o.n);
    h5::write_scalar<long long>(g, "N_c", o.contacts);
    h5::write_scalar<long long>(g, "N_r", o.rattlers);
    h5::write_scalar(g, "z", o.z * z_scale);
    h5::write_scalar(g, "z_e", o.z_e);
    h5::write_scalar(g, "z_s", o.z_s);
    h5::write_scalar<long long>(g, "N_ec", o.both_end_rods);
    h5::write_scalar(g, "f", o.f);
    h5::write_scalar(g, "z_c", o.z_c);
    h5::write_scalar(g, "dz", o.dz);
    h5::write(g, "P", &o.pressure_tensor[0][0], {3, 3});
    h5::write(g, "P_side", &o.pressure_tensor_side[0][0], {3, 3});
    h5::write_scalar(g, "p", o.p);
    h5::write_scalar(g, "p_s", o.p_s);
    h5::write_scalar(g, "sigma", o.sigma);
    h5::write_scalar(g, "sigma_s", o.sigma_s);
    h5::write_scalar(g, "E", o.energy);
    h5::write_scalar(g, "mean_sq_overlap", o.mean_sq_overlap);
    h5::write_scalar(g, "phi", o.phi);
    h5::write_scalar(g, "volume", o.volume);
}

void write_series(hid_t parent, Series const& s)
{
    bool const bulk = s.kind == "bulk";
    Handle g = h5::create_group(parent, s.kind);
    h5::write(g, "strain", s.strain);
    h5::write(g, bulk ? "p" : "sigma", s.stress);
    h5::write(g, bulk ? "p_s" : "sigma_s", s.side);
    h5::write(g, "branch", s.branch);
    h5::write(g, "broken", s.broken);
    h5::write(g, "status", std::vector<int>(s.strain.size(), 0));
    std::string const m = bulk ? "K" : "mu";
    h5::write_scalar(g, m, s.stored_modulus);
    h5::write_scalar(g, m + "_err", 0.0);
}

void write_spectrum(hid_t parent, Spectrum const& s)
{
    Handle g = h5::create_group(parent, "spectrum");
    h5::write(g, "omega2", s.omega2);
    h5::write(g, "weight_sliding", s.sliding);
    h5::write(g, "weight_transverse", s.transverse);
    h5::write(g, "weight_rotation", s.rotation);
    h5::write_scalar(g, "zero_modes", s.zero_modes);
    h5::write_scalar(g, "negative_modes", s.negative_modes);
    h5::write_scalar(g, "predicted_zero_modes", s.predicted_zero_modes);
    h5::write_scalar(g, "predicted_sliding", s.predicted_sliding);
    h5::write_scalar(g, "predicted_rattlers", s.predicted_rattlers);
    h5::write_scalar(g, "predicted_turning", s.predicted_turning);
    h5::write_scalar(g, "predicted_in_null_space", s.predicted_in_null_space);
    h5::write_scalar(g, "zero_threshold", s.zero_threshold);
    h5::write_scalar(g, "softest_nonzero", s.softest_nonzero);
    h5::write_scalar(g, "mass", 1.0);
    h5::write_scalar(g, "zero_tol", 1e-10);
    h5::write_scalar(g, "asymmetry", 0.0);
    h5::write_scalar(g, "status", s.status);
    h5::write_scalar(g, "residual_force", 0.0);
    h5::write_scalar(g, "z", s.z);
    h5::write_scalar(g, "dz", s.dz);
    h5::write_scalar(g, "wall_seconds", 0.0);
}

} // namespace

Contact axial_contact(int i, int j, int end_i, int end_j, int axis, double F, double r, double lateral_y)
{
    Contact c{};
    c.i = i, c.j = j, c.end_i = end_i, c.end_j = end_j;
    scpack::Vec3<double> n{0, 0, 0};
    n[axis] = 1;
    c.normal = n;
    c.overlap = F; // k_n = 1: |f| = delta
    c.force = {F * n.x, F * n.y, F * n.z};
    c.com_sep = {r * n.x, r * n.y + lateral_y, r * n.z};
    c.image = {0, 0, 0};
    return c;
}

void write_fixture(std::string const& path, Fixture const& fx)
{
    h5::quiet();
    auto const p = packing_of(fx);
    auto const obs = scpack::observables::compute_observables(p, fx.contacts, 1.0);
    Handle f = h5::create_file(path);
    h5::attr_string(f, "format", fx.format);
    h5::attr<int>(f, "format_version", fx.format_version);
    {
        Handle g = h5::create_group(f, "particles");
        write3(g, "position", p.pos);
        std::vector<double> q;
        for (auto const& a : p.quat)
            q.insert(q.end(), {a.w, a.x, a.y, a.z});
        h5::write(g, "quaternion", q.data(), {hsize_t(p.size()), 4});
        write3(g, "axis", std::vector<scpack::Vec3<double>>(p.size(), {0, 0, 1}));
        h5::write(g, "diameter", p.diam);
        h5::write(g, "length", p.length);
        Handle b = h5::create_group(f, "box");
        h5::write_scalar(b, "edge", fx.edge);
        h5::write_scalar(b, "shear_strain", 0.0);
        h5::write_scalar(b, "volume", fx.edge * fx.edge * fx.edge);
    }
    write_contacts(f, fx.contacts);
    write_observables(f, obs, fx.observables_z_scale);
    {
        Handle g = h5::create_group(f, "run");
        h5::attr_string(g, "status", fx.status);
        h5::attr_string(g, "message", "hand-made fixture (tests/analyze)");
    }
    if (!fx.config_resolved.empty())
    {
        Handle c = h5::create_group(f, "config");
        h5::write_string(c, "given", "{}");
        h5::write_string(c, "resolved", fx.config_resolved);
    }
    if (!fx.response.empty() || fx.spectrum)
    {
        Handle g = h5::create_group(f, "response");
        for (auto const& s : fx.response)
            write_series(g, s);
        if (fx.spectrum)
            write_spectrum(g, *fx.spectrum);
    }
}

} // namespace fixtures
