#!/usr/bin/env bash
# sc_jam links the Thrust backend for CUDA and for Thrust's OpenMP system into one binary. The
# two object files must not define a common symbol that names the backend (or a template
# instantiated on it): the linker would keep one copy for both, and --backend cuda would run
# the OpenMP system's code (backends/scpack/backends/thrust/system_namespace.hpp).
#   thrust_odr.sh OMP_OBJECT... -- CUDA_OBJECT...
set -uo pipefail
omp=() cuda=() side=omp
for a in "$@"; do
  if [ "$a" = -- ]; then side=cuda; elif [ $side = omp ]; then omp+=("$a"); else cuda+=("$a"); fi
done
[ ${#omp[@]} -gt 0 ] && [ ${#cuda[@]} -gt 0 ] || { echo "usage: thrust_odr.sh OMP_OBJECT... -- CUDA_OBJECT..."; exit 2; }
defined() { nm --defined-only "$@" | awk 'NF == 3 { print $3 }' | sort -u; }
both=$(comm -12 <(defined "${omp[@]}") <(defined "${cuda[@]}") | c++filt)
n_all=$(printf '%s\n' "$both" | grep -c . || true)
bad=$(printf '%s\n' "$both" | grep -E 'backends::(thrust_[a-z]+::)?Thrust|OmpThreadScope' || true)
echo "symbols defined in both: $n_all; naming the Thrust backend: $(printf '%s\n' "$bad" | grep -c . || true)"
if [ -n "$bad" ]; then
  printf '%s\n' "$bad" | head -10 | cut -c1-200
  exit 1
fi
# a sanity check that nm read symbols at all: both define the backend's run functions
defined "${omp[@]}" | c++filt | grep 'thrust_omp::Thrust' > /dev/null || { echo "no thrust_omp::Thrust symbol in ${omp[*]}"; exit 1; }
defined "${cuda[@]}" | c++filt | grep 'thrust_cuda::Thrust' > /dev/null || { echo "no thrust_cuda::Thrust symbol in ${cuda[*]}"; exit 1; }
