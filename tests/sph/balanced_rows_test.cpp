// Particle loops shared by their pairs (isph/sph/balanced_rows.hpp): the
// ranges of a team cover the particles once, in order, and each holds its
// share of the weight to within one particle's weight (the ranges cut
// between particles, never through one).
#include "isph/sph/balanced_rows.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <random>
#include <vector>

namespace isph {
namespace {

// A list whose first `listed` particles have 10-30 neighbours and the rest
// none, as the dummies laid last have none.
NeighbourList list_with_empty_tail(std::size_t n, std::size_t listed, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> count(10, 30);
  NeighbourList nl;
  nl.offset.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<Index>(i < listed ? count(rng) : 0);
    nl.offset[i + 1] = nl.offset[i] + c;
  }
  nl.index.assign(static_cast<std::size_t>(nl.offset.back()), 0);
  return nl;
}

std::size_t weight(const NeighbourList& nl, std::size_t a, std::size_t b) {
  return static_cast<std::size_t>(nl.offset[b] - nl.offset[a]) + kRowWeight * (b - a);
}

TEST(BalancedRows, RangesCoverTheParticlesOnceWithEqualWeights) {
  const NeighbourList nl = list_with_empty_tail(6518, 5502, 7);  // the dam break's counts
  for (const int threads : {1, 2, 3, 7}) {
    const std::size_t total = weight(nl, 0, 6518);
    std::size_t heaviest_row = 0;
    for (std::size_t i = 0; i < 6518; ++i) heaviest_row = std::max(heaviest_row, weight(nl, i, i + 1));
    for (int t = 0; t < threads; ++t) {
      const std::size_t b = balanced_row_begin(nl, 6518, t, threads);
      const std::size_t e = balanced_row_begin(nl, 6518, t + 1, threads);
      ASSERT_LE(b, e) << "thread " << t << " of " << threads;
      const double share = static_cast<double>(total) / threads;
      EXPECT_NEAR(static_cast<double>(weight(nl, b, e)), share, static_cast<double>(heaviest_row))
          << "thread " << t << " of " << threads;
    }
  }
  // Equal counts of particles would give the second of two threads
  // 2243 listed particles to the first's 3259: the balanced split does not.
  // The cut lies near the middle of the listed particles (2751), moved
  // towards the end by the dummies' small weight (1016 rows of kRowWeight
  // against some 1.1e5 pairs: 1016 kRowWeight / 2 / 22 ~ 50 particles).
  const std::size_t half = balanced_row_begin(nl, 6518, 1, 2);
  EXPECT_GT(half, 2751U);
  EXPECT_LT(half, 2751U + 100U);
}

TEST(BalancedRows, MoreThreadsThanParticlesGiveEmptyRangesInOrder) {
  // 3 particles of 10-30 neighbours among 8 threads: at most 3 ranges are
  // not empty, each holds one particle, and they come in order.
  const NeighbourList nl = list_with_empty_tail(3, 3, 1);
  std::size_t nonempty = 0;
  for (int t = 0; t < 8; ++t) {
    const std::size_t b = balanced_row_begin(nl, 3, t, 8), e = balanced_row_begin(nl, 3, t + 1, 8);
    ASSERT_LE(b, e) << "thread " << t;
    EXPECT_LE(e - b, 1U) << "thread " << t;
    nonempty += e > b ? 1 : 0;
  }
  EXPECT_EQ(nonempty, 3U);
  // No particles: every range is empty, and the (empty) list is not read.
  const NeighbourList empty;
  EXPECT_EQ(balanced_row_begin(empty, 0, 1, 2), 0U);
}

TEST(BalancedRows, TheLoopVisitsEveryParticleOnceOnThreeThreads) {
  const NeighbourList nl = list_with_empty_tail(5000, 4000, 3);
  std::vector<int> visits(5000, 0), thread_of(5000, -1);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(3);
  for_each_particle_balanced(nl, 5000, [&](std::size_t i) {  // each i by one thread
    ++visits[i];
    thread_of[i] = omp_get_thread_num();
  });
  omp_set_num_threads(saved);
  EXPECT_EQ(std::count(visits.begin(), visits.end(), 1), 5000);
  // Contiguous chunks, each by one thread (which thread takes which is up to
  // the schedule): the thread changes at most at the 3 kChunksPerThread - 1
  // inner edges of the chunks.
  int changes = 0;
  for (std::size_t i = 1; i < thread_of.size(); ++i) changes += thread_of[i] != thread_of[i - 1] ? 1 : 0;
  EXPECT_LE(changes, 3 * kChunksPerThread - 1);
  EXPECT_TRUE(std::all_of(thread_of.begin(), thread_of.end(), [](int t) { return t >= 0 && t < 3; }));
}

}  // namespace
}  // namespace isph
