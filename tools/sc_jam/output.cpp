#include "output.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <stdexcept>

#include "atomic_file.hpp"
#include "h5_sink.hpp"
#include "scpack/version.hpp"

#ifndef SCJAM_GIT_REVISION
#define SCJAM_GIT_REVISION "unknown"
#endif

namespace scjam
{
namespace
{

using h5::Handle;

// Fill an in-memory file through `fill`, then write its bytes atomically (atomic_file.hpp):
// the name gets the whole file or keeps what it had.
template <class Fill> FileId atomic_h5(std::string const& path, Fill const& fill)
{
    std::vector<unsigned char> bytes;
    {
        Handle f = h5::create_memory_file(path);
        fill(hid_t(f));
        bytes = h5::image(f);
    }
    return write_file_atomic(path, bytes.data(), bytes.size());
}

} // namespace

Provenance make_provenance(Outcome const* o, Settings const& s, std::string const& command_line)
{
    Provenance p;
    p.scpack_version = scpack::version;
    p.git_revision = SCJAM_GIT_REVISION;
    p.backend = o ? o->backend_name : s.backend;
    p.device = o ? o->device : "";
    p.threads = o ? o->threads : s.threads;
    char host[256] = {};
    if (::gethostname(host, sizeof host - 1) != 0)
        host[0] = 0;
    p.host = host;
    std::time_t const t = std::time(nullptr);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
    p.date = buf;
    p.command_line = command_line;
    return p;
}

void write_packing(std::string const& path, Outcome const& o, Settings const& s, std::string const& config_given,
                   std::string const& config_resolved, Provenance const& prov, Response const* response,
                   PressureRung const* rung)
{
    h5::quiet();
    atomic_h5(path, [&](hid_t f) {
        h5::Sink sink(f);
        layout::packing(sink, o, s, config_given, config_resolved, prov, response, rung);
    });
}

std::string rung_output_path(Settings const& s, std::size_t k)
{
    if (s.pressure.targets.size() <= 1)
        return s.output_path;
    std::string stem = s.output_path;
    if (stem.size() > 3 && stem.compare(stem.size() - 3, 3, ".h5") == 0)
        stem.resize(stem.size() - 3);
    char num[32];
    std::snprintf(num, sizeof num, ".rung%02zu.h5", k);
    return stem + num;
}

FileId write_checkpoint(std::string const& path, Checkpoint const& c, std::string const& config_given,
                        std::string const& config_resolved, Provenance const& prov)
{
    h5::quiet();
    return atomic_h5(path, [&](hid_t f) {
        h5::Sink sink(f);
        layout::checkpoint(sink, c, config_given, config_resolved, prov);
    });
}

} // namespace scjam
