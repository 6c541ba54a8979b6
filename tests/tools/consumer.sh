#!/usr/bin/env bash
# Install scpack into a prefix inside the build tree, then build and run a tiny consumer
# project against it with find_package(scpack) + scpack::scpack. With PYTHON (the interpreter
# scpack._core was built for), the installed Python package too: it imports from the prefix,
# with its compiled core, and jams.
#   consumer.sh BUILD SRC WORK [PYTHON SITE_PACKAGES_DIR]
set -eu
build=$1 src=$2 work=$3 py=${4:-} site=${5:-}
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -x "$work/prefix/bin/sc_jam"
"$work/prefix/bin/sc_jam" --help > /dev/null
test -f "$work/prefix/include/scpack/scpack.hpp"
test -f "$work/prefix/include/scpack/backends/openmp.hpp"
cmake -S "$src" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
cmake --build "$work/build" > "$work/build.log"
"$work/build/consumer"
if [ -n "$py" ]; then
  pkg="$work/prefix/$site"
  ls "$pkg"/scpack/_core*.so > /dev/null
  (cd "$work" && PYTHONPATH="$pkg" "$py" -c "
import os, sys, scpack
want = os.path.realpath('$pkg')
assert os.path.realpath(scpack.__file__).startswith(want), f'scpack imported from {scpack.__file__}, not {want}'
assert scpack.have_core(), 'the installed scpack has no _core'
p = scpack.jam({'scene': {'n': 128, 'alpha': 2, 'large_fraction': 0, 'phi': 0.75}}, threads=1)
assert p.status == 'converged' and p.n == 128, p
print('installed Python package:', scpack.__file__, p)
")
fi
