#include "packing_file.hpp"

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "../sc_jam/h5_probe.hpp"
#include "../sc_jam/h5util.hpp"
#include "reader.hpp"

namespace scanalyze
{
namespace
{

namespace h5 = scjam::h5;
using h5::Handle;
using detail::any;
using detail::Reader;

void read_format(Reader const& r, hid_t f)
{
    if (H5Aexists(f, "format") <= 0)
        r.fail("/", "no 'format' root attribute: not a file sc_jam wrote");
    std::string const format = r.root_string_attr("format");
    if (format == "scpack-checkpoint")
        r.fail("/", "a checkpoint (format scpack-checkpoint), not a packing");
    if (format != "scpack-packing")
        r.fail("/", "format '" + format + "' is not scpack-packing");
    if (H5Aexists(f, "format_version") <= 0)
        r.fail("/", "no 'format_version' root attribute");
    int version = 0;
    try
    {
        version = h5::read_attr<int>(f, "/", "format_version");
    }
    catch (h5::Error const&)
    {
        r.fail("attribute format_version", "not an integer");
    }
    if (version != 1)
        r.fail("attribute format_version", std::to_string(version) + ", this sc_analyze reads 1");
}

std::string read_status(Reader const& r, hid_t f, std::string& message)
{
    if (!r.has("run") || H5Aexists_by_name(f, "run", "status", H5P_DEFAULT) <= 0)
        r.fail("/run", "no 'status' attribute");
    std::string status;
    try
    {
        status = h5::read_attr_string(f, "run", "status");
        if (H5Aexists_by_name(f, "run", "message", H5P_DEFAULT) > 0)
            message = h5::read_attr_string(f, "run", "message");
    }
    catch (h5::Error const&)
    {
        r.fail("/run", "status or message attribute is not a string");
    }
    return status;
}

void read_particles_and_contacts(Reader const& r, PackingFile& p)
{
    auto const pos = r.data<double>("/particles/position", {any, 3});
    p.n = pos.size() / 3;
    if (p.n < 1)
        r.fail("/particles/position", "no rods");
    long long const n = (long long)p.n;
    p.diameter = r.data<double>("/particles/diameter", {n});
    p.length = r.data<double>("/particles/length", {n});
    for (std::size_t i = 0; i < p.n; ++i)
        if (!(p.diameter[i] > 0) || !(p.length[i] >= 0))
            r.fail("/particles/diameter or /particles/length", "row " + std::to_string(i) + ": d must be > 0, l >= 0");
    // The orientations are not analysed, but a file whose quaternions or axes are spoiled is
    // not a packing to analyse (its contacts came from them). 1e-6: another writer's rounding.
    auto unit_rows = [&](std::string const& name, std::vector<long long> const& shape) {
        auto const v = r.data<double>(name, shape);
        std::size_t const w = std::size_t(shape[1]);
        for (std::size_t i = 0; i < p.n; ++i)
        {
            double s = 0;
            for (std::size_t k = 0; k < w; ++k)
                s += v[w * i + k] * v[w * i + k];
            if (!(std::abs(std::sqrt(s) - 1) <= 1e-6))
                r.fail(name, "row " + std::to_string(i) + " has norm " + std::to_string(std::sqrt(s)) + ", not 1");
        }
    };
    unit_rows("/particles/quaternion", {n, 4});
    if (r.has("/particles/axis"))
        unit_rows("/particles/axis", {n, 3});
    p.edge = r.scalar<double>("/box/edge");
    if (!(p.edge > 0))
        r.fail("/box/edge", "must be > 0");

    p.ci = r.data<int>("/contacts/i", {any});
    long long const m = (long long)p.ci.size();
    p.cj = r.data<int>("/contacts/j", {m});
    p.end_i = r.data<int>("/contacts/end_i", {m});
    p.end_j = r.data<int>("/contacts/end_j", {m});
    p.overlap = r.data<double>("/contacts/overlap", {m});
    p.force = r.data<double>("/contacts/force", {m, 3});
    p.com_sep = r.data<double>("/contacts/com_separation", {m, 3});
    for (long long k = 0; k < m; ++k)
    {
        int const i = p.ci[k], j = p.cj[k];
        if (i < 0 || j < 0 || i >= n || j >= n || i == j)
            r.fail("/contacts/i, /contacts/j", "contact " + std::to_string(k) + " pairs rods " + std::to_string(i) +
                                                   " and " + std::to_string(j) + " (N = " + std::to_string(n) + ")");
        for (int e : {p.end_i[k], p.end_j[k]})
            if (e < -1 || e > 1)
                r.fail("/contacts/end_i, /contacts/end_j", "contact " + std::to_string(k) + " has end flag " +
                                                              std::to_string(e) + " (expected -1, 0 or +1)");
    }
}

// scene.alpha of the resolved config, when the config is there and says it.
void read_config_alpha(Reader const& r, PackingFile& p, hid_t f)
{
    if (!r.has("/config/resolved"))
    {
        p.config_note = "no /config/resolved";
        return;
    }
    std::string text;
    try
    {
        text = h5::read_string(f, "/config/resolved");
    }
    catch (h5::Error const&)
    {
        r.fail("/config/resolved", "not a string");
    }
    auto const j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded())
        p.config_note = "/config/resolved is not JSON";
    else if (!j.contains("scene") || !j["scene"].is_object() || !j["scene"].contains("alpha") || !j["scene"]["alpha"].is_number())
        p.config_note = "/config/resolved has no numeric scene.alpha";
    else if (double const a = j["scene"]["alpha"].get<double>(); !std::isfinite(a) || a < 0)
        p.config_note = "/config/resolved scene.alpha is not a finite number >= 0";
    else
        p.config_alpha = a;
}

std::optional<double> optional_scalar(Reader const& r, std::string const& name)
{
    if (!r.has(name))
        return std::nullopt;
    return r.scalar<double>(name, true);
}

std::optional<ResponseSeries> read_series(Reader const& r, std::string const& kind)
{
    std::string const g = "/response/" + kind;
    if (!r.has(g))
        return std::nullopt;
    bool const bulk = kind == "bulk";
    ResponseSeries s;
    s.strain = r.data<double>(g + "/strain", {any});
    long long const n = (long long)s.strain.size();
    if (n < 1)
        r.fail(g + "/strain", "empty series");
    s.stress = r.data<double>(g + (bulk ? "/p" : "/sigma"), {n});
    s.stress_side = r.data<double>(g + (bulk ? "/p_s" : "/sigma_s"), {n});
    s.branch = r.data<int>(g + "/branch", {n});
    s.broken = r.data<long long>(g + "/broken", {n});
    // N_c sets how many broken contacts a step may have and stay elastic; without it
    // (0 = unknown) any broken contact ends the branch, as the fit then assumes
    s.contacts = r.has(g + "/N_c") ? r.data<long long>(g + "/N_c", {n}) : std::vector<long long>(std::size_t(n), 0);
    if (r.has(g + "/status"))
        for (int st : r.data<int>(g + "/status", {n}))
            s.unconverged_steps += st != 0;
    std::string const m = bulk ? "K" : "mu";
    s.stored_modulus = optional_scalar(r, g + "/" + m);
    s.stored_modulus_err = optional_scalar(r, g + "/" + m + "_err");
    s.stored_side = optional_scalar(r, g + "/" + m + "_s");
    s.stored_side_err = optional_scalar(r, g + "/" + m + "_s_err");
    return s;
}

std::optional<HessianModuli> read_hessian(Reader const& r)
{
    std::string const g = "/response/hessian/";
    if (!r.has("/response/hessian"))
        return std::nullopt;
    HessianModuli h;
    h.K = r.scalar<double>(g + "K");
    h.K_s = r.scalar<double>(g + "K_s");
    h.mu = r.scalar<double>(g + "mu");
    h.mu_s = r.scalar<double>(g + "mu_s");
    h.K_affine = r.scalar<double>(g + "K_affine");
    h.mu_affine = r.scalar<double>(g + "mu_affine");
    h.residual_bulk = r.scalar<double>(g + "residual_bulk");
    h.residual_shear = r.scalar<double>(g + "residual_shear");
    h.asymmetry = r.scalar<double>(g + "asymmetry");
    h.status = r.scalar<int>(g + "status");
    return h;
}

} // namespace

