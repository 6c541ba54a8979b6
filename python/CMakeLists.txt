# scpack._core: the Python bindings of sc_jam's run and protocols (python/src), built when
# pybind11 is found: its CMake package, or the pybind11 of the repository's .venv (what
# scripts/bootstrap.sh installs). Without it the rest of the build goes on and the pure-Python
# package works without the compiled core. The module lands in python/scpack/, beside the
# package's sources, where the venv's editable install imports it.
option(SCPACK_ENABLE_PYTHON "Build the Python module scpack._core when pybind11 is found" ON)
if(NOT SCPACK_ENABLE_PYTHON)
  return()
endif()

set(_venv_python ${PROJECT_SOURCE_DIR}/.venv/bin/python)
if(NOT pybind11_DIR AND EXISTS ${_venv_python})
  execute_process(COMMAND ${_venv_python} -m pybind11 --cmakedir OUTPUT_VARIABLE _pybind11_dir
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _rc)
  if(_rc EQUAL 0 AND _pybind11_dir)
    # FORCE: replaces the NOTFOUND of a configure that ran before the venv had pybind11
    set(pybind11_DIR ${_pybind11_dir} CACHE PATH "pybind11's CMake package (from .venv)" FORCE)
  endif()
endif()
# the interpreter the module is for: the venv's, unless the caller chose one
if(NOT Python_EXECUTABLE AND EXISTS ${_venv_python})
  set(Python_EXECUTABLE ${_venv_python})
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "scpack: pybind11 not found: the Python module scpack._core is not built "
                 "(scripts/bootstrap.sh installs pybind11 into .venv)")
  return()
endif()
if(NOT TARGET sc_jam_front)
  message(STATUS "scpack: sc_jam is not built (SCPACK_ENABLE_TOOLS=OFF): no scpack._core")
  return()
endif()
message(STATUS "scpack: building scpack._core for ${Python_EXECUTABLE} (pybind11 ${pybind11_VERSION})")

# the module links sc_jam's front end (a static library): it must be position independent
foreach(t sc_jam_front sc_jam_thrust_omp sc_jam_cuda)
  if(TARGET ${t})
    set_target_properties(${t} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
endforeach()

pybind11_add_module(scpack_python_core MODULE src/core_module.cpp)
set_target_properties(scpack_python_core PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/scpack)
target_link_libraries(scpack_python_core PRIVATE sc_jam_front scpack::scpack)

# cmake --install: the package, its Python sources and _core, into a site-packages folder of the
# prefix for the interpreter the module is built for (PREFIX/lib/pythonX.Y/site-packages by
# default): `PYTHONPATH=PREFIX/lib/pythonX.Y/site-packages python -m scpack ...` then imports it
# (numpy and h5py from that interpreter's own environment). The sc_jam_consumer test checks it.
include(GNUInstallDirs)
set(SCPACK_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where cmake --install puts the Python package scpack (relative to the prefix)")
set(SCPACK_PYTHON_INTERPRETER ${Python_EXECUTABLE} CACHE INTERNAL "the interpreter scpack._core is built for")
install(TARGETS scpack_python_core LIBRARY DESTINATION ${SCPACK_PYTHON_INSTALL_DIR}/scpack)
install(DIRECTORY scpack/ DESTINATION ${SCPACK_PYTHON_INSTALL_DIR}/scpack
  FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
