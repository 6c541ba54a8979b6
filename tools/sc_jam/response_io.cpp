#include "response_io.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "atomic_file.hpp"
#include "h5_sink.hpp"
#include "scpack/linear_response/hessian_moduli.hpp"
#include "scpack/linear_response/spectrum.hpp"

namespace scjam
{
scpack::analysis::ModulusFit fit_series(scpack::protocol::ResponseSeries const& s)
{
    return scpack::analysis::fit_modulus(scpack::protocol::strain_points(s));
}

void complete_hessian(Response& r, Settings const& s)
{
    HessianStart const& h = r.hessian_start;
    r.hessian.start = h.record;
    if (r.has_hessian)
    {
        r.hessian.moduli = scpack::linear_response::hessian_moduli(h.packing, h.contacts, s.params.contact);
        r.wall_seconds += r.hessian.moduli.seconds;
    }
    if (r.has_spectrum)
    {
        r.spectrum = scpack::linear_response::spectrum(h.packing, h.contacts, s.params.contact, double(s.params.mass));
        r.wall_seconds += r.spectrum.seconds;
    }
}

void write_response(hid_t file, Response const& r, ProtocolSettings const& p)
{
    h5::Sink sink(file);
    layout::response(sink, r, p);
}

void write_response_copy(std::string const& input, std::string const& output, Response const& r,
                         ProtocolSettings const& p, std::string const& command_line)
{
    h5::quiet();
    if (file_id(input).exists() && file_id(input) == file_id(output))
        throw WriteError(output + " is the input packing " + input + ": it is never overwritten (nothing written)");
    // the input's bytes, changed in memory: the input is only read, and the output gets the
    // whole file or keeps what it had (atomic_file.hpp)
    std::vector<unsigned char> bytes;
    {
        std::ifstream in(input, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        if (!in && !in.eof())
            throw h5::Error(input + ": cannot be read again");
    }
    {
        h5::Handle f = h5::open_memory_copy(bytes, input);
        if (h5::exists(f, "response"))
            h5::check(H5Ldelete(f, "response", H5P_DEFAULT), "replace /response");
        h5::Sink sink(f);
        layout::ResponseSource const source{input, command_line};
        layout::response(sink, r, p, &source);
        bytes = h5::image(f);
    }
    write_file_atomic(output, bytes.data(), bytes.size());
}

} // namespace scjam
