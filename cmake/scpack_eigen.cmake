# Eigen (host-side fits: analysis/). An imported target scpack_eigen from Eigen's own CMake
# package where it has one, else from its headers (some installs ship only /usr/include/eigen3).
if(NOT TARGET scpack_eigen)
  find_package(Eigen3 3.3 QUIET NO_MODULE)
  add_library(scpack_eigen INTERFACE)
  if(TARGET Eigen3::Eigen)
    target_link_libraries(scpack_eigen INTERFACE Eigen3::Eigen)
  else()
    find_path(SCPACK_EIGEN_INCLUDE_DIR Eigen/Dense PATH_SUFFIXES eigen3 REQUIRED)
    target_include_directories(scpack_eigen SYSTEM INTERFACE ${SCPACK_EIGEN_INCLUDE_DIR})
  endif()
endif()
