#pragma once
// Reading one of sc_jam's own HDF5 files as if it were hostile: the file is checked to be
// HDF5 and whole (and does not crash HDF5: h5_probe.hpp), its root attributes `format` and `format_version` are checked, and every
// dataset is read with its shape, its type class and (for numbers) finite values checked.
// Every failure is an h5::Error whose what() is one line, "PATH: WHERE: why", naming the file
// and the dataset or attribute. Nothing here knows about scpack (input.cpp does).

#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "h5_probe.hpp"
#include "h5util.hpp"

namespace scjam::h5
{

constexpr long long any_size = -1; // a dimension of any size in a wanted shape

class Reader
{
  public:
    // Opens `path` for a file of root attribute format = `format`, format_version 1. `others`:
    // formats that are known, with what to say when one is met instead.
    Reader(std::string path, std::string const& format, std::vector<std::pair<std::string, std::string>> const& others)
        : path_(std::move(path))
    {
        quiet();
        if (std::string const why = not_regular_file(path_); !why.empty())
            throw Error(path_ + ": " + why);
        probe(path_); // a file that crashes or hangs HDF5 stops here (h5_probe.hpp)
        if (H5Fis_hdf5(path_.c_str()) <= 0)
            throw Error(path_ + ": not an HDF5 file (or truncated before its superblock)");
        hid_t const id = H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        if (id < 0)
            throw Error(path_ + ": cannot be opened as HDF5 (truncated or damaged)");
        f_ = Handle(id, H5Fclose, "open " + path_);
        std::string const found = root_string("format", "not a file sc_jam wrote");
        if (found != format)
        {
            for (auto const& [name, say] : others)
                if (found == name)
                    fail("attribute format", "'" + found + "': " + say);
            fail("attribute format", "'" + found + "' is not " + format);
        }
        if (H5Aexists(f_, "format_version") <= 0)
            fail("attribute format_version", "missing");
        if (type_class_of_attr("format_version") != H5T_INTEGER)
            fail("attribute format_version", "not an integer");
        int const version = read_attr<int>(f_, "/", "format_version");
        if (version != 1)
            fail("attribute format_version", std::to_string(version) + " (this reader knows version 1)");
    }

    [[noreturn]] void fail(std::string const& where, std::string const& why) const
    {
        throw Error(path_ + ": " + where + ": " + why);
    }
    bool has(std::string const& name) const { return exists(f_, name); }
    hid_t id() const { return f_; }
    std::string const& path() const { return path_; }

    // Numbers of the wanted shape ({} a scalar; any_size a free dimension), integer or
    // floating point in the file, every one finite.
    std::vector<double> reals(std::string const& name, std::vector<long long> const& want) const
    {
        auto v = numbers<double>(name, want, false);
        for (std::size_t k = 0; k < v.size(); ++k)
            if (!std::isfinite(v[k]))
                fail(name, "non-finite value at element " + std::to_string(k));
        return v;
    }
    double real(std::string const& name) const { return reals(name, {})[0]; }
    // Integers in the file (not floating point) of the wanted shape.
    std::vector<long long> integers(std::string const& name, std::vector<long long> const& want) const
    {
        return numbers<long long>(name, want, true);
    }
    long long integer(std::string const& name) const { return integers(name, {})[0]; }
    // A scalar variable-length string.
    std::string text(std::string const& name) const
    {
        if (!has(name))
            fail(name, "missing");
        {
            Handle ds(H5Dopen2(f_, name.c_str(), H5P_DEFAULT), H5Dclose, "open " + name);
            Handle t(H5Dget_type(ds), H5Tclose, "type of " + name);
            if (H5Tget_class(t) != H5T_STRING || H5Tis_variable_str(t) <= 0)
                fail(name, "not a string");
        }
        if (!shape_of(name).empty())
            fail(name, "not a scalar string");
        try
        {
            return read_string(f_, name);
        }
        catch (Error const& e)
        {
            fail(name, std::string(e.what()) + " (damaged file?)");
        }
    }

  private:
    std::string root_string(std::string const& name, std::string const& missing) const
    {
        if (H5Aexists(f_, name.c_str()) <= 0)
            fail("attribute " + name, "missing: " + missing);
        if (type_class_of_attr(name) != H5T_STRING)
            fail("attribute " + name, "not a string");
        try
        {
            return read_attr_string(f_, "/", name);
        }
        catch (Error const&)
        {
            fail("attribute " + name, "unreadable");
        }
    }
    H5T_class_t type_class_of_attr(std::string const& name) const
    {
        Handle a(H5Aopen(f_, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
        Handle t(H5Aget_type(a), H5Tclose, "type of attribute " + name);
        return H5Tget_class(t);
    }
    std::vector<hsize_t> shape_of(std::string const& name) const
    {
        try
        {
            return shape(f_, name);
        }
        catch (Error const& e)
        {
            fail(name, std::string(e.what()) + " (damaged file?)");
        }
    }
    template <class T>
    std::vector<T> numbers(std::string const& name, std::vector<long long> const& want, bool integers_only) const
    {
        if (!has(name))
            fail(name, "missing");
        H5T_class_t cls;
        {
            Handle ds(H5Dopen2(f_, name.c_str(), H5P_DEFAULT), H5Dclose, "open " + name);
            Handle t(H5Dget_type(ds), H5Tclose, "type of " + name);
            cls = H5Tget_class(t);
        }
        if (integers_only && cls != H5T_INTEGER)
            fail(name, "not integers");
        if (cls != H5T_INTEGER && cls != H5T_FLOAT)
            fail(name, "not numbers");
        std::vector<hsize_t> const dims = shape_of(name);
        bool ok = dims.size() == want.size();
        for (std::size_t k = 0; ok && k < dims.size(); ++k)
            ok = want[k] == any_size || (long long)dims[k] == want[k];
        if (!ok)
            fail(name, "shape " + text_of(dims) + ", expected " + text_of(want));
        double elements = 1;
        for (auto d : dims)
            elements *= double(d);
        if (std::string const why = oversized(f_, elements, double(sizeof(T))); !why.empty())
            fail(name, why);
        try
        {
            return read<T>(f_, name);
        }
        catch (Error const& e)
        {
            fail(name, std::string(e.what()) + " (damaged file?)");
        }
    }
    template <class D> static std::string text_of(std::vector<D> const& d)
    {
        if (d.empty())
            return "scalar";
        std::string s = "(";
        for (std::size_t k = 0; k < d.size(); ++k)
            s += (k ? ", " : "") + ((long long)d[k] == any_size ? std::string("N") : std::to_string(d[k]));
        return s + ")";
    }

    std::string path_;
    Handle f_;
};

} // namespace scjam::h5
