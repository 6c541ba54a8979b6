# Tools: sc_jam (JSON config in, HDF5 packing out).
add_subdirectory(sc_jam)
