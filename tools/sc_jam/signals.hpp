#pragma once
// sc_jam's signals and OpenMP start-up: SIGINT and SIGTERM recorded for the run's safe points
// (settings.hpp, interrupt_signal), held while a file is written, and reported.

#include <pthread.h>
#include <signal.h>

#include "settings.hpp"

namespace scjam
{

// Run sc_jam again with GOMP_SPINCOUNT=1000 unless the caller set the spin policy (why: signals.cpp).
void bound_openmp_spinning(char** argv);

// SIGINT and SIGTERM set interrupt_signal (unless they were ignored when sc_jam started).
void install_interrupt_handlers();

// SIGINT and SIGTERM held in this thread while a file is written (a checkpoint, the output):
// no signal lands in the middle of a write; one that arrives waits (or is taken by another
// thread, whose handler only records it) and counts at the next safe point.
class HoldSignals
{
  public:
    HoldSignals()
    {
        sigset_t set;
        ::sigemptyset(&set);
        ::sigaddset(&set, SIGINT);
        ::sigaddset(&set, SIGTERM);
        ::pthread_sigmask(SIG_BLOCK, &set, &old_);
    }
    ~HoldSignals() { ::pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
    HoldSignals(HoldSignals const&) = delete;
    HoldSignals& operator=(HoldSignals const&) = delete;

  private:
    sigset_t old_;
};

char const* signal_name(int sig);

// The line for a signal that came after the last safe point: the file is written anyway.
void note_late_signal(char const* what);

// The line for a signal during the protocols (nothing is written).
void report_protocols_interrupted(Interrupted const& e);

} // namespace scjam
