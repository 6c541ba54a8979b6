#include "input.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "h5_reader.hpp"

namespace scjam
{
namespace
{

using h5::any_size;

std::vector<scpack::Vec3<double>> rows3(std::vector<double> const& f)
{
    std::vector<scpack::Vec3<double>> v(f.size() / 3);
    for (std::size_t i = 0; i < v.size(); ++i)
        v[i] = {f[3 * i], f[3 * i + 1], f[3 * i + 2]};
    return v;
}

// sc_jam writes unit quaternions and axes to double precision; 1e-6 allows for another
// writer's rounding and still refuses a spoiled row.
constexpr double unit_tol = 1e-6;

void check_unit(h5::Reader const& r, std::string const& name, std::vector<double> const& v, std::size_t width)
{
    for (std::size_t i = 0; i < v.size() / width; ++i)
    {
        double s = 0;
        for (std::size_t k = 0; k < width; ++k)
            s += v[width * i + k] * v[width * i + k];
        if (!(std::abs(std::sqrt(s) - 1) <= unit_tol))
            r.fail(name, "row " + std::to_string(i) + " has norm " + std::to_string(std::sqrt(s)) + ", not 1");
    }
}

// The rods and the box, as both files hold them (the packing also has /particles/axis).
void read_rods(h5::Reader const& r, scpack::Packing<double>& p)
{
    auto const pos = r.reals("/particles/position", {any_size, 3});
    std::size_t const n = pos.size() / 3;
    if (n < 2)
        r.fail("/particles/position", std::to_string(n) + " rods (at least 2)");
    if (n > std::size_t(std::numeric_limits<int>::max()))
        r.fail("/particles/position", std::to_string(n) + " rods (more than an int counts)");
    long long const nn = (long long)n;
    auto const q = r.reals("/particles/quaternion", {nn, 4});
    check_unit(r, "/particles/quaternion", q, 4);
    p.diam = r.reals("/particles/diameter", {nn});
    p.length = r.reals("/particles/length", {nn});
    for (std::size_t i = 0; i < n; ++i)
    {
        if (!(p.diam[i] > 0))
            r.fail("/particles/diameter", "row " + std::to_string(i) + " is " + std::to_string(p.diam[i]) + ", not > 0");
        if (!(p.length[i] >= 0))
            r.fail("/particles/length", "row " + std::to_string(i) + " is " + std::to_string(p.length[i]) + ", not >= 0");
    }
    if (r.has("/particles/axis")) // written for readers; the orientation is the quaternion's
        check_unit(r, "/particles/axis", r.reals("/particles/axis", {nn, 3}), 3);
    p.pos = rows3(pos);
    p.quat.resize(n);
    for (std::size_t i = 0; i < n; ++i)
        p.quat[i] = {q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]};
    p.box.edge = r.real("/box/edge");
    if (!(p.box.edge > 0))
        r.fail("/box/edge", std::to_string(p.box.edge) + ", not > 0");
    p.box.strain = r.real("/box/shear_strain");
    // the minimum image (each pair meets through one image) without the skin: a packing whose
    // rods do not fit its box (huge lengths or diameters, a tiny edge, a huge strain) is not
    // one sc_jam wrote, and the run it was given to failed with exit 1
    double l_max = 0, d_max = 0;
    for (std::size_t i = 0; i < n; ++i)
        l_max = std::max(l_max, p.length[i]), d_max = std::max(d_max, p.diam[i]);
    double const reach = l_max + d_max;
    if (!(reach < p.box.max_min_image_reach()))
    {
        std::ostringstream os;
        os << "rods of length " << l_max << " and diameter " << d_max << " do not fit a box of edge " << p.box.edge
           << " and strain " << p.box.strain
           << " (the minimum image needs l_max + d_max below half the edge / sqrt(1 + strain^2))";
        std::string const why = os.str();
        // the one out of line: a rod far longer or wider than the typical one, else the strain
        // beyond 1 (a shear protocol strains the box by far less), else the edge
        auto median = [](std::vector<double> v) {
            std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
            return v[v.size() / 2];
        };
        double const typical = median(p.length) + median(p.diam);
        bool const rods_at_fault = !std::isfinite(reach) || reach > 10 * typical;
        r.fail(rods_at_fault ? (l_max > d_max ? "/particles/length" : "/particles/diameter")
                             : (std::abs(p.box.strain) > 1 ? "/box/shear_strain" : "/box/edge"),
               why);
    }
}

long long at_least(h5::Reader const& r, std::string const& name, long long lo)
{
    long long const v = r.integer(name);
    if (v < lo)
        r.fail(name, std::to_string(v) + ", not >= " + std::to_string(lo));
    return v;
}

// Any failure of `read` as an InputError naming the file.
template <class Read> auto guarded(std::string const& path, Read const& read)
{
    try
    {
        return read();
    }
    catch (std::exception const& e) // the checks' own (named), HDF5's, an allocation
    {
        std::string const m = e.what();
        throw InputError(m.rfind(path + ": ", 0) == 0 ? m : path + ": " + m);
    }
}

PackingFile packing_file(std::string const& path)
{
    h5::Reader const r(path, "scpack-packing",
                       {{"scpack-checkpoint", "a checkpoint, not a packing (continue it with --resume)"}});
    PackingFile out;
    read_rods(r, out.packing);
    out.config_resolved = r.text("/config/resolved");
    out.config_given = r.has("/config/given") ? r.text("/config/given") : "{}";
    return out;
}

Checkpoint checkpoint(std::string const& path, std::string& config_given, std::string& config_resolved)
{
    h5::Reader const r(path, "scpack-checkpoint",
                       {{"scpack-packing", "a packing, not a checkpoint (its protocols run with --from)"}});
    Checkpoint c;
    auto& p = c.packing;
    read_rods(r, p);
    long long const n = (long long)p.size();
    p.vel = rows3(r.reals("/checkpoint/velocity", {n, 3}));
    p.angmom = rows3(r.reals("/checkpoint/angular_momentum", {n, 3}));
    auto& fs = c.resume.fire;
    fs.dt = r.real("/checkpoint/fire_dt");
    if (!(fs.dt > 0))
        r.fail("/checkpoint/fire_dt", std::to_string(fs.dt) + ", not > 0");
    fs.alpha = r.real("/checkpoint/fire_alpha");
    if (!(fs.alpha >= 0 && fs.alpha <= 1))
        r.fail("/checkpoint/fire_alpha", std::to_string(fs.alpha) + ", not in [0, 1]");
    long long const npos = at_least(r, "/checkpoint/fire_n_positive", 0);
    if (npos > std::numeric_limits<int>::max())
        r.fail("/checkpoint/fire_n_positive", std::to_string(npos) + ", more than an int holds");
    fs.n_positive = int(npos);
    fs.step = at_least(r, "/checkpoint/fire_step", 0);
    fs.resets = at_least(r, "/checkpoint/fire_resets", 0);
    auto const mix = r.reals("/checkpoint/fire_mix", {4});
    fs.mix_v = mix[0];
    fs.mix_f = mix[1];
    fs.mix_l = mix[2];
    fs.mix_t = mix[3];
    fs.backtrack = r.real("/checkpoint/fire_backtrack");
    auto const red = r.reals("/checkpoint/fire_reductions", {6});
    fs.energy = red[0];
    fs.ekin = red[1];
    fs.power = red[2];
    fs.max_force2 = red[3];
    fs.max_torque2 = red[4];
    fs.max_move = red[5];
    c.resume.energy_at_last_check = r.real("/checkpoint/energy_at_last_check");
    c.resume.energy_start = r.real("/checkpoint/energy_start");
    long long const stalls = at_least(r, "/checkpoint/stall_count", 0);
    if (stalls > std::numeric_limits<int>::max())
        r.fail("/checkpoint/stall_count", std::to_string(stalls) + ", more than an int holds");
    c.resume.stall_count = int(stalls);
    c.wall_seconds_before = r.real("/checkpoint/wall_seconds_before");
    if (!(c.wall_seconds_before >= 0))
        r.fail("/checkpoint/wall_seconds_before", std::to_string(c.wall_seconds_before) + ", not >= 0");
    c.resume.rebuilds = at_least(r, "/checkpoint/rebuilds", 0);
    c.sessions_before = at_least(r, "/checkpoint/sessions_before", 1);
    config_given = r.text("/config/given");
    config_resolved = r.text("/config/resolved");
    return c;
}

} // namespace

PackingFile read_packing_file(std::string const& path)
{
    return guarded(path, [&] { return packing_file(path); });
}

Checkpoint read_checkpoint(std::string const& path, std::string& config_given, std::string& config_resolved)
{
    return guarded(path, [&] { return checkpoint(path, config_given, config_resolved); });
}

ParsedConfig read_stored_config(std::string const& path, std::string const& resolved, std::size_t rods)
{
    std::string const ds = "/config/resolved";
    ParsedConfig pc;
    try
    {
        pc = parse_config(resolved, ds);
    }
    catch (ConfigError const& e)
    {
        std::string const m = e.what();
        throw InputError(path + ": " + (m.rfind(ds, 0) == 0 ? m : ds + ": " + m));
    }
    if (std::size_t(pc.settings.scene.n) != rods)
        throw InputError(path + ": /particles/position: " + std::to_string(rods) + " rods, but " + ds +
                         " has scene.n = " + std::to_string(pc.settings.scene.n));
    return pc;
}

} // namespace scjam
