#include "response_io.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "atomic_file.hpp"
#include "h5_sink.hpp"
#include "scpack/linear_response/hessian_moduli.hpp"

namespace scjam
{
scpack::analysis::ModulusFit fit_series(scpack::protocol::ResponseSeries const& s)
{
    return scpack::analysis::fit_modulus(scpack::protocol::strain_points(s));
}

void complete_hessian(Response& r, Settings const& s)
{
    if (!r.has_hessian)
        return;
    auto const t0 = std::chrono::steady_clock::now();
    HessianStart const& h = r.hessian_start;
    HessianRecord& o = r.hessian;
    o.start = h.record;
    o.residual_force = h.record.residual_force, o.residual_torque = h.record.residual_torque;
    o.converged = h.record.status == scpack::minimize::Status::converged;
    auto const m = scpack::linear_response::hessian_moduli(h.packing, h.contacts, s.params.contact);
    o.K = m.K, o.K_s = m.K_s, o.mu = m.mu, o.mu_s = m.mu_s;
    o.K_affine = m.K_affine, o.K_s_affine = m.K_s_affine, o.mu_affine = m.mu_affine, o.mu_s_affine = m.mu_s_affine;
    o.p = m.p, o.p_s = m.p_s, o.sigma = m.sigma, o.sigma_s = m.sigma_s;
    o.residual_bulk = m.residual_bulk, o.residual_shear = m.residual_shear;
    o.asymmetry = m.asymmetry, o.shift = m.shift;
    o.dofs = m.dofs, o.nonzeros = m.nonzeros, o.contacts = m.contacts;
    o.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.wall_seconds += o.solve_seconds;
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
