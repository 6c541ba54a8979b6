#pragma once
#define SCPACK_VERSION_STRING "0.1.0"
namespace scpack
{
inline constexpr char const* version = SCPACK_VERSION_STRING;
}
