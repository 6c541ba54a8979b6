#pragma once
// Writing a file so that its name never holds a partial file: the bytes go to a temporary file
// beside it (the same directory, so the same filesystem and an atomic rename), are synced to
// the disk, and only then renamed over the name. On any failure (disk full, a file-size limit,
// a read-only or vanished directory) the temporary file is removed, whatever was under the name
// before is untouched, and the error says why in the system's words. Used by sc_jam for its
// packings and checkpoints (their HDF5 image is built in memory first, h5util.hpp) and by
// sc_analyze; nothing here knows about HDF5.
//
// Only a new name or a regular file is ever replaced: rename() would as readily put a regular
// file in place of a device (/dev/null, for root), a FIFO, a socket or a symbolic link, so
// those are refused (unfit_target) before anything is written, and again just before the
// rename.

#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace scjam
{

struct WriteError : std::runtime_error
{
    using std::runtime_error::runtime_error;
};

// A file's identity on its filesystem: what "the same file" means whatever the names (a
// relative and an absolute path, a hard link). {0, 0}: no file.
struct FileId
{
    dev_t dev = 0;
    ino_t ino = 0;
    bool exists() const { return dev != 0 || ino != 0; }
    bool operator==(FileId const&) const = default;
};

// The identity of the file `path` names (following symbolic links); {0, 0} when there is none.
inline FileId file_id(std::string const& path)
{
    struct stat st{};
    if (::stat(path.c_str(), &st) != 0)
        return {};
    return {st.st_dev, st.st_ino};
}

// Why `path` is not a regular file to read, or "" when it is (following symbolic links): "no
// such file", "a loop of symbolic links", "is a FIFO, not a regular file", ... A reader that
// opened a FIFO would wait for a writer for ever.
inline std::string not_regular_file(std::string const& path)
{
    struct stat st{};
    if (::stat(path.c_str(), &st) != 0)
        return errno == ENOENT || errno == ENOTDIR ? "no such file"
               : errno == ELOOP                    ? "a loop of symbolic links, no file"
                                                   : std::strerror(errno);
    if (S_ISREG(st.st_mode))
        return "";
    char const* what = S_ISDIR(st.st_mode)    ? "a directory"
                       : S_ISCHR(st.st_mode)  ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISFIFO(st.st_mode) ? "a FIFO"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "something else";
    return std::string("is ") + what + ", not a regular file";
}

// The temporary file an atomic write fills before renaming it to `path`: hidden, beside it,
// and named by the process.
inline std::filesystem::path temp_path_beside(std::string const& path)
{
    std::filesystem::path const target(path);
    std::filesystem::path dir = target.parent_path();
    if (dir.empty())
        dir = ".";
    return dir / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()));
}

// Why `path` cannot be replaced by an atomic write, or "" when it can: it must name nothing
// yet, or a regular file. Errors other than "no such file" are left to the write itself.
inline std::string unfit_target(std::string const& path)
{
    if (path.find('\0') != std::string::npos)
        return "the path contains a NUL character";
    if (path.empty())
        return "the path is empty";
    // a name too long for the directory fails only at the write, after the whole run: the
    // name, and the temporary name beside it (".NAME.tmp.PID"), within NAME_MAX
    std::filesystem::path const target(path), tmp = temp_path_beside(path);
    long name_max = ::pathconf(tmp.parent_path().c_str(), _PC_NAME_MAX);
    if (name_max <= 0)
        name_max = NAME_MAX;
    std::size_t const name_len = target.filename().string().size(), tmp_len = tmp.filename().string().size();
    if (name_len > std::size_t(name_max) || tmp_len > std::size_t(name_max))
        return "its file name is " + std::to_string(name_len) + " bytes long, its temporary name " +
               std::to_string(tmp_len) + ": more than the " + std::to_string(name_max) +
               " a name may have here (NAME_MAX); use a name of at most " +
               std::to_string(std::size_t(name_max) - (tmp_len - name_len)) + " bytes";
    struct stat st{};
    if (::lstat(path.c_str(), &st) != 0)
        return "";
    char const* what = S_ISREG(st.st_mode)    ? nullptr
                       : S_ISDIR(st.st_mode)  ? "a directory"
                       : S_ISLNK(st.st_mode)  ? "a symbolic link"
                       : S_ISCHR(st.st_mode)  ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISFIFO(st.st_mode) ? "a FIFO"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    if (!what)
        return "";
    return std::string("is ") + what + ": only a new file or a regular file is ever replaced";
}

