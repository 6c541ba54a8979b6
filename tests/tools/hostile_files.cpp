// Writes the hostile files of the readers' bad-input table: each one a good packing or
// checkpoint that sc_jam wrote, spoiled in one way (truncated at seeded-random offsets, a
// foreign HDF5 file, the wrong format or a newer format_version, a dataset missing, of the
// wrong shape or type, NaN/Inf in positions, quaternions or axes, non-unit quaternions, N = 0,
// ...), and a table of them for tests/tools/hostile_files.sh.
//
//   hostile_files PACKING.h5 CHECKPOINT.h5 OUTDIR SEED     files and OUTDIR/cases.tsv
//   hostile_files --markdown                               the table of cases (docs/hostile_files.md)
//
// cases.tsv, one line per file: ID, READERS, EXPECT, WHAT. READERS holds f (sc_jam --from),
// r (sc_jam --resume), a (sc_analyze), p (Python: scpack.load, through `scpack info`): the
// readers that must refuse the file with exit 2 and one line naming the file and EXPECT (the
// dataset or attribute at fault).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "h5util.hpp"

namespace
{

namespace h5 = scjam::h5;
using h5::Handle;

double const nan = std::numeric_limits<double>::quiet_NaN();
double const inf = std::numeric_limits<double>::infinity();

using Bytes = std::vector<unsigned char>;

Bytes slurp(std::string const& path)
{
    std::ifstream in(path, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
void spit(std::string const& path, Bytes const& b)
{
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<char const*>(b.data()), std::streamsize(b.size()));
}

// --- edits of an open file -------------------------------------------------------------------
void del(hid_t f, std::string const& path) { h5::check(H5Ldelete(f, path.c_str(), H5P_DEFAULT), "delete " + path); }

void put(hid_t f, std::string const& path, std::vector<double> const& v, std::vector<hsize_t> const& dims)
{
    if (h5::exists(f, path))
        del(f, path);
    h5::write(f, path, v.data(), dims);
}
void put_int(hid_t f, std::string const& path, std::vector<int> const& v, std::vector<hsize_t> const& dims)
{
    if (h5::exists(f, path))
        del(f, path);
    h5::write(f, path, v.data(), dims);
}
void put_string(hid_t f, std::string const& path, std::string const& s)
{
    if (h5::exists(f, path))
        del(f, path);
    h5::write_string(f, path, s);
}
// Element k of a dataset (row-major) set to x, the shape kept.
void poke(hid_t f, std::string const& path, std::size_t k, double x)
{
    std::vector<hsize_t> dims;
    auto v = h5::read<double>(f, path, &dims);
    v.at(k) = x;
    put(f, path, v, dims);
}
// Every value times s.
void scale(hid_t f, std::string const& path, double s)
{
    std::vector<hsize_t> dims;
    auto v = h5::read<double>(f, path, &dims);
    for (auto& x : v)
        x *= s;
    put(f, path, v, dims);
}
// Keep the first `rows` rows.
void keep_rows(hid_t f, std::string const& path, hsize_t rows)
{
    std::vector<hsize_t> dims;
    auto v = h5::read<double>(f, path, &dims);
    hsize_t width = 1;
    for (std::size_t k = 1; k < dims.size(); ++k)
        width *= dims[k];
    v.resize(std::size_t(rows * width));
    dims[0] = rows;
    put(f, path, v, dims);
}
// Same values, another shape (the element count may change: cut or padded with 0).
void reshape(hid_t f, std::string const& path, std::vector<hsize_t> const& dims)
{
    auto v = h5::read<double>(f, path);
    hsize_t n = 1;
    for (auto d : dims)
        n *= d;
    v.resize(std::size_t(n), 0.0);
    put(f, path, v, dims);
}
void set_attr_string(hid_t f, std::string const& name, std::string const& value)
{
    if (H5Aexists(f, name.c_str()) > 0)
        h5::check(H5Adelete(f, name.c_str()), "delete attribute " + name);
    h5::attr_string(f, name, value);
}
void set_attr_int(hid_t f, std::string const& name, int value)
{
    if (H5Aexists(f, name.c_str()) > 0)
        h5::check(H5Adelete(f, name.c_str()), "delete attribute " + name);
    h5::attr<int>(f, name, value);
}
void del_attr(hid_t f, std::string const& name) { h5::check(H5Adelete(f, name.c_str()), "delete attribute " + name); }
hsize_t rows(hid_t f, std::string const& path) { return h5::shape(f, path).at(0); }

// --- the cases -------------------------------------------------------------------------------
enum Base
{
    packing = 1,    // the packing: sc_jam --from and sc_analyze read it
    checkpoint = 2, // the checkpoint: sc_jam --resume reads it
    both = 3
};

struct Case
{
    std::string id;     // the file is ID-p.h5 (from the packing) and/or ID-c.h5 (the checkpoint)
    int bases;          // which good files it spoils
    std::string expect; // what the readers' line must name
    std::string what;
    std::function<void(hid_t)> edit;         // an edit of the open file, or
    std::function<Bytes(Bytes const&)> raw;  // a rewrite of its bytes
    std::string readers_packing = "fap";     // the readers of the packing variant (f, a, p)
};

std::vector<Case> cases(std::uint64_t seed)
{
    std::vector<Case> c;
    auto add_edit = [&](std::string id, int bases, std::string expect, std::string what, std::function<void(hid_t)> e,
                        std::string pr = "fap") {
        c.push_back({std::move(id), bases, std::move(expect), std::move(what), std::move(e), {}, std::move(pr)});
    };
    auto add_raw = [&](std::string id, int bases, std::string expect, std::string what,
                       std::function<Bytes(Bytes const&)> r) {
        c.push_back({std::move(id), bases, std::move(expect), std::move(what), {}, std::move(r)});
    };

    // the file as a whole
    add_raw("empty", both, "not an HDF5 file", "an empty file (0 bytes)", [](Bytes const&) { return Bytes{}; });
    add_raw("text", both, "not an HDF5 file", "a text file", [](Bytes const&) {
        std::string const s = "{\"scene\": {\"n\": 128}}\n";
        return Bytes(s.begin(), s.end());
    });
    // truncated at seeded-random offsets: in the superblock, in the first 4 KiB, anywhere, and
    // the last byte off
    for (int k = 0; k < 4; ++k)
        add_raw("truncated" + std::to_string(k), both, "truncated", "", [seed, k](Bytes const& b) {
            std::mt19937_64 rng(seed * 4 + std::uint64_t(k));
            std::size_t const hi = k == 0 ? 96 : k == 1 ? 4096 : b.size() - 1;
            std::size_t const at = k == 3 ? b.size() - 1 : std::uniform_int_distribution<std::size_t>(8, hi)(rng);
            return Bytes(b.begin(), b.begin() + std::ptrdiff_t(at));
        });
    add_raw("foreign", both, "format", "a foreign HDF5 file (one dataset /data, no attributes)", [](Bytes const&) {
        std::string const tmp = "foreign.tmp.h5";
        {
            Handle f = h5::create_file(tmp);
            std::vector<double> v(12, 1.0);
            h5::write(f, "data", v.data(), {4, 3});
        }
        Bytes b = slurp(tmp);
        std::filesystem::remove(tmp);
        return b;
    });
    add_edit("format_other", both, "format", "format attribute 'h5md'", [](hid_t f) { set_attr_string(f, "format", "h5md"); });
    add_edit("format_int", both, "format", "format attribute an integer", [](hid_t f) { set_attr_int(f, "format", 1); });
    add_edit("format_missing", both, "format", "no format attribute", [](hid_t f) { del_attr(f, "format"); });
    add_edit("version2", both, "format_version", "format_version 2 (newer)", [](hid_t f) { set_attr_int(f, "format_version", 2); });
    add_edit("version0", both, "format_version", "format_version 0", [](hid_t f) { set_attr_int(f, "format_version", 0); });
    add_edit("version_missing", both, "format_version", "no format_version attribute",
             [](hid_t f) { del_attr(f, "format_version"); });
    add_edit("version_string", both, "format_version", "format_version a string '1'",
             [](hid_t f) { set_attr_string(f, "format_version", "1"); });
    // the other kind of file under the reader: a checkpoint for --from and sc_analyze, a packing for --resume
    add_edit("other_kind", both, "checkpoint", "the other kind (a checkpoint read as a packing and back)", [](hid_t f) {
        bool const is_packing = h5::read_attr_string(f, "/", "format") == "scpack-packing";
        set_attr_string(f, "format", is_packing ? "scpack-checkpoint" : "scpack-packing");
    });

    // the rods
    std::string const pos = "/particles/position", q = "/particles/quaternion", d = "/particles/diameter",
                      l = "/particles/length", ax = "/particles/axis";
    add_edit("pos_missing", both, pos, "no " + pos, [=](hid_t f) { del(f, pos); });
    add_edit("pos_n2", both, pos, pos + " of shape (N, 2)", [=](hid_t f) { reshape(f, pos, {rows(f, pos), 2}); });
    add_edit("pos_flat", both, pos, pos + " flat (3N)", [=](hid_t f) { reshape(f, pos, {3 * rows(f, pos)}); });
    add_edit("pos_string", both, pos, pos + " a string", [=](hid_t f) { put_string(f, pos, "0 0 0"); });
    add_edit("pos_nan", both, pos, "NaN in " + pos, [=](hid_t f) { poke(f, pos, 7, nan); });
    add_edit("pos_inf", both, pos, "Inf in " + pos, [=](hid_t f) { poke(f, pos, 0, -inf); });
    add_edit("n0", both, pos, "N = 0 (every per-rod dataset empty)", [=](hid_t f) {
        for (std::string const& p : {pos, q, d, l, ax, std::string("/checkpoint/velocity"),
                                     std::string("/checkpoint/angular_momentum")})
            if (h5::exists(f, p))
                keep_rows(f, p, 0);
    });
    add_edit("n1", both, pos, "N = 1 (one rod; the stored config says 128)", [=](hid_t f) {
        for (std::string const& p : {pos, q, d, l, ax, std::string("/checkpoint/velocity"),
                                     std::string("/checkpoint/angular_momentum")})
            if (h5::exists(f, p))
                keep_rows(f, p, 1);
        if (h5::exists(f, "/contacts/i")) // no contact may name a rod that is gone
            for (std::string const& p : {"i", "j", "end_i", "end_j", "overlap", "force", "com_separation", "normal",
                                         "s_i", "s_j", "image"})
                keep_rows(f, "/contacts/" + p, 0);
    }, "f");
    add_edit("quat_missing", both, q, "no " + q, [=](hid_t f) { del(f, q); });
    add_edit("quat_n3", both, q, q + " of shape (N, 3)", [=](hid_t f) { reshape(f, q, {rows(f, q), 3}); });
    add_edit("quat_rows", both, q, q + " one row short", [=](hid_t f) { keep_rows(f, q, rows(f, q) - 1); });
    add_edit("quat_nan", both, q, "NaN in " + q, [=](hid_t f) { poke(f, q, 5, nan); });
    add_edit("quat_inf", both, q, "Inf in " + q, [=](hid_t f) { poke(f, q, 2, inf); });
    add_edit("quat_long", both, q, q + " not unit (every row times 1.5)", [=](hid_t f) { scale(f, q, 1.5); });
    add_edit("quat_zero", both, q, q + " a zero row", [=](hid_t f) {
        for (int k = 0; k < 4; ++k)
            poke(f, q, std::size_t(4 * 3 + k), 0.0);
    });
    add_edit("axis_nan", packing, ax, "NaN in " + ax, [=](hid_t f) { poke(f, ax, 4, nan); });
    add_edit("axis_long", packing, ax, ax + " not unit (times 2)", [=](hid_t f) { scale(f, ax, 2.0); });
    add_edit("axis_n2", packing, ax, ax + " of shape (N, 2)", [=](hid_t f) { reshape(f, ax, {rows(f, ax), 2}); });
    add_edit("diam_rows", both, d, d + " one row short", [=](hid_t f) { keep_rows(f, d, rows(f, d) - 1); });
    add_edit("diam_2d", both, d, d + " of shape (N, 1)", [=](hid_t f) { reshape(f, d, {rows(f, d), 1}); });
    add_edit("diam_zero", both, d, d + " a zero", [=](hid_t f) { poke(f, d, 3, 0.0); });
    add_edit("diam_nan", both, d, "NaN in " + d, [=](hid_t f) { poke(f, d, 0, nan); });
    add_edit("length_neg", both, l, l + " negative", [=](hid_t f) { poke(f, l, 1, -2.0); });
    add_edit("length_inf", both, l, "Inf in " + l, [=](hid_t f) { poke(f, l, 1, inf); });
    add_edit("length_missing", both, l, "no " + l, [=](hid_t f) { del(f, l); });
    // the box
    add_edit("edge_nan", both, "/box/edge", "NaN box edge", [](hid_t f) { put(f, "/box/edge", {nan}, {}); });
    add_edit("edge_zero", both, "/box/edge", "box edge 0", [](hid_t f) { put(f, "/box/edge", {0.0}, {}); });
    add_edit("edge_vector", both, "/box/edge", "box edge a vector (2)", [](hid_t f) { put(f, "/box/edge", {5, 5}, {2}); });
    add_edit("strain_inf", both, "/box/shear_strain", "Inf box shear strain",
             [](hid_t f) { put(f, "/box/shear_strain", {inf}, {}); }, "fp");
    // rods that do not fit their box (the minimum image): the run failed with exit 1
    add_edit("length_huge", both, l, l + " 1e300 (longer than the box)", [=](hid_t f) { poke(f, l, 1, 1e300); }, "f");
    add_edit("diam_huge", both, d, d + " 1e300 (wider than the box)", [=](hid_t f) { poke(f, d, 0, 1e300); }, "f");
    add_edit("edge_tiny", both, "/box/edge", "box edge 1e-300", [](hid_t f) { put(f, "/box/edge", {1e-300}, {}); }, "f");
    add_edit("strain_huge", both, "/box/shear_strain", "box shear strain 1e300",
             [](hid_t f) { put(f, "/box/shear_strain", {1e300}, {}); }, "f");
    // 2e8 rods declared in a small file (chunks never written read as zeros): refused before
    // anything is allocated (it took 20 s and 4.7 GB)
    add_edit("rods_declared", both, pos, pos + " declared (2e8, 3) in a small file", [=](hid_t f) {
        del(f, pos);
        hsize_t dims[2] = {200000000, 3}, chunk[2] = {65536, 3};
        Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose, "space");
        Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "plist");
        h5::check(H5Pset_chunk(plist, 2, chunk), "chunk");
        Handle ds(H5Dcreate2(f, pos.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, plist, H5P_DEFAULT), H5Dclose,
                  "create " + pos);
    });
    // the stored config (the packing's for --from, the checkpoint's for --resume)
    add_edit("config_missing", both, "/config/resolved", "no /config/resolved", [](hid_t f) { del(f, "/config/resolved"); }, "f");
    add_edit("config_not_json", both, "/config/resolved", "/config/resolved not JSON",
             [](hid_t f) { put_string(f, "/config/resolved", "{\"scene\": {\"n\": 12"); }, "fp");
    add_edit("config_int", both, "/config/resolved", "/config/resolved an integer dataset",
             [](hid_t f) { put_int(f, "/config/resolved", {1}, {}); }, "fp");
    add_edit("config_bad_value", both, "/config/resolved", "/config/resolved with run.dt = -1",
             [](hid_t f) {
                 std::string s = h5::read_string(f, "/config/resolved");
                 auto const at = s.find("\"dt\": ");
                 s = s.substr(0, at) + "\"dt\": -1" + s.substr(s.find_first_of(",\n}", at));
                 put_string(f, "/config/resolved", s);
             },
             "f");

