#pragma once
// The command line's PATHs as a list of files: a file is taken as it is (whatever its name);
// a folder is searched recursively for *.h5. The list is sorted and has no duplicates, so the
// output does not depend on the order the file system lists entries in.

#include <string>
#include <vector>

namespace scanalyze
{

struct Inputs
{
    std::vector<std::string> files;
    std::vector<std::string> problems; // one line each: a PATH that does not exist, an empty folder
};

Inputs find_inputs(std::vector<std::string> const& paths);

} // namespace scanalyze
