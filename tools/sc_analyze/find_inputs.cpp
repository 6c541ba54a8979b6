#include "find_inputs.hpp"

#include <algorithm>
#include <filesystem>

#include "../sc_jam/atomic_file.hpp"

namespace scanalyze
{

Inputs find_inputs(std::vector<std::string> const& paths)
{
    namespace fs = std::filesystem;
    Inputs in;
    for (auto const& p : paths)
    {
        std::error_code ec;
        if (fs::is_directory(p, ec))
        {
            std::size_t const before = in.files.size();
            fs::recursive_directory_iterator it(p, fs::directory_options::skip_permission_denied, ec), end;
            for (; !ec && it != end; it.increment(ec))
                if (it->path().extension() == ".h5" && it->is_regular_file(ec))
                    in.files.push_back(it->path().lexically_normal().string());
            if (ec)
                in.problems.push_back(p + ": cannot list the folder (" + ec.message() + ")");
            else if (in.files.size() == before)
                in.problems.push_back(p + ": folder has no *.h5 file");
        }
        else if (fs::exists(p, ec))
            in.files.push_back(fs::path(p).lexically_normal().string());
        else if (std::string const why = scjam::not_regular_file(p); why == "no such file")
            in.problems.push_back(p + ": no such file or folder");
        else
            in.problems.push_back(p + ": " + why); // a loop of symbolic links
    }
    std::sort(in.files.begin(), in.files.end());
    in.files.erase(std::unique(in.files.begin(), in.files.end()), in.files.end());
    return in;
}

} // namespace scanalyze
