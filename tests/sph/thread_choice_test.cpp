// The measured choice between every thread and one (isph/sph/thread_choice.hpp).
// The costs are fed by hand, so each test states exactly which mode each
// piece of work must take; no wall time is read. omp_set_num_threads only
// sets how many threads a region would get: no region is opened here.
#include "isph/sph/thread_choice.hpp"

#include <gtest/gtest.h>
#include <omp.h>

namespace isph {
namespace {

class WithThreads {
 public:
  explicit WithThreads(int n) : saved_(omp_get_max_threads()) { omp_set_num_threads(n); }
  ~WithThreads() { omp_set_num_threads(saved_); }
  WithThreads(const WithThreads&) = delete;
  WithThreads& operator=(const WithThreads&) = delete;

 private:
  int saved_;
};

// Runs `count` pieces at the given costs and returns how many took every thread.
int run_pieces(ThreadChoice& c, int count, double cost_alone, double cost_all) {
  int on_all = 0;
  for (int k = 0; k < count; ++k) {
    const bool all = c.all_threads_next(true);
    on_all += all ? 1 : 0;
    c.record(all, all ? cost_all : cost_alone);
  }
  return on_all;
}

// The first two pieces take the first guess (the first not measured), the
// third the other mode; then the cheaper mode runs, and the other is probed
// every 16 pieces while it comes within half; a probe that loses by 10
// times waits 16 x 10 = 160 pieces.
TEST(ThreadChoice, MeasuresBothThenRunsTheCheaperAndProbesTheOtherLessWhenItLoses) {
  if (thread_choice_fixed()) GTEST_SKIP() << "ISPH_THREAD_CHOICE=fixed in the environment";
  const WithThreads two(2);
  ThreadChoice c;
  EXPECT_TRUE(c.all_threads_next(true));  // the warm-up, in the first guess
  c.record(true, 10.0);
  EXPECT_TRUE(c.all_threads_next(true));  // the first guess, measured
  c.record(true, 10.0);
  EXPECT_FALSE(c.all_threads_next(true));  // the other mode, once
  c.record(false, 1.0);
  for (int k = 1; k < 16; ++k) {
    ASSERT_FALSE(c.all_threads_next(true)) << "piece " << k << " after the probe";
    c.record(false, 1.0);
  }
  EXPECT_TRUE(c.all_threads_next(true));  // the first probe after the interval of 16
  c.record(true, 10.0);                   // lost by 10 times: wait 160 pieces
  for (int k = 1; k < 160; ++k) {
    ASSERT_FALSE(c.all_threads_next(true)) << "piece " << k << " after the losing probe";
    c.record(false, 1.0);
  }
  EXPECT_TRUE(c.all_threads_next(true));
  c.record(true, 10.0);
  EXPECT_EQ(c.pieces(), 3 + 15 + 1 + 159 + 1);
  EXPECT_EQ(c.pieces_on_all_threads(), 4);
}

// When the other core frees itself, the next probe of every thread wins and
// the pieces after it take every thread: one probe is enough to switch.
TEST(ThreadChoice, OneWinningProbeSwitchesModes) {
  if (thread_choice_fixed()) GTEST_SKIP() << "ISPH_THREAD_CHOICE=fixed in the environment";
  const WithThreads two(2);
  ThreadChoice c;
  EXPECT_EQ(run_pieces(c, 3, 1.0, 10.0), 2);   // measured: every thread 10 times dearer
  EXPECT_EQ(run_pieces(c, 15, 1.0, 0.6), 0);   // alone until the probe 16 pieces on
  EXPECT_EQ(run_pieces(c, 1, 1.0, 0.6), 1);    // the probe, at 0.6: wins
  EXPECT_EQ(run_pieces(c, 15, 1.0, 0.6), 15);  // every thread from then on
  EXPECT_EQ(run_pieces(c, 1, 1.0, 0.6), 0);    // alone probed after 16: loses by 1/0.6 = 1.67,
  EXPECT_EQ(run_pieces(c, 31, 1.0, 0.6), 31);  // so the next probe waits 2 x 16 = 32 pieces
  EXPECT_EQ(run_pieces(c, 1, 1.0, 0.6), 0);
}

// The first piece pays for cold caches and starting threads: its cost must
// not decide. A first piece 2000 times dearer on every thread, then every
// thread twice as cheap as one: every thread wins (were the first measured,
// its mean would stay above the one-thread cost and one thread would win).
TEST(ThreadChoice, TheFirstPieceIsNotMeasured) {
  if (thread_choice_fixed()) GTEST_SKIP() << "ISPH_THREAD_CHOICE=fixed in the environment";
  const WithThreads two(2);
  ThreadChoice c;
  EXPECT_TRUE(c.all_threads_next(true));
  c.record(true, 1000.0);
  EXPECT_EQ(run_pieces(c, 2, 1.0, 0.5), 1);   // the first guess measured, then alone once
  EXPECT_EQ(run_pieces(c, 15, 1.0, 0.5), 15);  // every thread
}

// Costs measured with two threads say nothing of three: a change of the
// thread count starts the measurement again from the first guess.
TEST(ThreadChoice, AnotherThreadCountStartsAgain) {
  if (thread_choice_fixed()) GTEST_SKIP() << "ISPH_THREAD_CHOICE=fixed in the environment";
  ThreadChoice c;
  {
    const WithThreads two(2);
    EXPECT_EQ(run_pieces(c, 3, 1.0, 10.0), 2);
    EXPECT_EQ(run_pieces(c, 10, 1.0, 10.0), 0);  // alone at two threads
  }
  const WithThreads three(3);
  EXPECT_EQ(run_pieces(c, 2, 1.0, 10.0), 2);  // warm-up and first guess again
  EXPECT_EQ(run_pieces(c, 1, 1.0, 10.0), 0);  // then the probe alone
}

// With one thread there is nothing to choose: every piece alone, none counted.
TEST(ThreadChoice, OneThreadRunsAloneAndMeasuresNothing) {
  const WithThreads one(1);
  ThreadChoice c;
  EXPECT_EQ(run_pieces(c, 40, 1.0, 0.1), 0);
  EXPECT_EQ(c.pieces(), 0);
}

}  // namespace
}  // namespace isph
