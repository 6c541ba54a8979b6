// Soak (issue 17): COUNT packings back to back in one process, each from a fresh random start
// (seed = packing index), the Minimizer and the backend (its stream, scratch and CUDA graphs)
// built and destroyed every time; every `respond_every`-th one also runs bulk and shear on a
// second Minimizer, as sc_jam --protocol does. After each packing, all of it destroyed: resident
// set (/proc/self/statm), peak resident set (getrusage), heap bytes in use (glibc's mallinfo2)
// and, on CUDA, device memory in use (cudaMemGetInfo: total - free).
//
//   bench_soak COUNT N alpha phi OUT.jsonl [key=value ...]
//     threads=0           OpenMP threads (0: OpenMP's default)
//     large_fraction=0.5  number fraction of the large rods (d 1.4), as sc_jam's scene
//     warmup=10           packings before the baseline: caches, arenas, lazily loaded kernels
//     respond_every=10    bulk and shear (2 strain steps each) on packings 0, k, 2k, ... (0: never)
//     rss_limit_kib=1024 heap_limit_kib=64 device_limit_mib=2   growth allowed after the warm-up
//
// One JSON line per packing into OUT.jsonl; one summary line on stdout: the memory after the
// warm-up (after packing warmup-1) against the end, growth in bytes and per packing, pass/fail.
// Exit 0 pass, 1 fail (a limit exceeded, or a jam that did not converge), 2 usage. A protocol
// step that did not converge is counted, not failed: the paper's blend can floor above the
// response tolerance on some packings (docs/sc_jam.md, "Moduli").
// Why these limits: with glibc's per-thread cache off (GLIBC_TUNABLES=glibc.malloc.tcache_count=0;
// it holds freed chunks, which mallinfo2 counts as in use) the heap in use is exact, so any byte
// it gains is a leak (the ctest soak allows 0); the resident set moves by whole pages; device
// memory is counted in the driver's 2 MiB pages: one page of slack (one packing's device state
// is a line's device_held_bytes - device_used_bytes).
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "scpack/protocol/quasistatic_response.hpp"
#include "scpack/scpack.hpp"

#include "bench_backend.hpp"

using bench::device_used_bytes;

using namespace scpack;

namespace
{
struct Memory
{
    long long rss_kib = 0, peak_kib = 0, heap_bytes = -1, device_bytes = -1;
};

Memory measure()
{
    Memory m;
    long long pages = 0, resident = 0;
    if (FILE* f = std::fopen("/proc/self/statm", "r"))
    {
        if (std::fscanf(f, "%lld %lld", &pages, &resident) != 2)
            resident = 0;
        std::fclose(f);
    }
    m.rss_kib = resident * (sysconf(_SC_PAGESIZE) / 1024);
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    m.peak_kib = ru.ru_maxrss; // KiB on Linux
#if defined(__GLIBC__) && (__GLIBC__ > 2 || __GLIBC_MINOR__ >= 33)
    struct mallinfo2 const mi = mallinfo2(); // all arenas: chunks in use + mmapped blocks
    m.heap_bytes = static_cast<long long>(mi.uordblks + mi.hblkhd);
#endif
    m.device_bytes = device_used_bytes();
    return m;
}

std::string num_or_null(long long v) { return v < 0 ? "null" : std::to_string(v); }

struct Record
{
    long long steps = 0, response_steps = 0, device_held = -1;
    minimize::Status status = minimize::Status::not_converged;
    char const* response = "null"; // JSON: "converged", "not_converged" or null (none run)
    double seconds = 0, z = 0, z_exact = 0;
};

// One packing: everything it allocates lives in this function's scope.
Record one_packing(init::RandomPackingSpec const& spec, int threads, bool respond)
{
    using M = minimize::Minimizer<Backend, double>;
    auto const t0 = std::chrono::steady_clock::now();
    Record rec;
    M::Params const prm;
    M m(Backend(threads), init::random_packing<double>(spec), prm);
    auto const r = m.minimize();
    rec.device_held = device_used_bytes(); // with the jam's Minimizer alive
    rec.steps = r.steps;
    rec.status = r.status;
    if (r.status != minimize::Status::diverged) // what sc_jam reads after a jam
    {
        geometry::NearParallelRule const exact = geometry::NearParallelRule::exact;
        auto const packing = m.packing();
        rec.z = observables::compute_observables(packing, m.contacts(), double(prm.contact.k_n)).z;
        rec.z_exact = observables::compute_observables(packing, m.contacts(&exact), double(prm.contact.k_n)).z;
    }
    if (respond && r.status == minimize::Status::converged) // as sc_jam's respond_policy
    {
        Packing<double> p = m.packing();
        p.vel.clear();
        p.angmom.clear();
        M mr(Backend(threads), p, protocol::response_minimize_params(prm, 1e-6));
        protocol::ResponseParams rp;
        rp.steps = 2;
        rp.max_steps_per_step = 20000;
        protocol::QuasistaticResponse<M> q(mr, rp);
        bool converged = true;
        for (auto kind : {box::Deformation::bulk, box::Deformation::shear})
        {
            auto const s = q.run(kind);
            rec.response_steps += s.fire_steps;
            for (auto const& st : s.steps)
                converged = converged && st.status == minimize::Status::converged;
        }
        rec.response = converged ? "\"converged\"" : "\"not_converged\"";
    }
    rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return rec;
}

void write_line(FILE* out, int k, Record const& r, Memory const& mem)
{
    std::fprintf(out,
                 "{\"index\":%d,\"steps\":%lld,\"status\":\"%s\",\"response\":%s,\"response_steps\":%lld,\"z\":%.6f,"
                 "\"z_exact\":%.6f,\"seconds\":%.4f,\"rss_kib\":%lld,\"peak_rss_kib\":%lld,\"heap_bytes\":%s,"
                 "\"device_used_bytes\":%s,\"device_held_bytes\":%s}\n",
                 k, r.steps, minimize::to_string(r.status), r.response, r.response_steps, r.z, r.z_exact, r.seconds,
                 mem.rss_kib, mem.peak_kib, num_or_null(mem.heap_bytes).c_str(), num_or_null(mem.device_bytes).c_str(),
                 num_or_null(r.device_held).c_str());
    std::fflush(out);
}
} // namespace

