// The team's barrier (isph/sph/team_barrier.hpp): no thread leaves before
// the last arrives, and what any thread wrote before it every thread reads
// after it, on the spinning path and on the sleeping one. A barrier that
// let a thread through early, or reused its count wrongly from one
// generation to the next, fails these with a wrong value read (the counts
// asserted are of such reads, exact), not with a wall time.
#include "isph/sph/team_barrier.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace isph {
namespace {

// Every round, each thread writes its slot, waits, reads every slot, waits
// again (so that the next round's writes cannot overtake the reads).
// Returns how many reads saw a value of another round.
int stale_reads(int threads, int rounds) {
  std::vector<long> slot(static_cast<std::size_t>(threads) * 16, -1);  // a cache line each
  std::atomic<int> stale{0};
  SpinBarrier b;
#pragma omp parallel num_threads(threads)
  {
    const UseTeamBarrier use(b);
    const int t = omp_get_thread_num();
    const int team = omp_get_num_threads();
    int mine = 0;
    for (int round = 0; round < rounds; ++round) {
      slot[static_cast<std::size_t>(t) * 16] = static_cast<long>(round) * team + t;
      barrier();
      for (int u = 0; u < team; ++u) {
        if (slot[static_cast<std::size_t>(u) * 16] != static_cast<long>(round) * team + u) ++mine;
      }
      barrier();
    }
    stale += mine;
  }
  return stale.load();
}

TEST(TeamBarrier, EveryThreadSeesEveryWriteOfItsRound) {
  // Two threads on two cores mostly spin; eight on two cores are
  // descheduled in turn and take the sleeping path as well.
  EXPECT_EQ(stale_reads(2, 20000), 0);
  EXPECT_EQ(stale_reads(3, 2000), 0);
  EXPECT_EQ(stale_reads(8, 100), 0);
}

TEST(TeamBarrier, WaitersSleepUntilTheLastArrivesAndAreWoken) {
  // Thread 0 arrives 50 ms late, far beyond the spin (kSpins pauses, well
  // under a millisecond): the others must have gone to sleep and must be
  // woken, and none may have left before thread 0's write.
  std::atomic<int> early{0};
  int late_write = 0;
  SpinBarrier b;
#pragma omp parallel num_threads(3)
  {
    const UseTeamBarrier use(b);
    for (int round = 1; round <= 3; ++round) {
      if (omp_get_thread_num() == 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        late_write = round;
      }
      barrier();
      if (late_write != round) ++early;
      barrier();
    }
  }
  EXPECT_EQ(early.load(), 0);
}

TEST(TeamBarrier, IsNamedOnlyWithinItsScope) {
  EXPECT_EQ(team_barrier(), nullptr);
  SpinBarrier outer, inner;
  {
    const UseTeamBarrier a(outer);
    EXPECT_EQ(team_barrier(), &outer);
    {
      const UseTeamBarrier c(inner);
      EXPECT_EQ(team_barrier(), &inner);
    }
    EXPECT_EQ(team_barrier(), &outer);
  }
  EXPECT_EQ(team_barrier(), nullptr);
}

TEST(TeamBarrier, ANestedTeamDoesNotTakeTheOuterTeamsBarrier) {
  SpinBarrier outer;
  SpinBarrier* seen_inside = &outer;  // overwritten by the nested team's master
  const UseTeamBarrier use(outer);
  EXPECT_EQ(team_barrier(), &outer);
#pragma omp parallel num_threads(2)
  {
#pragma omp master
    seen_inside = team_barrier();  // one level deeper than the name
  }
  // Had the master kept `outer`, isph::barrier() in this region would wait
  // on it for two threads while the other thread waits on OpenMP's.
  EXPECT_EQ(seen_inside, nullptr);
}

}  // namespace
}  // namespace isph
