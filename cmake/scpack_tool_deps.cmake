# What the tools (sc_jam, sc_analyze) need beyond the core: HDF5 (C), nlohmann_json, CLI11
# (its CMake package where it has one, else its header). One place for both tools.
enable_language(C) # FindHDF5 probes with a C compile
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 QUIET CONFIG)
if(NOT CLI11_FOUND)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
endif()
