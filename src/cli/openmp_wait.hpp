/**
# Threads that do not wait on a busy core

GCC's OpenMP runtime makes a thread that reaches a barrier first spin, by
default for a long time, before it sleeps. On an idle machine that is the
fastest wait; on a shared one it is a disaster: when the other core is busy
with someone else's process, our second thread is not running, and the first
burns its time slice spinning for it at every barrier. Measured on this
machine kind (2 cores, the other busy with a compile): the gate of §6.1 at
two threads took 46.7 s against 0.79 s at one; with the spin cut to 10 000
(GOMP_SPINCOUNT) it took 0.66 s, and on an idle machine the short spin costs
nothing measurable (REPORT.md, Performance).

The runtime reads GOMP_SPINCOUNT once, when it is loaded, before main runs;
so a program that wants the short spin sets it and starts itself again.
`use_short_openmp_spin` does that unless the user chose a wait policy
(OMP_WAIT_POLICY or GOMP_SPINCOUNT set: theirs is kept) or the program was
already restarted. Call it first thing in main.
*/
#pragma once

#include <unistd.h>

#include <cstdlib>

namespace isph::cli {

inline constexpr const char* kShortSpin = "10000";

inline void use_short_openmp_spin(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr) return;
  if (::setenv("GOMP_SPINCOUNT", kShortSpin, 1) != 0) return;
  ::execv("/proc/self/exe", argv);  // returns only on failure: then go on with the default wait
}

}  // namespace isph::cli
