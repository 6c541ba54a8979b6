// sc_analyze_check MODE analysis.json [PACKING.h5]: checks sc_analyze's JSON against what the
// fixtures planted (write_fixtures.cpp, planted.hpp) or, in mode e2e, against the file's own
// /observables and /response fits. Prints one line per check; exit 1 if any failed.
//
//   hand     the hand packing: every number exactly as worked out by hand
//   median   alpha from the median l/d when the file has no config
//   planted  f_0, t, x recovered within 3 of their standard errors (and the errors are small)
//   e2e      z, f, p equal /observables within 1e-9; K, mu equal /response/{bulk/K, shear/mu};
//            the zero-mode counts equal /response/spectrum's

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "../../tools/sc_jam/h5util.hpp"
#include "planted.hpp"

using nlohmann::json;

namespace
{

int failures = 0;

void expect(bool ok, std::string const& what)
{
    std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
    failures += !ok;
}

double num(json const& j, std::string const& key)
{
    if (!j.contains(key) || !j[key].is_number())
    {
        expect(false, key + " is a number");
        return NAN;
    }
    return j[key].get<double>();
}

void exactly(json const& j, std::string const& key, double want)
{
    double const got = num(j, key);
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s = %.17g (expected exactly %.17g)", key.c_str(), got, want);
    expect(got == want, buf);
}

void close(double got, double want, double rel, std::string const& what)
{
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s = %.17g (expected %.17g within %.0e relative)", what.c_str(), got, want, rel);
    expect(std::abs(got - want) <= rel * std::abs(want), buf);
}

// |got - want| <= 3 err, with 0 < err < max_err (so that "within its errors" means something)
void within_errors(json const& j, std::string const& key, std::string const& err_key, double want, double max_err,
                   std::string const& where)
{
    double const got = num(j, key), err = num(j, err_key);
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s: %s = %.6g +- %.2g, planted %.6g (within 3 errors, error below %.0e)",
                  where.c_str(), key.c_str(), got, err, want, max_err);
    expect(std::abs(got - want) <= 3 * err && err > 0 && err < max_err, buf);
}

json const& only_packing(json const& a)
{
    expect(a["packings"].size() == 1, "one packing in the analysis");
    return a["packings"][0];
}

void check_hand(json const& a)
{
    json const& p = only_packing(a);
    exactly(p, "N", 5), exactly(p, "N_c", 6), exactly(p, "N_r", 1), exactly(p, "N_ec", 2);
    exactly(p, "z", 3), exactly(p, "z_e", 1.5), exactly(p, "z_s", 1.5), exactly(p, "f", 0.5);
    exactly(p, "z_c", 9), exactly(p, "dz", -6);
    exactly(p, "p", 1.0 / 32), exactly(p, "p_s", 1.0 / 128), exactly(p, "sigma", 1.0 / 32), exactly(p, "sigma_s", 0);
    exactly(p, "mean_sq_overlap", 0.4375), exactly(p, "volume", 64), exactly(p, "alpha", 2);
    expect(p["P"] == json::parse("[[0.046875,-0.03125,0],[0,0.0234375,0],[0,0,0.0234375]]"), "P tensor");
    expect(p["P_side"] == json::parse("[[0,0,0],[0,0,0],[0,0,0.0234375]]"), "P_side tensor");
    expect(p["alpha_source"] == "config", "alpha from the config");
    close(num(p, "phi"), 5 * (std::numbers::pi / 6 + std::numbers::pi / 4 * 2) / 64, 1e-15, "phi");
    json const& b = p["bulk"];
    json const& s = p["shear"];
    close(num(b, "K"), 2.5, 1e-8, "K"), close(num(b, "K_s"), 1.0, 1e-8, "K_s");
    exactly(b, "n_fit", 5), exactly(b, "first_rearranged", 5);
    close(num(s, "mu"), 0.75, 1e-8, "mu"), close(num(s, "mu_s"), 0.25, 1e-8, "mu_s");
    exactly(s, "n_fit", 8), exactly(s, "first_rearranged", -1);
    expect(p["cross_check"]["ok"] == true, "cross-check with /observables passes");
    json const& g = a["by_alpha"][0];
    exactly(g["end_fraction"], "mean", 0.5), exactly(g["end_fraction"], "baseline", 1.0 / 3);
    expect(g["f0"]["f0"].is_null() && g["f0"]["reason"].is_string(), "f_0 of one packing: null with a reason");
    expect(g["pressure_power_law"]["t"].is_null(), "power law of one packing with dz < 0: null");
}

void check_median(json const& a)
{
    json const& p = only_packing(a);
    exactly(p, "alpha", 2.75);
    expect(p["alpha_source"] == "median l/d", "alpha from the median l/d");
    expect(p["bulk"].is_null() && p["shear"].is_null(), "no response: bulk and shear null");
}

