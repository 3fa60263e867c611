// Benchmark of the SPH core (§3.2–§3.4): neighbour search and summation
// density at N = 1e3 ... 1e6 particles, against the O(N^2) all-pairs search.
//
// Particles sit on a square lattice with h = 1.2 dx (20 neighbours each within
// 2h = 2.4 dx, as in the paper's scenes); the lattice is shuffled so that memory order says
// nothing about position, as after many time steps without re-sorting.
// Reported: time per particle ("per_particle", seconds). Run:
//   build/verification/core_benchmark [--benchmark_filter=...]
// with OMP_NUM_THREADS=1 or 2 to compare thread counts.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "isph/sph/kernel.hpp"
#include "isph/sph/lattice.hpp"
#include "isph/sph/neighbour_search.hpp"
#include "isph/sph/sph_operators.hpp"

namespace {

using namespace isph;

struct Block {
  ParticleSet s;
  CubicSplineKernel2D kernel{1.0};
};

Block make_block(std::size_t n_target, bool shuffle) {
  const auto side = static_cast<std::size_t>(std::lround(std::sqrt(static_cast<double>(n_target))));
  const Real dx = 1.0 / static_cast<Real>(side);
  Block b{ParticleSet{}, CubicSplineKernel2D(1.2 * dx)};
  add_lattice_block(b.s, 0.0, 0.0, side, side, dx, 1000.0, ParticleKind::Fluid);
  if (shuffle) {
    std::mt19937_64 rng(1);
    std::vector<std::size_t> perm(b.s.size());
    for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
    std::shuffle(perm.begin(), perm.end(), rng);
    ParticleSet t;
    t.reserve(perm.size());
    for (const auto i : perm) t.add(b.s.x[i], b.s.y[i], b.s.m[i], b.s.rho[i], b.s.kind[i]);
    b.s = std::move(t);
  }
  return b;
}

void per_particle(benchmark::State& state, std::size_t n) {
  state.counters["N"] = static_cast<double>(n);
  state.counters["per_particle"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_CellSearch(benchmark::State& state) {
  const bool shuffle = state.range(1) != 0;
  Block b = make_block(static_cast<std::size_t>(state.range(0)), shuffle);
  CellLinkedList cells(b.kernel.support_radius());
  NeighbourList nl;
  for (auto _ : state) {
    cells.build(b.s.x, b.s.y);
    cells.find_neighbours(b.s.x, b.s.y, nl);
    benchmark::DoNotOptimize(nl.index.data());
  }
  per_particle(state, b.s.size());
}
BENCHMARK(BM_CellSearch)
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {0, 1}})
    ->ArgNames({"N", "shuffled"})
    ->Unit(benchmark::kMicrosecond);

void BM_AllPairsSearch(benchmark::State& state) {
  Block b = make_block(static_cast<std::size_t>(state.range(0)), false);
  NeighbourList nl;
  for (auto _ : state) {
    find_neighbours_all_pairs(b.s.x, b.s.y, b.kernel.support_radius(), nl);
    benchmark::DoNotOptimize(nl.index.data());
  }
  per_particle(state, b.s.size());
}
// 1e5 and 1e6 would take 10 s and 17 min per call: the O(N^2) curve is clear
// from 1e3 to 1e4 (and 3e4).
BENCHMARK(BM_AllPairsSearch)->Arg(1000)->Arg(10000)->Arg(30000)->Unit(benchmark::kMillisecond);

void BM_DensitySummation(benchmark::State& state) {
  const bool shuffle = state.range(1) != 0;
  Block b = make_block(static_cast<std::size_t>(state.range(0)), shuffle);
  CellLinkedList cells(b.kernel.support_radius());
  NeighbourList nl;
  cells.build(b.s.x, b.s.y);
  cells.find_neighbours(b.s.x, b.s.y, nl);
  std::vector<Real> rho(b.s.size());
  for (auto _ : state) {
    density_summation(b.s, nl, b.kernel, rho);  // Eq. (2)
    benchmark::DoNotOptimize(rho.data());
  }
  per_particle(state, b.s.size());
}
BENCHMARK(BM_DensitySummation)
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {0, 1}})
    ->ArgNames({"N", "shuffled"})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
