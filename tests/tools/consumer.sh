#!/usr/bin/env bash
# Install scpack into a prefix inside the build tree, then build and run a tiny consumer
# project against it with find_package(scpack) + scpack::scpack.
set -eu
build=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -x "$work/prefix/bin/sc_jam"
"$work/prefix/bin/sc_jam" --help > /dev/null
test -f "$work/prefix/include/scpack/scpack.hpp"
test -f "$work/prefix/include/scpack/backends/openmp.hpp"
cmake -S "$src" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
cmake --build "$work/build" > "$work/build.log"
"$work/build/consumer"
