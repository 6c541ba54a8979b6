// Reads an sc_jam packing with our own HDF5 reader and checks it: every dataset present
// with the right shape, values consistent with the stored config, observables recomputed
// from the stored contacts (bit for bit) and from the stored particles through scpack.
//   h5_roundtrip PACKING.h5

#include <cmath>
#include <cstdio>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "config.hpp"
#include "h5util.hpp"
#include "scpack/backends/openmp.hpp"
#include "scpack/scpack.hpp"

using namespace scjam;
namespace
{
int failures = 0;
void expect(bool ok, std::string const& what)
{
    if (!ok)
    {
        std::printf("FAIL: %s\n", what.c_str());
        ++failures;
    }
}
bool close(double a, double b, double rel, double abs_tol = 1e-300)
{
    return std::abs(a - b) <= std::max(abs_tol, rel * std::max(std::abs(a), std::abs(b)));
}
} // namespace

int main(int argc, char** argv)
{
    if (argc != 2)
    {
        std::fprintf(stderr, "usage: h5_roundtrip PACKING.h5\n");
        return 2;
    }
    h5::quiet();
    h5::Handle f = h5::open_file(argv[1]);
    expect(h5::read_attr_string(f, "/", "format") == "scpack-packing", "format attribute");

    ParsedConfig const pc = parse_config(h5::read_string(f, "/config/resolved"), "stored resolved config");
    expect(parse_config(pc.resolved, "again").resolved == pc.resolved, "resolved config is a fixed point");
    (void)h5::read_string(f, "/config/given");
    Settings const& s = pc.settings;
    hsize_t const n = hsize_t(s.scene.n);

    auto shape_is = [&](std::string const& p, std::vector<hsize_t> const& want) {
        if (!h5::exists(f, p))
        {
            expect(false, p + " missing");
            return;
        }
        expect(h5::shape(f, p) == want, p + " has the wrong shape");
    };
    for (auto p : {"/particles/position", "/particles/axis"})
        shape_is(p, {n, 3});
    shape_is("/particles/quaternion", {n, 4});
    shape_is("/particles/diameter", {n});
    shape_is("/particles/length", {n});
    for (auto p : {"/box/edge", "/box/shear_strain", "/box/volume"})
        shape_is(p, {});
    hsize_t const nc = h5::shape(f, "/contacts/i").at(0);
    for (auto p : {"i", "j", "overlap", "s_i", "s_j", "end_i", "end_j"})
        shape_is(std::string("/contacts/") + p, {nc});
    for (auto p : {"normal", "force", "image", "com_separation"})
        shape_is(std::string("/contacts/") + p, {nc, 3});
    for (std::string g : {"/observables/", "/observables_exact/"})
    {
        for (auto p : {"N", "N_c", "N_r", "z", "z_e", "z_s", "N_ec", "f", "z_c", "dz", "p", "p_s", "sigma", "sigma_s",
                       "E", "E_per_N", "mean_sq_overlap", "mean_overlap", "max_overlap", "phi", "volume"})
            shape_is(g + p, {});
        shape_is(g + "P", {3, 3});
        shape_is(g + "P_side", {3, 3});
    }
    for (auto p : {"steps", "E", "E_kin", "max_force", "max_torque", "mean_contact_force", "residual_force",
                   "residual_torque", "dt", "resets", "rebuilds", "wall_seconds", "steps_per_second", "sessions"})
        shape_is(std::string("/run/") + p, {});
    for (auto p : {"E_model", "E_exact", "E_per_N_model", "E_per_N_exact"})
        shape_is(std::string("/model/") + p, {});
    char const* const exact_geometry_keys[] = {"E_model",        "E_exact",        "energy_rel_error", "max_net_force",
                                               "max_net_torque", "mean_contact_force", "residual_force",
                                               "residual_torque", "z_model",       "z_exact",          "p_model",
                                               "p_exact"};
    for (auto p : exact_geometry_keys)
        shape_is(std::string("/exact_geometry/") + p, {});
    for (auto a : {"scpack_version", "git_revision", "backend", "device", "host", "date"})
        expect(!h5::read_attr_string(f, "/provenance", a).empty(), std::string("provenance ") + a);
    expect(h5::read_attr<int>(f, "/provenance", "threads") >= 1, "provenance threads");
    expect(h5::read_attr_string(f, "/model", "near_parallel_rule") == "linear_theta", "model rule");
    // each rule's parameter under its config name (contact.theta_thres, contact.two_point_angle)
    expect(h5::read_attr<double>(f, "/model", "theta_thres") == s.params.contact.near_parallel.theta_thres,
           "model theta_thres");
    expect(h5::read_attr<double>(f, "/model", "two_point_angle") == s.params.contact.near_parallel.two_point_angle,
           "model two_point_angle");
    for (auto a : {"near_parallel_threshold", "near_parallel_parameter"})
        expect(H5Aexists_by_name(f, "/model", a, H5P_DEFAULT) == 0, std::string("/model has no ") + a);
    // units (docs/units.md): a dataset of each kind, with the unit its physics gives it
    std::pair<char const*, char const*> const units[] = {
        {"/particles/position", "d"},          {"/particles/quaternion", "dimensionless"},
        {"/box/volume", "d^3"},                {"/contacts/force", "k_n d"},
        {"/contacts/i", "dimensionless"},      {"/observables/p", "k_n / d"},
        {"/observables/P", "k_n / d"},         {"/observables/E", "k_n d^2"},
        {"/observables/mean_sq_overlap", "d^2"}, {"/observables/z", "dimensionless"},
        {"/run/dt", "sqrt(m / k_n)"},          {"/run/max_torque", "k_n d^2"},
        {"/run/wall_seconds", "s (wall clock)"}, {"/exact_geometry/p_exact", "k_n / d"}};
    for (auto const& [ds, unit] : units)
        expect(h5::read_attr_string(f, ds, "units") == unit, std::string(ds) + "@units is " + unit);
    std::string const status = h5::read_attr_string(f, "/run", "status");
    expect(status == "converged", "run status converged (got " + status + ")");
    if (failures)
        return 1;

    // --- the packing -----------------------------------------------------------------------
    scpack::Packing<double> pk;
    auto const pos = h5::read<double>(f, "/particles/position");
    auto const quat = h5::read<double>(f, "/particles/quaternion");
    auto const axis = h5::read<double>(f, "/particles/axis");
    pk.diam = h5::read<double>(f, "/particles/diameter");
    pk.length = h5::read<double>(f, "/particles/length");
    pk.box.edge = h5::read_scalar<double>(f, "/box/edge");
    pk.box.strain = h5::read_scalar<double>(f, "/box/shear_strain");
    for (hsize_t i = 0; i < n; ++i)
    {
        pk.pos.push_back({pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]});
        pk.quat.push_back({quat[4 * i], quat[4 * i + 1], quat[4 * i + 2], quat[4 * i + 3]});
        auto const u = scpack::body_axis(pk.quat[i]);
        expect(close(u.x, axis[3 * i], 0, 1e-12) && close(u.y, axis[3 * i + 1], 0, 1e-12) &&
                   close(u.z, axis[3 * i + 2], 0, 1e-12),
               "axis = body_axis(quaternion) for rod " + std::to_string(i));
        expect(close(scpack::norm(pk.quat[i]), 1.0, 1e-12), "unit quaternion");
        for (int a = 0; a < 3; ++a)
            expect(pos[3 * i + a] >= 0 && pos[3 * i + a] < pk.box.edge, "position inside the box");
        expect(pk.diam[i] == s.scene.d_small || pk.diam[i] == s.scene.d_large, "diameter from the mixture");
        expect(close(pk.length[i], s.scene.alpha * pk.diam[i], 1e-15), "l = alpha d");
    }
    double const edge0 = scpack::init::random_packing<double>(s.scene).box.edge;
    expect(pk.box.edge == edge0, "box edge from phi");
    expect(close(pk.volume_fraction(), s.scene.phi, 1e-12), "phi of the stored packing");

    // --- contacts ----------------------------------------------------------------------------
    auto read_contacts = [&](std::string const& g) {
        auto const ci = h5::read<int>(f, g + "/i"), cj = h5::read<int>(f, g + "/j");
        auto const ov = h5::read<double>(f, g + "/overlap"), si = h5::read<double>(f, g + "/s_i"),
                   sj = h5::read<double>(f, g + "/s_j");
        auto const ei = h5::read<int>(f, g + "/end_i"), ej = h5::read<int>(f, g + "/end_j");
        auto const nr = h5::read<double>(f, g + "/normal"), fr = h5::read<double>(f, g + "/force"),
                   cs = h5::read<double>(f, g + "/com_separation");
        auto const im = h5::read<int>(f, g + "/image");
        std::vector<scpack::kernels::ContactRecord<double>> v(ci.size());
        for (std::size_t k = 0; k < v.size(); ++k)
        {
            auto& c = v[k];
            c.i = ci[k];
            c.j = cj[k];
            c.overlap = ov[k];
            c.s_i = si[k];
            c.s_j = sj[k];
            c.end_i = ei[k];
            c.end_j = ej[k];
            c.normal = {nr[3 * k], nr[3 * k + 1], nr[3 * k + 2]};
            c.force = {fr[3 * k], fr[3 * k + 1], fr[3 * k + 2]};
            c.com_sep = {cs[3 * k], cs[3 * k + 1], cs[3 * k + 2]};
            c.image = {im[3 * k], im[3 * k + 1], im[3 * k + 2]};
            expect(c.i >= 0 && c.i < c.j && hsize_t(c.j) < n, "contact indices");
            expect(c.overlap > 0, "positive overlap");
            expect(close(scpack::norm(c.normal), 1.0, 1e-12), "unit normal");
            auto const fe = (s.params.contact.k_n * c.overlap) * c.normal;
            expect(close(fe.x, c.force.x, 1e-14, 1e-300) && close(fe.y, c.force.y, 1e-14, 1e-300) &&
                       close(fe.z, c.force.z, 1e-14, 1e-300),
                   "force = k_n overlap normal");
            double const h = 0.5 * pk.length[c.i];
            expect(std::abs(c.s_i) <= h * (1 + 1e-12), "s_i on the backbone");
        }
        return v;
    };
    auto const cs = read_contacts("/contacts");
    auto const cs_exact = read_contacts("/contacts_exact");

    auto compare_obs = [&](std::string const& g, scpack::observables::PackingObservables const& o, double rel,
                           std::string const& what) {
        auto rd = [&](char const* k) { return h5::read_scalar<double>(f, g + "/" + k); };
        auto ri = [&](char const* k) { return h5::read_scalar<long long>(f, g + "/" + k); };
        expect(ri("N") == o.n && ri("N_c") == o.contacts && ri("N_r") == o.rattlers && ri("N_ec") == o.both_end_rods,
               what + ": counts");
        std::pair<char const*, double> const vals[] = {
            {"z", o.z},         {"z_e", o.z_e},       {"z_s", o.z_s},
            {"f", o.f},         {"z_c", o.z_c},       {"dz", o.dz},
            {"p", o.p},         {"p_s", o.p_s},       {"sigma", o.sigma},
            {"sigma_s", o.sigma_s}, {"E", o.energy},  {"E_per_N", o.energy_per_particle},
            {"mean_sq_overlap", o.mean_sq_overlap}, {"mean_overlap", o.mean_overlap},
            {"max_overlap", o.max_overlap}, {"phi", o.phi}, {"volume", o.volume}};
        for (auto const& [k, v] : vals)
            expect(close(rd(k), v, rel, 1e-14 * (1 + std::abs(o.p))), what + ": " + k + " stored " +
                                                                        std::to_string(rd(k)) + " recomputed " +
                                                                        std::to_string(v));
        auto const P = h5::read<double>(f, g + "/P");
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                expect(close(P[3 * a + b], o.pressure_tensor[a][b], rel, 1e-15), what + ": P");
    };
    double const k_n = s.params.contact.k_n;
    // 1. from the stored contacts: the same function on the same numbers, bit for bit
    compare_obs("/observables", scpack::observables::compute_observables(pk, cs, k_n), 0, "from stored contacts");
    compare_obs("/observables_exact", scpack::observables::compute_observables(pk, cs_exact, k_n), 0,
                "exact, from stored contacts");
    // the exact-geometry diagnostics: the same function on the stored numbers, bit for bit
    {
        auto const x = scpack::observables::exact_geometry_diagnostics(
            pk, cs_exact, scpack::observables::compute_observables(pk, cs, k_n),
            scpack::observables::compute_observables(pk, cs_exact, k_n));
        double const vals[] = {x.energy_model,   x.energy_exact,       x.energy_rel_error, x.max_net_force,
                               x.max_net_torque, x.mean_contact_force, x.residual_force,   x.residual_torque,
                               x.z_model,        x.z_exact,            x.p_model,          x.p_exact};
        for (std::size_t k = 0; k < std::size(vals); ++k)
            expect(h5::read_scalar<double>(f, std::string("/exact_geometry/") + exact_geometry_keys[k]) == vals[k],
                   std::string("exact_geometry/") + exact_geometry_keys[k]);
        // a packing in force balance in the model is not in the exact geometry (issue 16)
        expect(x.residual_force > 10 * h5::read_scalar<double>(f, "/run/residual_force"),
               "exact-geometry residual above the model's");
    }
    // 2. from the stored particles: contacts found again by scpack
    using M = scpack::minimize::Minimizer<scpack::backends::OpenMP, double>;
    M m(scpack::backends::OpenMP(1), pk, s.params);
    auto const again = m.contacts();
    auto const o2 = scpack::observables::compute_observables(pk, again, k_n);
    compare_obs("/observables", o2, 1e-9, "from stored particles");
    scpack::geometry::NearParallelRule const exact = scpack::geometry::NearParallelRule::exact;
    auto const o3 = scpack::observables::compute_observables(pk, m.contacts(&exact), k_n);
    compare_obs("/observables_exact", o3, 1e-9, "exact, from stored particles");
    expect(h5::read_scalar<double>(f, "/model/E_exact") == h5::read_scalar<double>(f, "/observables_exact/E"),
           "model/E_exact");
    expect(close(h5::read_scalar<double>(f, "/run/E"), o2.energy, 1e-9), "run E = observables E");
    expect(o2.z > 0 && o2.contacts > 0, "a jammed packing");
    std::printf("N %llu, N_c %lld, z %.6f, p %.6e, E/N %.6e (exact %.6e): %s\n", (unsigned long long)n, o2.contacts,
                o2.z, o2.p, o2.energy_per_particle, o3.energy_per_particle, failures ? "FAILED" : "ok");
    return failures ? 1 : 0;
}
