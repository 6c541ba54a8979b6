#pragma once
// Thin RAII helpers over the HDF5 C API (only calls present in HDF5 1.10). Used by sc_jam's
// writer/reader and by the tool tests' own readers; nothing here knows about scpack.

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "atomic_file.hpp"

namespace scjam::h5
{

struct Error : std::runtime_error
{
    using std::runtime_error::runtime_error;
};

// One owned hid_t with its close function.
class Handle
{
  public:
    Handle() = default;
    Handle(hid_t id, herr_t (*close)(hid_t), std::string const& what) : id_(id), close_(close)
    {
        if (id_ < 0)
            throw Error("HDF5: " + what + " failed");
    }
    Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
    Handle& operator=(Handle&& o) noexcept
    {
        if (this != &o)
        {
            reset();
            id_ = o.id_;
            close_ = o.close_;
            o.id_ = -1;
        }
        return *this;
    }
    Handle(Handle const&) = delete;
    Handle& operator=(Handle const&) = delete;
    ~Handle() { reset(); }
    void reset()
    {
        if (id_ >= 0 && close_)
            close_(id_);
        id_ = -1;
    }
    operator hid_t() const { return id_; }
    hid_t id() const { return id_; }

  private:
    hid_t id_ = -1;
    herr_t (*close_)(hid_t) = nullptr;
};

inline void check(herr_t r, std::string const& what)
{
    if (r < 0)
        throw Error("HDF5: " + what + " failed");
}

// Silence HDF5's own error stack printing (we report our own messages).
inline void quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

inline Handle create_file(std::string const& path)
{
    return Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "create " + path);
}
inline Handle open_file(std::string const& path)
{
    return Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + path);
}
inline Handle create_group(hid_t loc, std::string const& name)
{
    return Handle(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "create group " + name);
}
inline Handle open_group(hid_t loc, std::string const& name)
{
    return Handle(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), H5Gclose, "open group " + name);
}

