#include "signals.hpp"

#include <unistd.h>

#include <cstdlib>
#include <iostream>

namespace scjam
{

// libgomp spins 300,000 rounds (~3 ms) at every barrier before it sleeps. A run is thousands
// of tiny parallel regions per second, so runs that share cores (two runs, or one beside a
// compiler) take each other's cores for whole time slices: 30-100x slower. 1000 rounds
// (~10 us) still catch the next region of a step; measured, it keeps a lone run within 1.3x of
// the full spin and runs that share cores within 1.3x of never spinning, which costs a lone
// run 2.2-2.7x (docs/sc_jam.md, Threads). libgomp reads the setting once, as it loads, before main
// (setenv here is too late), so sc_jam runs itself again, once, unless the caller chose.
void bound_openmp_spinning(char** argv)
{
    if (std::getenv("GOMP_SPINCOUNT") || std::getenv("OMP_WAIT_POLICY"))
        return;
    ::setenv("GOMP_SPINCOUNT", "1000", 1);
    ::execv("/proc/self/exe", argv);
    // no /proc: go on with the runtime's default
}

// SIGINT and SIGTERM: the handler only records the signal; the run stops at its next safe
// point (settings.hpp, interrupt_signal). SA_RESTART: system calls it lands in go on.
namespace
{
extern "C" void on_interrupt(int sig)
{
    if (!interrupt_signal)
        interrupt_signal = sig;
}
} // namespace

void install_interrupt_handlers()
{
    for (int const sig : {SIGINT, SIGTERM})
    {
        struct sigaction old{};
        if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN)
            continue; // ignored by whoever started us (a script's background job ignores SIGINT)
        struct sigaction sa{};
        sa.sa_handler = on_interrupt;
        ::sigemptyset(&sa.sa_mask);
        ::sigaddset(&sa.sa_mask, SIGINT);
        ::sigaddset(&sa.sa_mask, SIGTERM);
        sa.sa_flags = SA_RESTART;
        ::sigaction(sig, &sa, nullptr);
    }
}

char const* signal_name(int sig) { return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal"; }

void note_late_signal(char const* what)
{
    if (int const sig = interrupt_signal)
        std::cerr << "sc_jam: " << signal_name(sig) << " arrived after " << what
                  << "; the finished result is written\n";
}

void report_protocols_interrupted(Interrupted const& e)
{
    std::cerr << "sc_jam: interrupted by " << signal_name(e.signal)
              << " during the protocols; nothing written (the protocols keep no checkpoint: run them again)\n";
}

} // namespace scjam
