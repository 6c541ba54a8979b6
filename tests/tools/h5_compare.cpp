// Compares the packing datasets of two sc_jam files bit for bit.
//   h5_compare A.h5 B.h5
#include <cstdio>
#include <string>

#include "h5util.hpp"

int main(int argc, char** argv)
{
    if (argc != 3)
    {
        std::fprintf(stderr, "usage: h5_compare A.h5 B.h5\n");
        return 2;
    }
    using namespace scjam;
    h5::quiet();
    h5::Handle a = h5::open_file(argv[1]), b = h5::open_file(argv[2]);
    char const* paths[] = {
        "/particles/position", "/particles/quaternion", "/particles/axis", "/particles/diameter", "/particles/length",
        "/box/edge", "/box/shear_strain", "/contacts/i", "/contacts/j", "/contacts/overlap", "/contacts/normal",
        "/contacts/s_i", "/contacts/s_j", "/contacts/end_i", "/contacts/end_j", "/contacts/force", "/contacts/image",
        "/contacts_exact/overlap", "/observables/z", "/observables/p", "/observables/E", "/observables/P",
        "/observables_exact/E", "/run/steps", "/run/E", "/run/E_kin", "/run/max_force", "/run/max_torque",
        "/run/resets"};
    int bad = 0;
    for (char const* p : paths)
    {
        std::vector<hsize_t> da, db;
        auto const va = h5::read_raw(a, p, &da), vb = h5::read_raw(b, p, &db);
        if (da != db || va != vb)
        {
            std::printf("DIFFER: %s\n", p);
            ++bad;
        }
    }
    std::string const sa = h5::read_attr_string(a, "/run", "status"), sb = h5::read_attr_string(b, "/run", "status");
    if (sa != sb)
    {
        std::printf("DIFFER: /run status %s vs %s\n", sa.c_str(), sb.c_str());
        ++bad;
    }
    std::printf("%d of %zu datasets differ\n", bad, sizeof paths / sizeof *paths);
    return bad ? 1 : 0;
}
