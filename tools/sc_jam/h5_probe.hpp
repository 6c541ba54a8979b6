#pragma once
// HDF5 1.10 trusts a file's metadata: in a damaged file a changed global-heap entry (where
// variable-length strings live) makes it copy past a buffer and crash, or loop for ever
// (both found by tests/tools/fuzz.cpp within seconds). No reader's check can come before
// HDF5's own parsing, so before a reader opens a file, probe() has a child process read every
// attribute and dataset in it the way the readers do (variable-length strings as strings,
// numbers in their native type). The reader goes on only if the child came through; a crash
// or a hang of the child is a one-line error naming the file. HDF5's bytes are the same in the
// child and in the reader, so what the child survived, the reader does too.

#include <hdf5.h>
#include <malloc.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "h5util.hpp"

namespace scjam::h5
{

// How long the child may take: probe_seconds plus a second per 20 MB of the file (an sc_jam
// file reads in well under a second per 100 MB, even from a cold disk); past it the file is
// refused. Damaged files were seen to keep HDF5 busy for minutes.
inline double probe_seconds = 20;

namespace detail
{

inline double probe_max_bytes = 0; // the child's bound on one read (max_dataset_bytes of the file)

// Everything in one attribute or dataset, read as the readers read it; errors are ignored
// (the reader reports them), only a crash or a hang counts.
inline void probe_read(hid_t type, hid_t space, auto const& read)
{
    hssize_t const n = H5Sget_simple_extent_npoints(space);
    if (n <= 0)
        return;
    if (H5Tget_class(type) == H5T_STRING && H5Tis_variable_str(type) > 0)
    {
        if (!(double(n) * double(sizeof(char*)) <= probe_max_bytes))
            return;
        Handle t = vlen_string_type();
        std::vector<char*> p(std::size_t(n), nullptr);
        if (read(hid_t(t), p.data()) >= 0)
            for (char* s : p)
                H5free_memory(s);
        return;
    }
    hid_t const mem = H5Tget_native_type(type, H5T_DIR_ASCEND);
    if (mem < 0)
        return;
    std::size_t const size = H5Tget_size(mem);
    // larger than the file can hold (h5util.hpp, oversized): the reader refuses it unread
    if (size > 0 && probe_max_bytes > 0 && double(n) * double(size) <= probe_max_bytes)
    {
        std::vector<unsigned char> buf(std::size_t(n) * size);
        read(mem, buf.data()); // (variable-length members of other types are left for the process' end)
    }
    H5Tclose(mem);
}

inline herr_t probe_attribute(hid_t loc, char const* name, H5A_info_t const*, void*)
{
    hid_t const a = H5Aopen(loc, name, H5P_DEFAULT);
    if (a < 0)
        return 0;
    hid_t const t = H5Aget_type(a), s = H5Aget_space(a);
    if (t >= 0 && s >= 0)
        probe_read(t, s, [&](hid_t mem, void* buf) { return H5Aread(a, mem, buf); });
    if (s >= 0)
        H5Sclose(s);
    if (t >= 0)
        H5Tclose(t);
    H5Aclose(a);
    return 0;
}

inline void probe_object(hid_t o)
{
    H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, probe_attribute, nullptr);
    if (H5Iget_type(o) != H5I_DATASET)
        return;
    hid_t const t = H5Dget_type(o), s = H5Dget_space(o);
    if (t >= 0 && s >= 0)
        probe_read(t, s, [&](hid_t mem, void* buf) { return H5Dread(o, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); });
    if (s >= 0)
        H5Sclose(s);
    if (t >= 0)
        H5Tclose(t);
}

// The child: open, visit every object reached by a hard link (soft and external links are
// not followed), read it all, close it.
[[noreturn]] inline void probe_child(std::string const& path)
{
    struct rlimit const no_core{0, 0};
    ::setrlimit(RLIMIT_CORE, &no_core); // a crash here is expected of a damaged file: no core dump
    quiet();
    hid_t const f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f >= 0)
    {
        hsize_t file_bytes = 0;
        H5Fget_filesize(f, &file_bytes);
        probe_max_bytes = max_dataset_bytes(double(file_bytes));
        probe_object(f);
        // the info type differs between HDF5 1.10 and 1.12 (H5L_info_t, H5L_info2_t): deduced
        H5L_iterate_t const visit = [](hid_t g, char const* name, auto const* info, void*) -> herr_t {
            if (info->type != H5L_TYPE_HARD)
                return 0;
            hid_t const o = H5Oopen(g, name, H5P_DEFAULT);
            if (o >= 0)
            {
                probe_object(o);
                H5Oclose(o);
            }
            return 0;
        };
        H5Lvisit(f, H5_INDEX_NAME, H5_ITER_NATIVE, visit, nullptr);
        H5Fclose(f); // closing frees HDF5's cached metadata: a damaged entry can fail here too
    }
    // a copy past a buffer that did not fault may have spoiled the heap: walking it
    // (consolidating the free chunks) makes glibc abort on a damaged chunk, a verdict
    ::malloc_trim(0);
    ::_exit(0); // no atexit handlers: HDF5's would close the damaged file again
}

} // namespace detail

// Throws Error("PATH: ...") if reading `path` crashes or hangs HDF5. Without fork (or if it
// fails) nothing is probed.
inline void probe(std::string const& path)
{
    std::fflush(nullptr);
    pid_t const pid = ::fork();
    if (pid < 0)
        return;
    if (pid == 0)
        detail::probe_child(path);
    std::error_code ec;
    auto const bytes = std::filesystem::file_size(path, ec);
    double const limit = probe_seconds + (ec ? 0.0 : double(bytes) / 20e6);
    auto const t0 = std::chrono::steady_clock::now();
    int st = 0;
    for (long wait_us = 50;; wait_us = std::min(wait_us * 2, 20000L))
    {
        pid_t const r = ::waitpid(pid, &st, WNOHANG);
        if (r == pid)
            break;
        if (r < 0)
            return; // not ours to wait for (SIGCHLD ignored): no verdict
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > limit)
        {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &st, 0);
            throw Error(path + ": HDF5 did not finish reading it in " + std::to_string(int(limit)) +
                        " s (a damaged file)");
        }
        struct timespec ts{0, wait_us * 1000};
        ::nanosleep(&ts, nullptr);
    }
    // the child ends with _exit(0) unless it died: by a signal, or by a sanitizer's handler
    // of one (which exits 1)
    if (WIFSIGNALED(st))
        throw Error(path + ": HDF5 crashed reading it (" + std::string(strsignal(WTERMSIG(st))) + "): a damaged file");
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
        throw Error(path + ": HDF5 crashed reading it (exit " + std::to_string(WEXITSTATUS(st)) + "): a damaged file");
}

} // namespace scjam::h5