    // the checkpoint's minimiser state (sc_jam --resume only)
    std::string const v = "/checkpoint/velocity", am = "/checkpoint/angular_momentum";
    add_edit("vel_rows", checkpoint, v, v + " one row short", [=](hid_t f) { keep_rows(f, v, rows(f, v) - 1); });
    add_edit("vel_nan", checkpoint, v, "NaN in " + v, [=](hid_t f) { poke(f, v, 10, nan); });
    add_edit("vel_missing", checkpoint, v, "no /checkpoint group", [](hid_t f) { del(f, "/checkpoint"); });
    add_edit("angmom_n2", checkpoint, am, am + " of shape (N, 2)", [=](hid_t f) { reshape(f, am, {rows(f, am), 2}); });
    add_edit("angmom_inf", checkpoint, am, "Inf in " + am, [=](hid_t f) { poke(f, am, 0, inf); });
    add_edit("fire_mix3", checkpoint, "/checkpoint/fire_mix", "/checkpoint/fire_mix of 3 values",
             [](hid_t f) { keep_rows(f, "/checkpoint/fire_mix", 3); });
    add_edit("fire_red_nan", checkpoint, "/checkpoint/fire_reductions", "NaN in /checkpoint/fire_reductions",
             [](hid_t f) { poke(f, "/checkpoint/fire_reductions", 0, nan); });
    add_edit("fire_dt_zero", checkpoint, "/checkpoint/fire_dt", "/checkpoint/fire_dt 0",
             [](hid_t f) { put(f, "/checkpoint/fire_dt", {0.0}, {}); });
    add_edit("fire_dt_nan", checkpoint, "/checkpoint/fire_dt", "NaN /checkpoint/fire_dt",
             [](hid_t f) { put(f, "/checkpoint/fire_dt", {nan}, {}); });
    add_edit("fire_step_neg", checkpoint, "/checkpoint/fire_step", "/checkpoint/fire_step -5",
             [](hid_t f) { put_int(f, "/checkpoint/fire_step", {-5}, {}); });
    add_edit("fire_npos_string", checkpoint, "/checkpoint/fire_n_positive", "/checkpoint/fire_n_positive a string",
             [](hid_t f) { put_string(f, "/checkpoint/fire_n_positive", "3"); });
    add_edit("fire_alpha_big", checkpoint, "/checkpoint/fire_alpha", "/checkpoint/fire_alpha 7 (outside [0, 1])",
             [](hid_t f) { put(f, "/checkpoint/fire_alpha", {7.0}, {}); });
    add_edit("sessions_neg", checkpoint, "/checkpoint/sessions_before", "/checkpoint/sessions_before -1",
             [](hid_t f) { put_int(f, "/checkpoint/sessions_before", {-1}, {}); });