// Temporary files of earlier writes of `path` (".NAME.tmp.PID") whose process is no longer
// alive (a SIGKILL during a write leaves one, up to the file's size): removed, so a name
// written again and again does not collect them. A live process's, this one's, and anything
// that is not a regular file are left alone. Best effort: errors are ignored.
inline void remove_stale_temps(std::string const& path)
{
    std::filesystem::path const tmp = temp_path_beside(path);
    std::string const name = tmp.filename().string();
    std::string const prefix = name.substr(0, name.rfind('.') + 1); // ".NAME.tmp."
    std::error_code ec;
    for (auto it = std::filesystem::directory_iterator(tmp.parent_path(), ec);
         !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
    {
        std::string const other = it->path().filename().string();
        if (other.size() <= prefix.size() || other.compare(0, prefix.size(), prefix) != 0 ||
            other.size() - prefix.size() > 9)
            continue;
        std::string const digits = other.substr(prefix.size());
        if (digits.find_first_not_of("0123456789") != std::string::npos)
            continue;
        pid_t const pid = pid_t(std::stol(digits));
        struct stat st{};
        if (pid <= 0 || pid == ::getpid() || ::lstat(it->path().c_str(), &st) != 0 || !S_ISREG(st.st_mode))
            continue;
        if (::kill(pid, 0) != 0 && errno == ESRCH)
            ::unlink(it->path().c_str());
    }
}

// Write `size` bytes to `path` atomically; returns the identity of the file written. Throws
// WriteError: "why (what was done)"; the caller names the path.
inline FileId write_file_atomic(std::string const& path, void const* data, std::size_t size)
{
    if (std::string const why = unfit_target(path); !why.empty())
        throw WriteError(why + " (nothing written)");
    remove_stale_temps(path);
    std::string const tmp = temp_path_beside(path).string();
    int const fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0)
        throw WriteError(std::string(std::strerror(errno)) + " (creating the temporary file " + tmp + ")");
    auto fail = [&](char const* doing, int err, bool close_fd) {
        if (close_fd)
            ::close(fd);
        ::unlink(tmp.c_str());
        throw WriteError(std::string(std::strerror(err)) + " (" + doing + " the temporary file " + tmp +
                         ", removed; " + path + " is as it was)");
    };
    auto const* p = static_cast<unsigned char const*>(data);
    std::size_t left = size;
    while (left > 0)
    {
        ssize_t const n = ::write(fd, p, left);
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0)
            fail("writing", errno, true);
        if (n == 0)
            fail("writing", EIO, true);
        p += n;
        left -= std::size_t(n);
    }
    if (::fsync(fd) != 0)
        fail("syncing", errno, true);
    struct stat st{};
    if (::fstat(fd, &st) != 0)
        fail("inspecting", errno, true);
    if (::close(fd) != 0)
        fail("closing", errno, false);
    // again: the name may have become a device or a link while the bytes were written
    if (std::string const why = unfit_target(path); !why.empty())
    {
        ::unlink(tmp.c_str());
        throw WriteError(why + " (the temporary file " + tmp + " removed; nothing written)");
    }
    if (::rename(tmp.c_str(), path.c_str()) != 0)
        fail("renaming", errno, false);
    // the rename itself reaches the disk with the directory (best effort: not every
    // filesystem lets a directory be synced)
    std::filesystem::path dir = std::filesystem::path(path).parent_path();
    if (dir.empty())
        dir = ".";
    int const dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0)
    {
        ::fsync(dfd);
        ::close(dfd);
    }
    return {st.st_dev, st.st_ino};
}

inline FileId write_file_atomic(std::string const& path, std::string const& bytes)
{
    return write_file_atomic(path, bytes.data(), bytes.size());
}

} // namespace scjam
