#pragma once
// One inline namespace per Thrust device system around the Thrust backend's types.
//
// sc_jam links the backend twice into one binary: once for CUDA (nvcc) and once for Thrust's
// OpenMP system (g++). Both spell the class scpack::backends::Thrust, so without this every
// inline member and every template instantiated on it (Minimizer<Thrust>, sc_jam's
// run_policy<..., Thrust>) got one mangled name in both object files, and the linker kept
// whichever copy it met first (an ODR violation no compiler reports): `--backend cuda` ran
// the OpenMP system's code on the CPU (found on an H200: the same numbers as thrust-omp, the
// moduli protocols minutes instead of seconds). The inline namespace names the system, so the
// two sets of symbols differ while the source still says scpack::backends::Thrust.
// tests/tools/thrust_odr.sh checks the two object files share no such symbol.

#include <thrust/detail/config.h>

#if THRUST_DEVICE_SYSTEM == THRUST_DEVICE_SYSTEM_CUDA
#define SCPACK_THRUST_SYSTEM_BEGIN \
    inline namespace thrust_cuda   \
    {
#else
#define SCPACK_THRUST_SYSTEM_BEGIN \
    inline namespace thrust_omp    \
    {
#endif
#define SCPACK_THRUST_SYSTEM_END }