int main(int argc, char** argv)
{
    std::map<std::string, double> o = {{"threads", 0},         {"large_fraction", 0.5}, {"warmup", 10},
                                       {"respond_every", 10},  {"rss_limit_kib", 1024}, {"heap_limit_kib", 64},
                                       {"device_limit_mib", 2}};
    for (int a = 6; a < argc; ++a)
    {
        std::string const kv = argv[a];
        auto const eq = kv.find('=');
        if (eq == std::string::npos || !o.count(kv.substr(0, eq)))
        {
            std::fprintf(stderr, "bench_soak: unknown option '%s'\n", argv[a]);
            return 2;
        }
        o[kv.substr(0, eq)] = std::atof(kv.c_str() + eq + 1);
    }
    int const count = argc >= 6 ? std::atoi(argv[1]) : 0, warmup = int(o["warmup"]);
    int const every = int(o["respond_every"]), threads = int(o["threads"]);
    FILE* out = argc >= 6 ? std::fopen(argv[5], "w") : nullptr;
    if (count <= warmup || warmup < 1 || !out)
    {
        std::fprintf(stderr, "usage: bench_soak COUNT N alpha phi OUT.jsonl [key=value ...] (COUNT > warmup >= 1, "
                             "OUT.jsonl writable; keys: see benchmarks/bench_soak.cpp)\n");
        return 2;
    }
    init::RandomPackingSpec spec;
    spec.n = std::atoi(argv[2]);
    spec.alpha = std::atof(argv[3]);
    spec.phi = std::atof(argv[4]);
    spec.large_fraction = o["large_fraction"];
    auto const t0 = std::chrono::steady_clock::now();
    Memory base, end;
    int unjammed = 0, unresponded = 0;
    std::string device;
    try
    {
        device = Backend(threads).device();
        for (int k = 0; k < count; ++k)
        {
            spec.seed = std::uint64_t(k);
            Record const r = one_packing(spec, threads, every > 0 && k % every == 0);
            Memory const mem = measure();
            unjammed += r.status != minimize::Status::converged;
            unresponded += r.response[1] == 'n';
            write_line(out, k, r, mem);
            if (k == warmup - 1)
                base = mem;
            end = mem;
        }
    }
    catch (std::exception const& e)
    {
        std::fprintf(stderr, "bench_soak: %s\n", e.what());
        return 1;
    }
    std::fclose(out);
    struct Growth
    {
        char const* name;
        long long base, end, limit; // bytes; base < 0: not measured
    } const growth[] = {{"rss", base.rss_kib * 1024, end.rss_kib * 1024, (long long)(o["rss_limit_kib"] * 1024)},
                        {"heap", base.heap_bytes, end.heap_bytes, (long long)(o["heap_limit_kib"] * 1024)},
                        {"device", base.device_bytes, end.device_bytes, (long long)(o["device_limit_mib"] * 1048576)}};
    bool pass = unjammed == 0;
    std::string why = unjammed ? std::to_string(unjammed) + " jams did not converge" : "";
    std::printf("{\"summary\":\"soak\",\"backend\":\"%s\",\"device\":\"%s\",\"count\":%d,\"n\":%d,\"alpha\":%g,"
                "\"phi\":%g,\"warmup\":%d,\"respond_every\":%d,\"jams_not_converged\":%d,"
                "\"responses_not_converged\":%d,\"seconds\":%.2f,\"glibc_tunables\":\"%s\",\"peak_rss_kib\":[%lld,%lld]",
                Backend::name().c_str(), device.c_str(), count, spec.n, spec.alpha, spec.phi, warmup, every, unjammed,
                unresponded, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                std::getenv("GLIBC_TUNABLES") ? std::getenv("GLIBC_TUNABLES") : "", base.peak_kib, end.peak_kib);
    for (auto const& g : growth)
    {
        if (g.base < 0)
        {
            std::printf(",\"%s\":null", g.name);
            continue;
        }
        long long const grown = g.end - g.base;
        std::printf(",\"%s\":{\"after_warmup\":%lld,\"end\":%lld,\"growth_bytes\":%lld,\"per_packing\":%.1f,"
                    "\"limit_bytes\":%lld}",
                    g.name, g.base, g.end, grown, double(grown) / (count - warmup), g.limit);
        if (grown > g.limit)
        {
            pass = false;
            why += (why.empty() ? "" : "; ") + std::string(g.name) + " grew " + std::to_string(grown) + " bytes > " +
                   std::to_string(g.limit);
        }
    }
    std::printf(",\"pass\":%s,\"why\":\"%s\"}\n", pass ? "true" : "false", why.c_str());
    return pass ? 0 : 1;
}
