include(${PROJECT_SOURCE_DIR}/cmake/scpack_tool_deps.cmake)

# git revision at configure time (provenance in every packing)
set(SCJAM_GIT_REVISION "unknown")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE SCJAM_GIT_REVISION
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT SCJAM_GIT_REVISION)
    set(SCJAM_GIT_REVISION "unknown")
  endif()
endif()

# Everything but main(): the config (JSON), the HDF5 files, the backend registry and one
# translation unit per backend (run_<name>.cpp/.cu, which see only settings.hpp, run.hpp and
# scpack). Add a backend: its run_<name> source here and SCJAM_HAVE_<NAME>=1 on backends.cpp.
add_library(sc_jam_front STATIC config.cpp config_keys.cpp config_checks.cpp output.cpp input.cpp response_io.cpp backends.cpp run_omp.cpp)
target_include_directories(sc_jam_front PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
include(${PROJECT_SOURCE_DIR}/cmake/scpack_eigen.cmake) # the modulus fits (response_io.cpp)
target_link_libraries(sc_jam_front PUBLIC scpack::scpack scpack_eigen ${HDF5_C_LIBRARIES} PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(sc_jam_front PRIVATE SCJAM_GIT_REVISION="${SCJAM_GIT_REVISION}")

# Thrust backends: one object library each, so the device-system defines stay in that file.
if(TARGET scpack_thrust_omp)
  add_library(sc_jam_thrust_omp OBJECT run_thrust_omp.cpp)
  target_include_directories(sc_jam_thrust_omp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(sc_jam_thrust_omp PRIVATE scpack_thrust_omp)
  target_sources(sc_jam_front PRIVATE $<TARGET_OBJECTS:sc_jam_thrust_omp>)
  set_property(SOURCE backends.cpp APPEND PROPERTY COMPILE_DEFINITIONS SCJAM_HAVE_THRUST_OMP=1)
endif()
if(TARGET scpack_thrust_cuda)
  add_library(sc_jam_cuda OBJECT run_cuda.cu)
  target_include_directories(sc_jam_cuda PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(sc_jam_cuda PRIVATE scpack_thrust_cuda)
  target_sources(sc_jam_front PRIVATE $<TARGET_OBJECTS:sc_jam_cuda>)
  target_link_libraries(sc_jam_front PUBLIC CUDA::cudart)
  set_property(SOURCE backends.cpp APPEND PROPERTY COMPILE_DEFINITIONS SCJAM_HAVE_CUDA=1)
endif()

add_executable(sc_jam main.cpp respond_from.cpp signals.cpp summary.cpp)
target_link_libraries(sc_jam PRIVATE sc_jam_front scpack::scpack nlohmann_json::nlohmann_json)
if(TARGET CLI11::CLI11)
  target_link_libraries(sc_jam PRIVATE CLI11::CLI11)
else()
  target_include_directories(sc_jam PRIVATE ${CLI11_INCLUDE_DIR})
endif()
install(TARGETS sc_jam RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
