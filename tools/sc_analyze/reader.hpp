#pragma once
// Checked reads from one open packing file, shared by the readers of its parts
// (packing_file.cpp, spectrum_file.cpp): every failure is a ReadError "PATH: DATASET: why".

#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "../sc_jam/h5util.hpp"
#include "packing_file.hpp"

namespace scanalyze::detail
{

namespace h5 = scjam::h5;
using h5::Handle;

constexpr long long any = -1; // a dimension of any size in a shape requirement

class Reader
{
  public:
    Reader(std::string path, hid_t file) : path_(std::move(path)), f_(file) {}

    [[noreturn]] void fail(std::string const& what, std::string const& why) const
    {
        throw ReadError(path_ + ": " + what + ": " + why);
    }
    bool has(std::string const& name) const { return h5::exists(f_, name); }

    // A dataset of the wanted shape (any = free dimension, {} = scalar) and type class
    // (floating point for double, integer for the index and flag arrays). Doubles must be
    // finite unless allow_nonfinite (the file's own fits may be NaN by design).
    template <class T>
    std::vector<T> data(std::string const& name, std::vector<long long> const& want, bool allow_nonfinite = false) const
    {
        if (!has(name))
            fail(name, "missing");
        std::vector<hsize_t> dims;
        std::vector<T> v;
        try
        {
            Handle ds(H5Dopen2(f_, name.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + name);
            Handle t(H5Dget_type(ds), H5Tclose, "type of " + name);
            H5T_class_t const cls = H5Tget_class(t);
            bool const want_float = std::is_floating_point_v<T>;
            if (want_float && cls != H5T_FLOAT && cls != H5T_INTEGER)
                fail(name, "not a number array");
            if (!want_float && cls != H5T_INTEGER)
                fail(name, "expected integers");
            double elements = 1;
            for (auto d : h5::shape(f_, name))
                elements *= double(d);
            if (std::string const why = h5::oversized(f_, elements, double(sizeof(T))); !why.empty())
                fail(name, why); // before anything is allocated
            v = h5::read<T>(f_, name, &dims);
        }
        catch (h5::Error const& e)
        {
            fail(name, std::string(e.what()) + " (truncated or damaged file?)");
        }
        bool ok = dims.size() == want.size();
        for (std::size_t k = 0; ok && k < dims.size(); ++k)
            ok = want[k] == any || (long long)dims[k] == want[k];
        if (!ok)
            fail(name, "shape " + shape_text(dims) + ", expected " + want_text(want));
        if constexpr (std::is_floating_point_v<T>)
            if (!allow_nonfinite)
                for (std::size_t k = 0; k < v.size(); ++k)
                    if (!std::isfinite(v[k]))
                        fail(name, "non-finite value at element " + std::to_string(k));
        return v;
    }
    template <class T> T scalar(std::string const& name, bool allow_nonfinite = false) const
    {
        return data<T>(name, {}, allow_nonfinite)[0];
    }
    std::string root_string_attr(std::string const& name) const
    {
        try
        {
            return h5::read_attr_string(f_, "/", name);
        }
        catch (h5::Error const&)
        {
            fail("attribute " + name, "not a string");
        }
    }

  private:
    static std::string shape_text(std::vector<hsize_t> const& d)
    {
        std::string s = "(";
        for (std::size_t k = 0; k < d.size(); ++k)
            s += (k ? ", " : "") + std::to_string(d[k]);
        return d.empty() ? "scalar" : s + ")";
    }
    static std::string want_text(std::vector<long long> const& d)
    {
        std::string s = "(";
        for (std::size_t k = 0; k < d.size(); ++k)
            s += (k ? ", " : "") + (d[k] == any ? std::string("M") : std::to_string(d[k]));
        return d.empty() ? "scalar" : s + ")";
    }
    std::string path_;
    hid_t f_;
};

// /response/spectrum of a file with n rods, or nullopt where it has none (spectrum_file.cpp).
std::optional<SpectrumData> read_spectrum(Reader const& r, std::size_t n);

} // namespace scanalyze::detail
