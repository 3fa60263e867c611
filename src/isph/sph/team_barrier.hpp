/**
# A barrier that makes no system call when no thread sleeps

A PPE solve on two threads passes some 400 barriers a step (a GMRES
iteration with its multigrid cycle has about 30, ppe_krylov.hpp). GCC's
OpenMP runtime ends every barrier with a futex wake by the last thread to
arrive, whether or not a thread sleeps on it, and on this machine kind (a
virtual machine whose kernel isolates page tables, PTI) a system call costs
about a microsecond: measured, an OpenMP barrier of two threads 1.5-1.8 us,
one system call each (perf stat, syscalls:sys_enter_futex), against
0.33-0.49 us for the barrier below, which made none. A multigrid cycle of
the benchmark's lattice PPE (ppe_solver_benchmark.cpp, 5.6e3 unknowns, 4
levels, 22 barriers) took 158 us on two threads with OpenMP's barriers and
126-132 us with this one (200-236 us alone); the dam break's PPE solve on
two threads 0.87 of its time, the whole run on two threads 0.83-0.95
(ab_timing.py, alternating runs, the same bits).

The barrier is the textbook centralised one: a count of arrivals and a
generation number. The last thread to arrive resets the count and advances
the generation; the others spin on the generation, with a pause, for
`spin_rounds()` rounds (those of the short OpenMP spin the command line
sets, cli/openmp_wait.hpp, so that a thread whose partner has lost its core
does not burn its own time slice), then sleep on it (std::atomic::wait). They
count themselves as sleepers first, and the last thread wakes them only if
there are any: the only system calls left are those of a thread that
really sleeps. Sequentially consistent operations on the sleepers' count
and the generation make sure that a sleeper either sees the new generation
or is seen and woken.

Memory: every write before the barrier, by any thread of the team, is
visible after it to every thread (the arrivals are read-modify-writes on
one counter, a release sequence that the last thread acquires; its store
of the generation is released to the waiters' acquiring loads), which is
what the OpenMP barrier it replaces guarantees the team's kernels.

A barrier belongs to one team: the code that opens a parallel region makes
one and has each thread of the team name it (`UseTeamBarrier`); the kernels
find it by `team_barrier()`. Without one named (a region opened elsewhere,
a test's own), they fall back to the OpenMP barrier, which is correct, only
slower. Two teams at once (the sweep's jobs, each in its own std::thread)
have two barriers.
*/
#pragma once

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace isph {

class SpinBarrier {
 public:
  /// Rounds of spinning before a waiting thread sleeps: those of the short
  /// OpenMP spin the command line sets (cli::kShortSpin, 10 000; a pause is
  /// about 19 ns here, so some 190 us), or the user's GOMP_SPINCOUNT, or
  /// none with OMP_WAIT_POLICY=passive, as libgomp would read them.
  static constexpr int kSpins = 10000;
  static int spin_rounds() {
    static const int rounds = [] {
      if (const char* c = std::getenv("GOMP_SPINCOUNT")) {
        if (std::strncmp(c, "infinit", 7) == 0) return 1000000000;  // "infinite", "infinity"
        char* end = nullptr;
        const long v = std::strtol(c, &end, 10);
        if (end != c && v >= 0) return static_cast<int>(std::min(v, 1000000000L));
      }
      if (const char* p = std::getenv("OMP_WAIT_POLICY")) {
        if (std::strcmp(p, "passive") == 0 || std::strcmp(p, "PASSIVE") == 0) return 0;
      }
      return kSpins;
    }();
    return rounds;
  }

  /// Every thread of a team of `threads` calls it; all return once all have.
  void wait(int threads) {
    const unsigned generation = generation_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == threads) {
      arrived_.store(0, std::memory_order_relaxed);  // no thread arrives again before the store below
      generation_.store(generation + 1, std::memory_order_seq_cst);
      if (sleepers_.load(std::memory_order_seq_cst) > 0) generation_.notify_all();
      return;
    }
    const int rounds = spin_rounds();
    for (int spin = 0; spin < rounds; ++spin) {
      if (generation_.load(std::memory_order_acquire) != generation) return;
      pause();
    }
    sleepers_.fetch_add(1, std::memory_order_seq_cst);
    while (generation_.load(std::memory_order_seq_cst) == generation) generation_.wait(generation);
    sleepers_.fetch_sub(1, std::memory_order_relaxed);
  }

 private:
  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    _mm_pause();
#endif
  }
  // On lines of their own: the waiters read the generation while others
  // still add to the count.
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<unsigned> generation_{0};
  alignas(64) std::atomic<int> sleepers_{0};
};

namespace detail {
struct NamedBarrier {
  SpinBarrier* barrier = nullptr;
  int level = -1;  ///< the nesting level (omp_get_level) of the team that named it
};
inline thread_local NamedBarrier current_team_barrier;
}  // namespace detail

/// The barrier named by this thread's team, or nullptr (also when the thread
/// is now in a team nested inside the one that named it).
inline SpinBarrier* team_barrier() {
  const detail::NamedBarrier& n = detail::current_team_barrier;
  return n.barrier != nullptr && n.level == omp_get_level() ? n.barrier : nullptr;
}

/// For the life of the object, this thread's team uses `b`. Every thread of
/// the team makes one, at the top of the parallel region.
class UseTeamBarrier {
 public:
  explicit UseTeamBarrier(SpinBarrier& b) : saved_(detail::current_team_barrier) {
    detail::current_team_barrier = {&b, omp_get_level()};
  }
  ~UseTeamBarrier() { detail::current_team_barrier = saved_; }
  UseTeamBarrier(const UseTeamBarrier&) = delete;
  UseTeamBarrier& operator=(const UseTeamBarrier&) = delete;

 private:
  detail::NamedBarrier saved_;
};

/// The barrier of the calling team: none on one thread (or outside a
/// parallel region), the team's SpinBarrier if it named one, else OpenMP's.
inline void barrier() {
  const int threads = omp_get_num_threads();
  if (threads == 1) return;
  if (SpinBarrier* b = team_barrier()) {
    b->wait(threads);
    return;
  }
#pragma omp barrier
}

}  // namespace isph
