#pragma once
// Portability macros shared by every header that may run on a device.
//
// SCPACK_HD marks functions callable from host and device code. Under nvcc it expands to
// `__host__ __device__`; under g++ (the OpenMP backend and Thrust's OpenMP device system)
// it is empty, so the very same physics source is compiled for both.

#if defined(__CUDACC__)
#define SCPACK_HD __host__ __device__
#else
#define SCPACK_HD
#endif

#define SCPACK_INLINE SCPACK_HD inline
