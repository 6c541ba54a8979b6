#pragma once
// The one version number of the library, the tools and the Python package (CMakeLists.txt reads
// this line; CHANGELOG.md, CITATION.cff and python/pyproject.toml repeat it, and
// tests/tools/version.sh checks that they agree).
#define SCPACK_VERSION_STRING "0.1.0"
namespace scpack
{
inline constexpr char const* version = SCPACK_VERSION_STRING;
}
