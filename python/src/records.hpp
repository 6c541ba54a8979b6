#pragma once
// sc_jam's results as the Python side's nested records: the walk of tools/sc_jam/file_layout.hpp
// (the one description of sc_jam's files, which the HDF5 writer walks too) into a triple
// (items, attrs, units) of dicts per group, with the names, shapes and dtypes h5py reads from
// the file (int -> int32, long long -> int64, double -> float64, scalars -> Python numbers,
// strings -> str) and each dataset's `units` attribute in `units`. scpack/core.py turns the
// triples into Records, so that a packing jammed from Python and one loaded from sc_jam's file
// are the same object (the python_bindings test compares every dataset and attribute).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <string>

#include "file_layout.hpp"

namespace scpack_py
{

namespace py = pybind11;

// One group: its datasets and sub-groups (items), its HDF5 attributes, its datasets' units.
struct Group
{
    py::dict items, attrs, units;
    py::tuple triple() const { return py::make_tuple(items, attrs, units); }
};

// The sink of file_layout.hpp that fills a Group.
class Sink
{
  public:
    explicit Sink(Group& g) : g_(g) {}

    void attr(char const* name, std::string const& v) { g_.attrs[name] = v; }
    void attr(char const* name, double v) { g_.attrs[name] = v; }
    void attr(char const* name, int v) { g_.attrs[name] = v; }

    template <class T> void scalar(char const* name, T v, char const* unit)
    {
        g_.items[name] = v;
        g_.units[name] = unit;
    }
    template <class T> void array(char const* name, scjam::layout::Array<T> const& a, char const* unit)
    {
        std::vector<py::ssize_t> const shape(a.shape.begin(), a.shape.end());
        py::array_t<T> out(shape);
        std::copy(a.values.begin(), a.values.end(), out.mutable_data());
        g_.items[name] = out;
        g_.units[name] = unit;
    }
    void text(char const* name, std::string const& s) { g_.items[name] = s; }
    template <class Body> void group(char const* name, Body const& body)
    {
        Group sub;
        Sink s(sub);
        body(s);
        g_.items[name] = sub.triple();
    }

  private:
    Group& g_;
};

// The whole file of a jam (with its response, where the protocols ran).
inline Group packing_record(scjam::Outcome const& o, scjam::Settings const& s, std::string const& given,
                            std::string const& resolved, scjam::Provenance const& prov,
                            scjam::Response const* response)
{
    Group root;
    Sink sink(root);
    scjam::layout::packing(sink, o, s, given, resolved, prov, response);
    return root;
}

// /response of `sc_jam --from`: the group itself (items, attrs, units).
inline py::tuple response_record(scjam::Response const& r, scjam::ProtocolSettings const& p,
                                 scjam::layout::ResponseSource const& source)
{
    Group root;
    Sink sink(root);
    scjam::layout::response(sink, r, p, &source);
    return root.items["response"].cast<py::tuple>();
}

} // namespace scpack_py
