/**
# Threads by measurement: every thread, or this one alone

A parallel loop over a few thousand particles does a few microseconds of
work between two barriers. On an idle machine the second core pays for
them; with the other core busy each barrier waits for a time slice of the
scheduler, and the same loop takes many times as long as on one thread
(measured on the dam break at 2 threads, a busy loop on the other core: a
step on both threads 4-12 times the cost per particle of one alone, a PPE
solve on the team 10-25 times, the whole run 1.49 times the one-thread
time).
No rule fixed in advance is right on a shared machine, whose load changes
while a run goes on, so the suite measures: a ThreadChoice times the work it
decides for, in both modes, and runs the next piece of work in the cheaper.

It may choose freely because every parallel loop of the suite gives the
same bits at any thread count (rows written by one thread each; sums in
fixed blocks, pressure/team_linear_algebra.hpp; tests/scene/resume_test.cpp
compares whole runs at 1 and 2 threads). The choice moves the wall time of
a run, never a result; run.json reports how often each mode ran.

The cost of a piece of work is its wall time over a size the caller gives
(a step: per particle; a solve: per iteration and unknown). The mode in use
keeps the mean of its measurements, weight 1/2 to the newest; a probe of
the other mode replaces that mode's cost (its old one saw an old load), so
that one probe is enough to switch. The first two pieces take the caller's
first guess (the first, a warm-up of caches, allocations and the runtime's
threads, is not measured), the third the other mode, and from then on the
cheaper one, with the other tried again every `interval` pieces so that a
change of load is seen. The interval is 16 while those probes come close,
and again whenever the mode in use changes; a probe that loses by more than
half at least doubles it, to 16 times its loss (a probe that took 20 times
as long waits 320 pieces), at most 1024, so that probing costs a few per
cent of a run whatever the load. Costs measured with another number of
threads (omp_set_num_threads between pieces) are forgotten.

With one thread (OMP_NUM_THREADS=1) nothing is measured and all runs alone.
ISPH_THREAD_CHOICE=fixed in the environment turns the choice off: every
piece takes the caller's first guess (a step: all threads; a PPE solve: the
team from 16384 unknowns), as before the choice existed, for benchmarks
that measure the team itself.
*/
#pragma once

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>

namespace isph {

/// True when ISPH_THREAD_CHOICE=fixed: always the first guess (read once).
inline bool thread_choice_fixed() {
  static const bool fixed = [] {
    const char* v = std::getenv("ISPH_THREAD_CHOICE");
    return v != nullptr && std::strcmp(v, "fixed") == 0;
  }();
  return fixed;
}

class ThreadChoice {
 public:
  /// Whether the next piece of work runs on every thread (true) or on this
  /// one alone; `first_guess`: the mode of the first piece.
  [[nodiscard]] bool all_threads_next(bool first_guess) {
    probing_ = chose_ = false;
    const int threads = omp_get_max_threads();
    if (threads < 2) return false;
    if (thread_choice_fixed()) return first_guess;
    chose_ = true;
    if (threads != threads_) {  // costs measured with another team size say nothing of this one
      threads_ = threads;
      cost_[0] = cost_[1] = -1.0;
      interval_ = 16;
      since_probe_ = 0;
      warm_ = false;
      best_ = -1;
    }
    const int first = first_guess ? 1 : 0;
    if (!warm_ || cost_[first] < 0) return first_guess;
    if (cost_[1 - first] < 0) {  // the first measurement of the other mode: a probe
      probing_ = true;
      return !first_guess;
    }
    const int best = cost_[1] < cost_[0] ? 1 : 0;
    if (best != best_) {  // a new mode in use: its probes start again at the shortest interval
      best_ = best;
      interval_ = 16;
      since_probe_ = 0;
    }
    if (++since_probe_ >= interval_) {
      since_probe_ = 0;
      probing_ = true;
      return best == 0;
    }
    return best == 1;
  }

  /// What the piece just run cost: its wall time over its size (ignored
  /// unless all_threads_next chose, i.e. more than one thread, not fixed).
  /// The first piece is not measured: it pays for cold caches, first
  /// allocations and the runtime's threads starting, and would make the
  /// mode of the second look better than it is.
  void record(bool all_threads, double cost) {
    if (!chose_) return;
    ++pieces_;
    if (all_threads) ++pieces_on_all_;
    if (!warm_) {
      warm_ = true;
      return;
    }
    cost = std::max(cost, 1e-15);  // a zero would win every comparison
    double& mean = cost_[all_threads ? 1 : 0];
    if (probing_) {  // the other mode's last mean is as old as the load it saw: replaced
      mean = cost;
      const double loss = cost / cost_[all_threads ? 0 : 1];  // the probed mode's over the chosen one's
      interval_ = loss > 1.5 ? static_cast<int>(std::min(1024.0, std::max(2.0 * interval_, 16.0 * loss))) : 16;
    } else {
      mean = mean < 0 ? cost : 0.5 * (mean + cost);
    }
  }

  /// Pieces that chose (the unmeasured first one included), and of them
  /// those run on every thread.
  [[nodiscard]] long pieces() const { return pieces_; }
  [[nodiscard]] long pieces_on_all_threads() const { return pieces_on_all_; }

 private:
  double cost_[2] = {-1.0, -1.0};  // [alone, all threads]; < 0: not yet measured
  int threads_ = 0;                // the team size the costs were measured with
  int since_probe_ = 0, interval_ = 16, best_ = -1;
  bool probing_ = false, chose_ = false, warm_ = false;
  long pieces_ = 0, pieces_on_all_ = 0;
};

/// Wall seconds since t0.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace isph
