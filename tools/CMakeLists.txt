# Tools: sc_jam (JSON config in, HDF5 packing out) and sc_analyze (packing files in, the
# analysis across packings out).
add_subdirectory(sc_jam)
add_subdirectory(sc_analyze)
