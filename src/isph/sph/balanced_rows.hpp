/**
# Particle loops shared by the pairs they sum, not by their count

A loop over the particles of a neighbour list costs about its pairs. Shared
among the threads in equal counts of particles (`schedule(static)`), it is
not shared in equal work: the dummies are laid last and have no list
(neighbour_search.hpp), so the last thread gets them all and has less to do.
On the dam break (5000 fluid, 502 wall, 1016 dummy particles) the second of
two threads got 2243 particles with lists to the first's 3259, which bounds
the speed-up of every such loop by 5502 / 3259 = 1.69; measured, the step's
pair loops ran 1.44-1.57 times as fast on two threads as on one.

`balanced_rows` gives thread t a contiguous range of particles that holds
about 1/T of the loop's weight, the weight of particle i being its
neighbours plus `kRowWeight` (the cost of a row without pairs: its loads
and stores). The ranges are found by bisection on the list's offsets, so
no thread computes more than O(log n). Each particle is still done by one
thread, as a whole, in the same order of its pairs: the bits do not
depend on how the particles are shared.
*/
#pragma once

#include <omp.h>

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <utility>

#include "isph/sph/neighbour_search.hpp"

namespace isph {

/// The weight of a particle beyond its pairs, in pairs: its own loads and
/// stores. The value hardly matters: on the dam break the dummies' 1016
/// rows move the cut of two threads by some 50 particles of 5502.
inline constexpr std::size_t kRowWeight = 2;

/// The first particle of thread t's range among `threads`, of the first
/// `count` particles of nl (count <= nl.particle_count()).
inline std::size_t balanced_row_begin(const NeighbourList& nl, std::size_t count, int t, int threads) {
  if (t <= 0 || count == 0) return 0;
  if (t >= threads) return count;
  assert(count < nl.offset.size());
  // weight(i) = offset[i] - offset[0] + kRowWeight i: increasing in i
  const auto weight = [&](std::size_t i) {
    return static_cast<std::size_t>(nl.offset[i] - nl.offset[0]) + kRowWeight * i;
  };
  const std::size_t target = weight(count) / static_cast<std::size_t>(threads) * static_cast<std::size_t>(t) +
                             weight(count) % static_cast<std::size_t>(threads) * static_cast<std::size_t>(t) /
                                 static_cast<std::size_t>(threads);
  std::size_t lo = 0, hi = count;  // the first i with weight(i) >= target
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (weight(mid) < target) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

/// [begin, end) of the calling thread of its team (the whole range alone).
inline std::pair<std::size_t, std::size_t> balanced_rows(const NeighbourList& nl, std::size_t count) {
  const int t = omp_get_thread_num(), threads = omp_get_num_threads();
  return {balanced_row_begin(nl, count, t, threads), balanced_row_begin(nl, count, t + 1, threads)};
}

/// Chunks a thread of for_each_particle_balanced's team has to take from.
inline constexpr int kChunksPerThread = 8;

/// body(i) for every particle i < count of nl, in one parallel region: the
/// particles cut into kChunksPerThread chunks a thread, contiguous and of
/// about equal weight, which the threads take in turn as they finish one
/// (schedule(dynamic)). Not one range a thread: with equal weights the
/// first thread still took 1.2-1.45 times as long as the second on the dam
/// break, and every loop waited for it. The same range ran 1.2-1.27 times
/// as long on thread 0 as on thread 1 (measured by swapping the ranges): we
/// read it as the caches of the thread that runs the serial code between
/// the loops, but whatever the cause, taking chunks in turn evens it out.
template <class Body>
inline void for_each_particle_balanced(const NeighbourList& nl, std::size_t count, Body&& body) {
#pragma omp parallel
  {
    const int chunks = kChunksPerThread * omp_get_num_threads();
#pragma omp for schedule(dynamic, 1) nowait
    for (int k = 0; k < chunks; ++k) {
      const std::size_t end = balanced_row_begin(nl, count, k + 1, chunks);
      for (std::size_t i = balanced_row_begin(nl, count, k, chunks); i < end; ++i) body(i);
    }
  }
}

}  // namespace isph