    // the contacts and the run (sc_analyze only)
    add_edit("contacts_i_missing", packing, "/contacts/i", "no /contacts/i", [](hid_t f) { del(f, "/contacts/i"); }, "ap");
    add_edit("contacts_i_range", packing, "/contacts/i", "a contact index N",
             [](hid_t f) {
                 auto i = h5::read<int>(f, "/contacts/i");
                 i.at(2) = int(rows(f, "/particles/position"));
                 put_int(f, "/contacts/i", i, {hsize_t(i.size())});
             },
             "ap");
    add_edit("contacts_force_n2", packing, "/contacts/force", "/contacts/force of shape (M, 2)",
             [](hid_t f) { reshape(f, "/contacts/force", {rows(f, "/contacts/force"), 2}); }, "ap");
    add_edit("contacts_overlap_nan", packing, "/contacts/overlap", "NaN in /contacts/overlap",
             [](hid_t f) { poke(f, "/contacts/overlap", 1, nan); }, "ap");
    add_edit("contacts_end_double", packing, "/contacts/end_i", "/contacts/end_i as doubles",
             [](hid_t f) {
                 std::vector<hsize_t> dims;
                 auto e = h5::read<double>(f, "/contacts/end_i", &dims);
                 put(f, "/contacts/end_i", e, dims);
             },
             "ap");
    add_edit("run_status_missing", packing, "/run", "no /run status attribute",
             [](hid_t f) { h5::check(H5Adelete_by_name(f, "/run", "status", H5P_DEFAULT), "delete status"); }, "ap");
    add_edit("response_strain_nan", packing, "/response/bulk/strain", "NaN in /response/bulk/strain",
             [](hid_t f) { poke(f, "/response/bulk/strain", 2, nan); }, "ap");
    add_edit("response_p_rows", packing, "/response/bulk/p", "/response/bulk/p one row short",
             [](hid_t f) { keep_rows(f, "/response/bulk/p", rows(f, "/response/bulk/p") - 1); }, "ap");
    return c;
}

