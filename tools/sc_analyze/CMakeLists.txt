# sc_analyze: packing files in (sc_jam's HDF5 layout), one JSON analysis out (README.md here).
# Needs HDF5 (C), nlohmann_json, CLI11 and Eigen (the fits), found as tools/sc_jam does.
include(${PROJECT_SOURCE_DIR}/cmake/scpack_tool_deps.cmake)
include(${PROJECT_SOURCE_DIR}/cmake/scpack_eigen.cmake)

# Everything but main(), one job per file: read and check a file (and its spectrum), recompute
# one packing (and bin its modes), fit across packings, average the density of states, find the
# inputs, write the JSON, print the summary.
add_library(sc_analyze_lib STATIC packing_file.cpp spectrum_file.cpp packing_stats.cpp spectrum_stats.cpp alpha_fits.cpp
  collapses.cpp density_of_states.cpp find_inputs.cpp report.cpp summary.cpp)
target_include_directories(sc_analyze_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(sc_analyze_lib PUBLIC scpack_core scpack_eigen nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES})
target_compile_features(sc_analyze_lib PUBLIC cxx_std_20)

add_executable(sc_analyze main.cpp)
target_link_libraries(sc_analyze PRIVATE sc_analyze_lib)
if(TARGET CLI11::CLI11)
  target_link_libraries(sc_analyze PRIVATE CLI11::CLI11)
else()
  target_include_directories(sc_analyze PRIVATE ${CLI11_INCLUDE_DIR})
endif()
install(TARGETS sc_analyze RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
