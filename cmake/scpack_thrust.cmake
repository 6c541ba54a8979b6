# The Thrust backend uses the CCCL headers that ship with the CUDA toolkit, on both systems.
find_path(SCPACK_CCCL_INCLUDE thrust/version.h
  HINTS ${CCCL_DIR} ENV CCCL_DIR
  PATHS /usr/local/cuda/include/cccl /usr/local/cuda/targets/x86_64-linux/include/cccl
        /usr/local/cuda/include
  NO_DEFAULT_PATH)
if(NOT SCPACK_CCCL_INCLUDE)
  message(FATAL_ERROR "scpack: Thrust backend requested but CCCL (thrust/version.h) was not found; set CCCL_DIR")
endif()
message(STATUS "scpack: CCCL headers in ${SCPACK_CCCL_INCLUDE}")

if(SCPACK_ENABLE_THRUST_OMP)
  # Thrust's OpenMP device system, compiled by the host compiler: the GPU code path on a CPU.
  add_library(scpack_thrust_omp INTERFACE)
  add_library(scpack::thrust_omp ALIAS scpack_thrust_omp)
  target_link_libraries(scpack_thrust_omp INTERFACE scpack_core OpenMP::OpenMP_CXX)
  target_compile_features(scpack_thrust_omp INTERFACE cxx_std_20)
  target_include_directories(scpack_thrust_omp SYSTEM INTERFACE ${SCPACK_CCCL_INCLUDE})
  target_compile_definitions(scpack_thrust_omp INTERFACE
    THRUST_DEVICE_SYSTEM=THRUST_DEVICE_SYSTEM_OMP THRUST_HOST_SYSTEM=THRUST_HOST_SYSTEM_CPP)
endif()

if(SCPACK_ENABLE_CUDA)
  if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
    set(CMAKE_CUDA_ARCHITECTURES 90)
  endif()
  if(NOT CMAKE_CUDA_COMPILER AND EXISTS /usr/local/cuda/bin/nvcc)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
  enable_language(CUDA)
  # CMake 3.25 knows no C++20 dialect flag for nvcc (13 has it): name it, so that CUDA code is
  # C++20 like the host code (the backend concept, backends/scpack/backends/backend_concept.hpp,
  # is checked under nvcc too). Declaring 17 and passing -std=c++20 did not work: CMake's
  # -std=c++17 came last and won.
  if(NOT CMAKE_CUDA20_STANDARD_COMPILE_OPTION)
    set(CMAKE_CUDA20_STANDARD_COMPILE_OPTION "-std=c++20")
    set(CMAKE_CUDA20_EXTENSION_COMPILE_OPTION "-std=c++20")
  endif()
  set(CMAKE_CUDA_STANDARD 20)
  set(CMAKE_CUDA_STANDARD_REQUIRED ON)
  find_package(CUDAToolkit REQUIRED)
  add_library(scpack_thrust_cuda INTERFACE)
  add_library(scpack::thrust_cuda ALIAS scpack_thrust_cuda)
  target_link_libraries(scpack_thrust_cuda INTERFACE scpack_core CUDA::cudart)
  target_compile_options(scpack_thrust_cuda INTERFACE
    $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -Xcompiler=-fopenmp>)
  target_link_options(scpack_thrust_cuda INTERFACE -fopenmp)
endif()