void check_planted(json const& a)
{
    expect(a["by_alpha"].size() == std::size(planted::alphas), "one group per planted alpha");
    for (std::size_t k = 0; k < a["by_alpha"].size() && k < std::size(planted::alphas); ++k)
    {
        json const& g = a["by_alpha"][k];
        double const alpha = planted::alphas[k];
        std::string const where = "alpha " + std::to_string(alpha);
        exactly(g, "alpha", alpha);
        exactly(g, "n_packings", double(std::size(planted::dz_targets)));
        within_errors(g["f0"], "f0", "f0_err", planted::f0(alpha), 2e-3, where);
        within_errors(g["f0"], "slope", "slope_err", planted::c, 5e-3, where);
        within_errors(g["pressure_power_law"], "t", "t_err", planted::t, 0.05, where);
        within_errors(g["pressure_power_law"], "log_prefactor", "log_prefactor_err", std::log(planted::A), 0.1, where);
        expect(g["f0"]["paths"].size() == std::size(planted::dz_targets), where + ": f_0 lists the paths it used");
        exactly(g["end_fraction"], "baseline", 1 / (1 + alpha));
    }
    json const& x = a["across_alpha"]["f0_power_law"];
    within_errors(x, "x", "x_err", planted::x, 0.05, "across alpha");
    within_errors(x, "log_prefactor", "log_prefactor_err", std::log(planted::B), 0.05, "across alpha");

    json const& c = a["across_alpha"]["collapses"];
    std::size_t const all = std::size(planted::alphas) * std::size(planted::dz_targets);
    for (char const* name : {"overlap", "K_hat_s", "mu_alpha2"})
    {
        expect(c[name]["ok"] == true, std::string(name) + ": collapse found");
        exactly(c[name], "points", double(all));
        expect(c[name]["a_at_edge"] == false, std::string(name) + ": a inside the search range");
    }
    within_errors(c["overlap"], "a", "a_err", planted::a_collapse, 0.15, "overlap collapse");
    within_errors(c["overlap"], "b", "b_err", planted::b_overlap, 0.25, "overlap collapse");
    within_errors(c["K_hat_s"], "a", "a_err", planted::a_collapse, 0.15, "K_hat_s collapse");
    within_errors(c["K_hat_s"], "b", "b_err", planted::b_K, 0.1, "K_hat_s collapse");
    expect(c["mu_alpha2"]["a_fixed"] == true, "mu collapse: a fixed");
    exactly(c["mu_alpha2"], "a", 0);
    within_errors(c["mu_alpha2"], "b", "b_err", planted::b_mu, 0.05, "mu collapse");
    // K_hat_s per packing, from K_s, l, phi, z_s as defined
    for (json const& p : a["packings"])
        close(num(p, "K_hat_s"), num(p["bulk"], "K_s") * num(p, "l_mean") / (num(p, "phi") * num(p, "z_s")), 1e-12,
              "K_hat_s of " + p["path"].get<std::string>());
}

void check_e2e(json const& a, std::string const& h5path)
{
    namespace h5 = scjam::h5;
    h5::quiet();
    h5::Handle f = h5::open_file(h5path);
    json const& p = only_packing(a);
    for (char const* k : {"z", "z_e", "f", "dz", "p", "p_s", "sigma", "phi", "mean_sq_overlap"})
        close(num(p, k), h5::read_scalar<double>(f, std::string("/observables/") + k), 1e-9, k);
    for (char const* k : {"N", "N_c", "N_r", "N_ec"})
        exactly(p, k, double(h5::read_scalar<long long>(f, std::string("/observables/") + k)));
    close(num(p["bulk"], "K"), h5::read_scalar<double>(f, "/response/bulk/K"), 1e-12, "K");
    close(num(p["bulk"], "K_err"), h5::read_scalar<double>(f, "/response/bulk/K_err"), 1e-9, "K_err");
    close(num(p["bulk"], "K_s"), h5::read_scalar<double>(f, "/response/bulk/K_s"), 1e-12, "K_s");
    close(num(p["shear"], "mu"), h5::read_scalar<double>(f, "/response/shear/mu"), 1e-12, "mu");
    close(num(p["shear"], "mu_s"), h5::read_scalar<double>(f, "/response/shear/mu_s"), 1e-12, "mu_s");
    exactly(p["bulk"], "n_fit", h5::read_scalar<int>(f, "/response/bulk/n_fit"));
    expect(p["cross_check"]["ok"] == true, "cross-check with /observables passes");
    expect(a["warnings"].empty(), "no warnings");
    json const& s = p["spectrum"];
    for (char const* k : {"zero_modes", "predicted_zero_modes", "negative_modes"})
        exactly(s, k, double(h5::read_scalar<long long>(f, std::string("/response/spectrum/") + k)));
    exactly(s, "modes", 5 * num(p, "N"));
    expect(s["zero_modes_match"] == (num(s, "zero_modes") == num(s, "predicted_zero_modes")), "zero_modes_match");
    json const& d = a["density_of_states"];
    expect(d["groups"].size() == 1 && d["groups"][0]["n_packings"] == 1, "one density-of-states group");
}

} // namespace

int main(int argc, char** argv)
{
    if (argc < 3)
    {
        std::fprintf(stderr, "usage: sc_analyze_check hand|median|planted|e2e analysis.json [packing.h5]\n");
        return 2;
    }
    std::string const mode = argv[1];
    std::ifstream in(argv[2]);
    json const a = json::parse(in, nullptr, false);
    if (a.is_discarded())
    {
        std::fprintf(stderr, "%s is not JSON\n", argv[2]);
        return 1;
    }
    try
    {
        if (mode == "hand")
            check_hand(a);
        else if (mode == "median")
            check_median(a);
        else if (mode == "planted")
            check_planted(a);
        else if (mode == "e2e" && argc == 4)
            check_e2e(a, argv[3]);
        else
            return std::fprintf(stderr, "unknown mode %s\n", mode.c_str()), 2;
    }
    catch (std::exception const& e) // a missing key or dataset
    {
        expect(false, std::string("exception: ") + e.what());
    }
    std::printf("%d failure(s)\n", failures);
    return failures ? 1 : 0;
}
