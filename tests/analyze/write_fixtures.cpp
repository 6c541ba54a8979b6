// sc_analyze_fixtures DIR: writes the hand-made packing files the sc_analyze tests read.
//
//   DIR/hand/hand.h5      5 rods, 6 contacts chosen by hand (expected numbers in check_json.cpp)
//   DIR/median/median.h5  no /config: alpha must come from the median l/d (2.75)
//   DIR/planted/*.h5      4 alphas x 6 packings with planted f = f_0(alpha) + c dz and p = A dz^t
//                         (and a model spectrum each)
//   DIR/spectrum/*.h5     the hand packing with the hand spectra 0, 1, 2 (spectra.hpp)
//   DIR/bad/*.h5          one damage each (checkpoint, version, shape, NaN, index, stalled; in
//                         /response/spectrum: omega2's length, a NaN weight, a wrong zero-mode
//                         count, weights that do not sum to 1) and mismatch.h5, a good packing
//                         whose /observables/z disagrees (a warning)

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>

#include "../../tools/sc_jam/h5util.hpp"
#include "fixture_file.hpp"
#include "planted.hpp"
#include "spectra.hpp"

using fixtures::axial_contact;
using fixtures::Fixture;
namespace h5 = scjam::h5;

namespace
{

// The hand packing: rods 0-3 touch, rod 4 is a rattler; box edge 4 (V = 64). Every product
// f^a R^b / V is a power of two, so sc_analyze must give the expected numbers exactly.
Fixture hand()
{
    Fixture fx;
    fx.diam.assign(5, 1.0);
    fx.length.assign(5, 2.0);
    fx.edge = 4;
    fx.config_resolved = R"({"scene": {"n": 5, "alpha": 2.0}})";
    //                                 i  j  end_i end_j axis F     r  lateral R_y
    fx.contacts = {axial_contact(0, 1, +1, 0, 0, 1.0, 2),       // end-side
                   axial_contact(0, 2, -1, +1, 1, 0.25, 2),     // end-end
                   axial_contact(1, 2, 0, 0, 2, 0.5, 1),        // side
                   axial_contact(1, 3, +1, -1, 0, 1.0, 1, -2),  // end-end, P_xy = -2/64
                   axial_contact(2, 3, -1, 0, 1, 0.25, 4),      // end-side
                   axial_contact(0, 3, 0, 0, 2, 0.5, 2)};       // side
    // bulk: p = 1/32 + 2.5 strain, p_s = 1/128 + strain; a contact breaks at step 5 (and p
    // drops), so the elastic branch is steps 0-4. shear: sigma = 1/32 + 0.75 strain, no break.
    fixtures::Series bulk, shear;
    bulk.kind = "bulk", shear.kind = "shear";
    for (int k = 0; k < 8; ++k)
    {
        double const g = k * 1e-5;
        bulk.strain.push_back(g), shear.strain.push_back(g);
        bulk.stress.push_back(k < 5 ? 1.0 / 32 + 2.5 * g : 1.0 / 32);
        bulk.side.push_back(1.0 / 128 + g);
        bulk.broken.push_back(k == 5 ? 1 : 0);
        shear.stress.push_back(1.0 / 32 + 0.75 * g);
        shear.side.push_back(0.25 * g);
        shear.broken.push_back(0);
        bulk.branch.push_back(k ? 1 : 0), shear.branch.push_back(k ? 1 : 0);
    }
    bulk.stored_modulus = 2.5, shear.stored_modulus = 0.75;
    fx.response = {bulk, shear};
    return fx;
}

// Aspect ratios 1, 2.5, 3, 10 and no config: the median l/d is (2.5 + 3) / 2 = 2.75.
Fixture median()
{
    Fixture fx;
    fx.diam = {1, 1, 2, 1};
    fx.length = {1, 2.5, 6, 10};
    fx.edge = 10;
    fx.contacts = {axial_contact(0, 1, 0, 0, 0, 0.5, 1), axial_contact(2, 3, 1, -1, 1, 0.5, 1)};
    return fx;
}

void replace(std::string const& path, std::string const& name, std::vector<double> const& v, std::vector<hsize_t> dims)
{
    h5::Handle f(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "open " + path);
    h5::check(H5Ldelete(f, name.c_str(), H5P_DEFAULT), "delete " + name);
    h5::write(f, name, v.data(), dims);
}
void replace_int(std::string const& path, std::string const& name, std::vector<int> const& v)
{
    h5::Handle f(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "open " + path);
    h5::check(H5Ldelete(f, name.c_str(), H5P_DEFAULT), "delete " + name);
    h5::write(f, name, v);
}

void bad_files(std::string const& dir)
{
    Fixture const good = hand();
    Fixture fx = good;
    fx.format = "scpack-checkpoint";
    write_fixture(dir + "/checkpoint.h5", fx);
    fx = good, fx.format_version = 2;
    write_fixture(dir + "/version2.h5", fx);
    fx = good, fx.status = "stalled";
    write_fixture(dir + "/stalled.h5", fx);
    fx = good, fx.observables_z_scale = 1.01;
    write_fixture(dir + "/mismatch.h5", fx);
    std::size_t const m = good.contacts.size();
    write_fixture(dir + "/bad_shape.h5", good);
    replace(dir + "/bad_shape.h5", "/contacts/force", std::vector<double>(2 * m, 1.0), {m, 2});
    write_fixture(dir + "/nonfinite.h5", good);
    std::vector<double> ov(m, 0.5);
    ov[3] = std::numeric_limits<double>::quiet_NaN();
    replace(dir + "/nonfinite.h5", "/contacts/overlap", ov, {m});
    write_fixture(dir + "/bad_index.h5", good);
    replace_int(dir + "/bad_index.h5", "/contacts/j", {1, 2, 2, 3, 3, 8});

    fixtures::Spectrum const sp = spectra::hand(0);
    fx = good, fx.spectrum = sp, fx.spectrum->omega2.pop_back(); // 24 modes for 5 rods
    write_fixture(dir + "/spectrum_length.h5", fx);
    fx = good, fx.spectrum = sp, fx.spectrum->rotation[7] = std::numeric_limits<double>::quiet_NaN();
    write_fixture(dir + "/spectrum_nan.h5", fx);
    fx = good, fx.spectrum = sp, fx.spectrum->zero_modes = 4; // omega2 has 3
    write_fixture(dir + "/spectrum_count.h5", fx);
    fx = good, fx.spectrum = sp, fx.spectrum->sliding[10] += 0.1;
    write_fixture(dir + "/spectrum_weights.h5", fx);
}

} // namespace

int main(int argc, char** argv)
{
    if (argc != 2)
    {
        std::fprintf(stderr, "usage: sc_analyze_fixtures DIR\n");
        return 2;
    }
    std::string const dir = argv[1];
    try
    {
        for (char const* sub : {"hand", "median", "planted", "spectrum", "bad"})
            std::filesystem::create_directories(dir + "/" + sub);
        write_fixture(dir + "/hand/hand.h5", hand());
        write_fixture(dir + "/median/median.h5", median());
        for (auto const& [name, fx] : planted::packings())
            write_fixture(dir + "/planted/" + name, fx);
        for (int variant : {0, 1, 2})
        {
            Fixture fx = hand();
            fx.spectrum = spectra::hand(variant);
            write_fixture(dir + "/spectrum/hand" + std::to_string(variant) + ".h5", fx);
        }
        bad_files(dir + "/bad");
    }
    catch (std::exception const& e)
    {
        std::fprintf(stderr, "sc_analyze_fixtures: %s\n", e.what());
        return 1;
    }
    return 0;
}
