cmake_minimum_required(VERSION 3.24)
# The one version number: include/scpack/version.hpp (CHANGELOG.md)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/scpack/version.hpp scpack_version_line
     REGEX "^#define SCPACK_VERSION_STRING \"[0-9]+\\.[0-9]+\\.[0-9]+\"")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" scpack_version "${scpack_version_line}")
if(NOT scpack_version)
  message(FATAL_ERROR "include/scpack/version.hpp: no SCPACK_VERSION_STRING \"X.Y.Z\" line")
endif()
project(scpack VERSION ${scpack_version} LANGUAGES CXX)

# Tests and benchmarks are off for consumers; the README's commands switch them on.
option(SCPACK_ENABLE_TESTS "Build the Catch2 test suite" OFF)
option(SCPACK_ENABLE_TOOLS "Build sc_jam" ON)
option(SCPACK_ENABLE_BENCHMARKS "Build the benchmark drivers" OFF)
option(SCPACK_ENABLE_THRUST_OMP "Build the Thrust backend on Thrust's OpenMP device system" OFF)
option(SCPACK_ENABLE_CUDA "Build the Thrust backend on CUDA (needs nvcc)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(OpenMP REQUIRED COMPONENTS CXX)

# --- the header-only core and the OpenMP backend -------------------------------------------
include(GNUInstallDirs)
add_library(scpack_core INTERFACE)
add_library(scpack::core ALIAS scpack_core)
# cxx_std_20 sits on the host-compiler targets, not on the core: CMake 3.25 would turn it into
# a CUDA20 dialect requirement for nvcc, which it cannot express (the CUDA target passes -std).
target_include_directories(scpack_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/backends>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

add_library(scpack INTERFACE)
add_library(scpack::scpack ALIAS scpack)
target_link_libraries(scpack INTERFACE scpack_core OpenMP::OpenMP_CXX)
target_compile_features(scpack INTERFACE cxx_std_20)
set_target_properties(scpack_core PROPERTIES EXPORT_NAME core)
set_target_properties(scpack PROPERTIES EXPORT_NAME scpack)

# --- Thrust backend (CCCL from the CUDA toolkit) ----------------------------------------------
if(SCPACK_ENABLE_THRUST_OMP OR SCPACK_ENABLE_CUDA)
  include(cmake/scpack_thrust.cmake)
endif()

if(SCPACK_ENABLE_TOOLS)
  add_subdirectory(tools)
  add_subdirectory(python) # scpack._core, the Python bindings of sc_jam (when pybind11 is found)
endif()
if(SCPACK_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SCPACK_ENABLE_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# --- install: headers, sc_jam, and a CMake package for find_package(scpack) ----------------
install(DIRECTORY include/scpack DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY backends/scpack DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS scpack_core scpack EXPORT scpackTargets)
install(EXPORT scpackTargets NAMESPACE scpack:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scpack)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/scpackConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/scpackConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scpack)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/scpackConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/scpackConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/scpackConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scpack)
