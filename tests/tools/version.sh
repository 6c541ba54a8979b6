#!/usr/bin/env bash
# One version number (CHANGELOG.md): include/scpack/version.hpp is the source; CMake's project
# version, CITATION.cff, python/pyproject.toml, CHANGELOG.md's newest entry, `sc_jam --version`,
# `sc_analyze --version`, scpack.__version__ (with the venv) and the scpack_version attribute
# of a file sc_jam writes all say the same.
#   version.sh SOURCE_DIR CMAKE_PROJECT_VERSION SC_JAM SC_ANALYZE WORK
set -u
src=$1 cmake_version=$2 sc_jam=$3 sc_analyze=$4 work=$5
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
v=$(sed -n 's/^#define SCPACK_VERSION_STRING "\([0-9.]*\)"$/\1/p' "$src/include/scpack/version.hpp")
[[ "$v" =~ ^[0-9]+\.[0-9]+\.[0-9]+$ ]] || fail "version.hpp: no X.Y.Z version ($v)"
echo "version $v"
[[ "$cmake_version" == "$v" ]] || fail "CMake project version $cmake_version"
grep -q "^version: $v\$" "$src/CITATION.cff" || fail "CITATION.cff: $(grep '^version' "$src/CITATION.cff")"
grep -q "^version = \"$v\"" "$src/python/pyproject.toml" || fail "pyproject.toml: $(grep '^version' "$src/python/pyproject.toml")"
[[ "$(grep -m1 '^## ' "$src/CHANGELOG.md")" == "## $v"* ]] || fail "CHANGELOG.md's newest entry: $(grep -m1 '^## ' "$src/CHANGELOG.md")"
[[ -s "$src/LICENSE" ]] && grep -q "BSD 3-Clause" "$src/LICENSE" || fail "LICENSE: not the BSD 3-Clause text"
out=$("$sc_jam" --version 2>&1); rc=$?
[[ $rc -eq 0 && "$out" == "sc_jam $v" ]] || fail "sc_jam --version: exit $rc, '$out'"
out=$("$sc_analyze" --version 2>&1); rc=$?
[[ $rc -eq 0 && "$out" == "sc_analyze $v" ]] || fail "sc_analyze --version: exit $rc, '$out'"
printf '{"scene":{"n":128,"alpha":2,"large_fraction":0,"phi":0.75}}' > cfg.json
"$sc_jam" cfg.json -o v.h5 -t 1 --quiet --max-steps 200 > /dev/null 2>&1
h5dump -a /provenance/scpack_version v.h5 2>/dev/null | grep -q "\"$v\"" || fail "v.h5: /provenance@scpack_version is not $v: $(h5dump -a /provenance/scpack_version v.h5 2>&1 | head -c 300)"
py="$src/.venv/bin/python"
if [[ -x "$py" ]] && "$py" -c 'import scpack' 2> /dev/null; then
  pv=$("$py" -c 'import scpack; print(scpack.__version__)')
  [[ "$pv" == "$v" ]] || fail "scpack.__version__ $pv"
else
  echo "skip: scpack.__version__ (no venv)"
fi
[[ $fails -eq 0 ]] && echo "all versions $v" || exit 1