void markdown()
{
    std::printf("| case | what | spoils | readers | the line names |\n|---|---|---|---|---|\n");
    for (auto const& c : cases(1))
    {
        std::string readers;
        if (c.bases & packing)
            for (char r : c.readers_packing)
                readers += std::string(readers.empty() ? "" : ", ") +
                           (r == 'f' ? "`--from`" : r == 'a' ? "`sc_analyze`" : "`scpack.load`");
        if (c.bases & checkpoint)
            readers += std::string(readers.empty() ? "" : ", ") + "`--resume`";
        std::string const what = c.what.empty() ? "truncated at a seeded-random offset" : c.what;
        char const* spoils = c.bases == both ? "packing, checkpoint" : c.bases == packing ? "packing" : "checkpoint";
        std::printf("| `%s` | %s | %s | %s | `%s` |\n", c.id.c_str(), what.c_str(), spoils, readers.c_str(), c.expect.c_str());
    }
}

} // namespace

int main(int argc, char** argv)
{
    h5::quiet();
    if (argc == 2 && std::string(argv[1]) == "--markdown")
    {
        markdown();
        return 0;
    }
    if (argc != 5)
    {
        std::fprintf(stderr, "usage: hostile_files PACKING.h5 CHECKPOINT.h5 OUTDIR SEED | --markdown\n");
        return 2;
    }
    std::string const base[3] = {"", argv[1], argv[2]};
    std::filesystem::path const out = argv[3];
    std::uint64_t const seed = std::stoull(argv[4]);
    std::filesystem::create_directories(out);
    std::ofstream tsv(out / "cases.tsv");
    int files = 0;
    for (auto const& c : cases(seed))
        for (int b : {int(packing), int(checkpoint)})
        {
            if (!(c.bases & b))
                continue;
            std::string const id = c.id + (b == packing ? "-p" : "-c");
            std::string const path = (out / (id + ".h5")).string();
            Bytes const good = slurp(base[b]);
            try
            {
                if (c.raw)
                    spit(path, c.raw(good));
                else
                {
                    spit(path, good);
                    Handle f(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "open " + path);
                    c.edit(f);
                }
            }
            catch (std::exception const& e)
            {
                std::fprintf(stderr, "hostile_files: %s: %s\n", id.c_str(), e.what());
                return 1;
            }
            std::string what = c.what;
            if (what.empty())
                what = "truncated to " + std::to_string(std::filesystem::file_size(path)) + " of " +
                       std::to_string(good.size()) + " bytes";
            tsv << id << '\t' << (b == packing ? c.readers_packing : "r") << '\t' << c.expect << '\t' << what << '\n';
            ++files;
        }
    std::printf("%d hostile files in %s (seed %llu)\n", files, out.c_str(), (unsigned long long)seed);
    return 0;
}