// An HDF5 file held in memory (the core driver without a backing store): HDF5 itself never
// writes to the disk; the caller writes image() with write_file_atomic (atomic_file.hpp).
// Why: when a write inside HDF5 fails (disk full, a file-size limit) the file cannot be
// closed, and HDF5 1.10 crashes at exit closing it again; and the bytes reach the name whole
// or not at all.
inline Handle memory_access()
{
    Handle p(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access list");
    check(H5Pset_fapl_core(p, std::size_t(1) << 20, 0), "core driver");
    return p;
}
// The name HDF5 gets for an in-memory file: one that cannot exist on the disk (the core driver
// refuses to open an image under the name of an existing file), "/dev/null" being no folder.
inline char const* memory_file_name() { return "/dev/null/in-memory.h5"; }
inline Handle create_memory_file(std::string const& what)
{
    Handle const fapl = memory_access();
    return Handle(H5Fcreate(memory_file_name(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), H5Fclose,
                  "create " + what + " in memory");
}
// A writable in-memory file from the bytes of one (changes stay in memory).
inline Handle open_memory_copy(std::vector<unsigned char> const& bytes, std::string const& what)
{
    Handle const fapl = memory_access();
    check(H5Pset_file_image(fapl, const_cast<unsigned char*>(bytes.data()), bytes.size()), "file image of " + what);
    return Handle(H5Fopen(memory_file_name(), H5F_ACC_RDWR, fapl), H5Fclose, "open the copy of " + what + " in memory");
}
// The bytes of an open file, as they would be on the disk.
inline std::vector<unsigned char> image(hid_t f)
{
    check(H5Fflush(f, H5F_SCOPE_GLOBAL), "flush");
    ssize_t const n = H5Fget_file_image(f, nullptr, 0);
    if (n < 0)
        throw Error("HDF5: size of the file image failed");
    std::vector<unsigned char> v(static_cast<std::size_t>(n));
    if (H5Fget_file_image(f, v.data(), v.size()) != n)
        throw Error("HDF5: file image failed");
    return v;
}

using scjam::temp_path_beside;

// True if every component of the path exists (H5Lexists needs the parents to exist).
inline bool exists(hid_t loc, std::string const& path)
{
    std::string part;
    std::size_t pos = 0;
    while (pos <= path.size())
    {
        std::size_t const next = path.find('/', pos);
        std::size_t const end = next == std::string::npos ? path.size() : next;
        part = path.substr(0, end);
        if (!part.empty() && part != "/" && H5Lexists(loc, part.c_str(), H5P_DEFAULT) <= 0)
            return false;
        if (next == std::string::npos)
            break;
        pos = next + 1;
    }
    return true;
}

template <class T> struct Types;
template <> struct Types<double>
{
    static hid_t mem() { return H5T_NATIVE_DOUBLE; }
    static hid_t file() { return H5T_IEEE_F64LE; }
};
template <> struct Types<int>
{
    static hid_t mem() { return H5T_NATIVE_INT; }
    static hid_t file() { return H5T_STD_I32LE; }
};
template <> struct Types<long long>
{
    static hid_t mem() { return H5T_NATIVE_LLONG; }
    static hid_t file() { return H5T_STD_I64LE; }
};

// Dataset of shape `dims` (empty dims: a scalar).
template <class T> void write(hid_t loc, std::string const& name, T const* data, std::vector<hsize_t> const& dims)
{
    Handle space = dims.empty() ? Handle(H5Screate(H5S_SCALAR), H5Sclose, "scalar space")
                                : Handle(H5Screate_simple(int(dims.size()), dims.data(), nullptr), H5Sclose, "space");
    Handle ds(H5Dcreate2(loc, name.c_str(), Types<T>::file(), space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
              "create dataset " + name);
    hsize_t n = 1;
    for (auto d : dims)
        n *= d;
    if (n > 0)
        check(H5Dwrite(ds, Types<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + name);
}
template <class T> void write(hid_t loc, std::string const& name, std::vector<T> const& v)
{
    write(loc, name, v.data(), {hsize_t(v.size())});
}
template <class T> void write_scalar(hid_t loc, std::string const& name, T v) { write(loc, name, &v, {}); }

inline Handle vlen_string_type()
{
    Handle t(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
    check(H5Tset_size(t, H5T_VARIABLE), "string size");
    check(H5Tset_cset(t, H5T_CSET_UTF8), "string cset");
    return t;
}

inline void write_string(hid_t loc, std::string const& name, std::string const& s)
{
    Handle t = vlen_string_type();
    Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
    Handle ds(H5Dcreate2(loc, name.c_str(), t, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
              "create dataset " + name);
    char const* p = s.c_str();
    check(H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), "write " + name);
}

inline void attr_string(hid_t loc, std::string const& name, std::string const& s)
{
    Handle t = vlen_string_type();
    Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
    Handle a(H5Acreate2(loc, name.c_str(), t, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "create attribute " + name);
    char const* p = s.c_str();
    check(H5Awrite(a, t, &p), "write attribute " + name);
}
// A string attribute of the object `obj` (a path from loc), e.g. a dataset's `units`.
inline void attr_string_of(hid_t loc, std::string const& obj, std::string const& name, std::string const& s)
{
    Handle t = vlen_string_type();
    Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
    Handle a(H5Acreate_by_name(loc, obj.c_str(), name.c_str(), t, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
             H5Aclose, "create attribute " + obj + "@" + name);
    char const* p = s.c_str();
    check(H5Awrite(a, t, &p), "write attribute " + obj + "@" + name);
}
template <class T> void attr(hid_t loc, std::string const& name, T v)
{
    Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
    Handle a(H5Acreate2(loc, name.c_str(), Types<T>::file(), space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
             "create attribute " + name);
    check(H5Awrite(a, Types<T>::mem(), &v), "write attribute " + name);
}

// --- reading -----------------------------------------------------------------------------
inline std::vector<hsize_t> shape(hid_t loc, std::string const& path)
{
    Handle ds(H5Dopen2(loc, path.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + path);
    Handle space(H5Dget_space(ds), H5Sclose, "space of " + path);
    int const rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> dims(rank > 0 ? std::size_t(rank) : 0);
    if (rank > 0)
        H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    return dims;
}

// The most bytes a dataset of a file of `file_bytes` may take in memory: what an uncompressed
// file holds, times 16 for another writer's compression or narrower types, plus 1 MiB, and
// never more than 16 GiB. A dataset declared larger is refused before anything is allocated:
// an 830 KB file declaring 2e8 rods took 20 s and 4.7 GB to refuse.
inline double max_dataset_bytes(double file_bytes)
{
    return std::min(16.0 * file_bytes + double(1 << 20), 16.0 * double(1ull << 30));
}

// Why a dataset of `elements` elements of `element_bytes` each in the file of `loc` cannot be
// read into memory, or "" when it can.
inline std::string oversized(hid_t loc, double elements, double element_bytes)
{
    hsize_t file_bytes = 0;
    hid_t const f = H5Iget_file_id(loc);
    if (f >= 0)
    {
        H5Fget_filesize(f, &file_bytes);
        H5Fclose(f);
    }
    double const bytes = elements * element_bytes, limit = max_dataset_bytes(double(file_bytes));
    if (bytes <= limit)
        return "";
    return "declares " + std::to_string((unsigned long long)elements) + " elements (" +
           std::to_string((unsigned long long)bytes) + " bytes), more than a file of " +
           std::to_string((unsigned long long)file_bytes) + " bytes can hold (at most " +
           std::to_string((unsigned long long)limit) + ")";
}

template <class T> std::vector<T> read(hid_t loc, std::string const& path, std::vector<hsize_t>* dims_out = nullptr)
{
    std::vector<hsize_t> const dims = shape(loc, path);
    double elements = 1;
    hsize_t n = 1;
    for (auto d : dims)
        n *= d, elements *= double(d);
    if (std::string const why = oversized(loc, elements, double(sizeof(T))); !why.empty())
        throw Error(path + ": " + why);
    std::vector<T> v(n);
    Handle ds(H5Dopen2(loc, path.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + path);
    if (n > 0)
        check(H5Dread(ds, Types<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + path);
    if (dims_out)
        *dims_out = dims;
    return v;
}
template <class T> T read_scalar(hid_t loc, std::string const& path)
{
    std::vector<T> v = read<T>(loc, path);
    if (v.size() != 1)
        throw Error("HDF5: " + path + " is not a scalar");
    return v[0];
}

inline std::string read_string(hid_t loc, std::string const& path)
{
    Handle ds(H5Dopen2(loc, path.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + path);
    Handle t = vlen_string_type();
    char* p = nullptr;
    check(H5Dread(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), "read " + path);
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
}

inline std::string read_attr_string(hid_t loc, std::string const& obj, std::string const& name)
{
    Handle a(H5Aopen_by_name(loc, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
             "open attribute " + obj + "@" + name);
    Handle t = vlen_string_type();
    char* p = nullptr;
    check(H5Aread(a, t, &p), "read attribute " + name);
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
}

template <class T> T read_attr(hid_t loc, std::string const& obj, std::string const& name)
{
    Handle a(H5Aopen_by_name(loc, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
             "open attribute " + obj + "@" + name);
    T v{};
    check(H5Aread(a, Types<T>::mem(), &v), "read attribute " + name);
    return v;
}

// Raw bytes of a dataset in its native type (for bit-for-bit comparisons).
inline std::vector<unsigned char> read_raw(hid_t loc, std::string const& path, std::vector<hsize_t>* dims_out = nullptr)
{
    std::vector<hsize_t> const dims = shape(loc, path);
    hsize_t n = 1;
    for (auto d : dims)
        n *= d;
    Handle ds(H5Dopen2(loc, path.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + path);
    Handle ft(H5Dget_type(ds), H5Tclose, "type of " + path);
    if (H5Tis_variable_str(ft) > 0)
    {
        std::string const s = read_string(loc, path);
        if (dims_out)
            *dims_out = dims;
        return {s.begin(), s.end()};
    }
    Handle nt(H5Tget_native_type(ft, H5T_DIR_ASCEND), H5Tclose, "native type of " + path);
    std::vector<unsigned char> v(std::size_t(n) * H5Tget_size(nt));
    if (n > 0)
        check(H5Dread(ds, nt, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + path);
    if (dims_out)
        *dims_out = dims;
    return v;
}

} // namespace scjam::h5
