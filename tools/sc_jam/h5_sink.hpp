#pragma once
// The HDF5 writer of file_layout.hpp: a sink that writes each group, dataset and attribute
// the layout names into an open file or group, with each dataset's `units` attribute.

#include <string>

#include "file_layout.hpp"
#include "h5util.hpp"

namespace scjam::h5
{

class Sink
{
  public:
    explicit Sink(hid_t loc) : loc_(loc) {}

    void attr(char const* name, std::string const& v) { attr_string(loc_, name, v); }
    void attr(char const* name, double v) { h5::attr<double>(loc_, name, v); }
    void attr(char const* name, int v) { h5::attr<int>(loc_, name, v); }

    template <class T> void scalar(char const* name, T v, char const* unit)
    {
        write_scalar<T>(loc_, name, v);
        attr_string_of(loc_, name, "units", unit);
    }
    template <class T> void array(char const* name, layout::Array<T> const& a, char const* unit)
    {
        std::vector<hsize_t> const dims(a.shape.begin(), a.shape.end());
        write<T>(loc_, name, a.values.data(), dims);
        attr_string_of(loc_, name, "units", unit);
    }
    void text(char const* name, std::string const& s) { write_string(loc_, name, s); }
    template <class Body> void group(char const* name, Body const& body)
    {
        Handle g = create_group(loc_, name);
        Sink sub(g);
        body(sub);
    }

  private:
    hid_t loc_;
};

} // namespace scjam::h5
