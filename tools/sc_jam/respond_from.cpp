// sc_jam's two helpers that are not the jam itself: reading a config file, and --from with
// protocols only (main.cpp).

#include "respond_from.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <limits>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <sstream>

#include "config.hpp"
#include "response_io.hpp"
#include "signals.hpp"
#include "summary.hpp"

namespace scjam
{

// A config file must be a regular file of at most kMaxConfigBytes, checked on the opened
// file before it is read: /dev/zero or /dev/urandom were read until std::bad_alloc aborted
// sc_jam, a FIFO until its writer closed it (opened without blocking, it is refused at once).
namespace
{

char const* file_kind(mode_t m)
{
    return S_ISDIR(m)    ? "a directory"
           : S_ISCHR(m)  ? "a character device"
           : S_ISBLK(m)  ? "a block device"
           : S_ISFIFO(m) ? "a FIFO"
           : S_ISSOCK(m) ? "a socket"
                         : "not a regular file";
}

} // namespace

std::string read_text(std::string const& path)
{
    int const fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
    {
        int const err = errno;
        throw ConfigError(path + ": cannot read the config file: " +
                          (err == ELOOP ? std::string("a loop of symbolic links") : std::strerror(err)));
    }
    struct Closer
    {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st{};
    if (::fstat(fd, &st) != 0)
        throw ConfigError(path + ": cannot read the config file: " + std::strerror(errno));
    if (!S_ISREG(st.st_mode))
        throw ConfigError(path + ": the config is " + file_kind(st.st_mode) + ", not a regular file");
    if (std::uintmax_t(st.st_size) > kMaxConfigBytes)
        throw ConfigError(path + ": the config file is " + std::to_string(st.st_size) + " bytes, more than the " +
                          std::to_string(kMaxConfigBytes) + " a config may have");
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    std::string text;
    char buf[65536];
    for (;;) // at most one byte past the bound: a file that grows while it is read is refused too
    {
        ssize_t const n = ::read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0)
            throw ConfigError(path + ": cannot read the config file: " + std::strerror(errno));
        if (n == 0)
            break;
        text.append(buf, std::size_t(n));
        if (text.size() > kMaxConfigBytes)
            throw ConfigError(path + ": the config file is more than the " + std::to_string(kMaxConfigBytes) +
                              " bytes a config may have");
    }
    return text;
}

long long parse_cli_integer(std::string const& field, std::string const& text)
{
    long long v = 0;
    auto const [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec == std::errc::result_out_of_range)
        throw ConfigError(field + " = " + text + ": out of range (at most " +
                          std::to_string(std::numeric_limits<long long>::max()) + ")");
    if (ec != std::errc() || end != text.data() + text.size() || text.empty())
        throw ConfigError(field + " = \"" + text + "\": must be an integer");
    return v;
}

// sc_jam --from: the protocols on a packing file, written as a copy of it with /response.
int respond_from(PackingFile const& in, std::string const& from, Settings const& s, BackendEntry const& be,
                 std::string const& command_line, bool quiet, bool json_summary)
{
    Response r;
    try
    {
        r = be.respond(s, in.packing);
    }
    catch (Interrupted const& e)
    {
        report_protocols_interrupted(e);
        return 128 + e.signal;
    }
    catch (std::exception const& e)
    {
        std::cerr << "sc_jam: --from " << from << ": " << e.what() << "\n";
        return 1;
    }
    try
    {
        HoldSignals hold;
        write_response_copy(from, s.output_path, r, s.protocol, command_line);
    }
    catch (std::exception const& e)
    {
        std::cerr << "sc_jam: cannot write " << s.output_path << ": " << e.what() << "\n";
        return 1;
    }
    note_late_signal("the protocols");
    bool const ok = unconverged_steps(r) == 0;
    if (json_summary || !quiet)
        print_response_summary(r, from, s.output_path, json_summary);
    return ok ? 0 : 3;
}

} // namespace scjam
