#pragma once
// The command line as a run records it (provenance): argv joined by spaces.

#include <string>

namespace scjam
{

inline std::string command_line_of(int argc, char** argv)
{
    std::string s;
    for (int i = 0; i < argc; ++i)
        s += (i ? " " : "") + std::string(argv[i]);
    return s;
}

} // namespace scjam