PackingFile read_packing_file(std::string const& path)
{
    h5::quiet();
    if (std::string const why = scjam::not_regular_file(path); !why.empty())
        throw ReadError(path + ": " + why); // a FIFO was "no such file"
    try
    {
        h5::probe(path); // a damaged file that would crash or hang HDF5 stops here
    }
    catch (h5::Error const& e)
    {
        throw ReadError(e.what());
    }
    if (H5Fis_hdf5(path.c_str()) <= 0)
        throw ReadError(path + ": not an HDF5 file (or truncated before its superblock)");
    hid_t const id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id < 0)
        throw ReadError(path + ": cannot be opened as HDF5 (truncated or damaged)");
    Handle f(id, H5Fclose, "open " + path);
    Reader const r(path, f);
    read_format(r, f);
    PackingFile p;
    p.path = path;
    p.status = read_status(r, f, p.message);
    read_particles_and_contacts(r, p);
    read_config_alpha(r, p, f);
    p.file_z = optional_scalar(r, "/observables/z");
    p.file_p = optional_scalar(r, "/observables/p");
    p.bulk = read_series(r, "bulk");
    p.shear = read_series(r, "shear");
    p.hessian = read_hessian(r);
    p.spectrum = detail::read_spectrum(r, p.n);
    return p;
}

} // namespace scanalyze
