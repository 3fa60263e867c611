// The measured failure detectors (src/isph/diagnostics/failure_detectors.hpp): each on a
// state built to trip it, and none on a block of water at rest.
#include "isph/diagnostics/failure_detectors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "isph/sph/neighbour_search.hpp"

namespace isph {
namespace {

constexpr Real kDx = 0.0035, kRho0 = 1000, kG = -9.81;
constexpr int kCols = 30, kRows = 30;  // 0.105 m of water: rows 3.5 dx deep fit 8 times

// A block of water on a square lattice at rest, hydrostatic, its top row
// flagged as free surface (as the density criterion flags it on the lattice).
struct Block {
  ParticleSet s;
  Real y_top = 0;
  Block() {
    for (int r = 0; r < kRows; ++r) {
      for (int c = 0; c < kCols; ++c) {
        const Real x = (c + 0.5) * kDx, y = (r + 0.5) * kDx;
        s.add(x, y, kRho0 * kDx * kDx, kRho0, ParticleKind::Fluid);
        s.free_surface.back() = (r == kRows - 1) ? 1 : 0;
      }
    }
    y_top = (kRows - 0.5) * kDx;
    for (std::size_t i = 0; i < s.size(); ++i) s.p[i] = kRho0 * std::abs(kG) * (y_top + 0.5 * kDx - s.y[i]);
  }
  [[nodiscard]] std::size_t at(int r, int c) const { return static_cast<std::size_t>(r * kCols + c); }
  [[nodiscard]] DetectorParameters params() const {
    DetectorParameters p;
    p.depth = kRows * kDx;
    p.at_rest = true;
    return p;
  }
  [[nodiscard]] DetectorReadings read(const FailureDetectors& d) const {
    const Real support = 2.4 * kDx;
    CellLinkedList cells(support);
    cells.build(s.x, s.y);
    NeighbourList nl;
    cells.find_neighbours(s.x, s.y, nl);
    return d.read(s, nl, support, 1e-3);  // the end of a first step of 1 ms
  }
};

std::size_t index_of(FailureKind k) {
  for (std::size_t i = 0; i < kMeasuredFailures.size(); ++i) {
    if (kMeasuredFailures[i] == k) return i;
  }
  return kMeasuredFailures.size();
}

TEST(FailureDetectors, NothingTripsOnWaterAtRest) {
  const Block b;
  const FailureDetectors d(b.params(), b.s, kDx, kRho0, kG);
  const DetectorReadings r = b.read(d);
  EXPECT_EQ(r.tripped, 0U) << r.tripped_names();
  EXPECT_EQ(r.speed_ratio, 0.0);
  // The lattice: the closest pair is one spacing (to the rounding of x, y).
  EXPECT_NEAR(r.closest_pair_dx, 1.0, 1e-12);
  EXPECT_EQ(r.density_drift, 0.0);
  // The pressure was set to the hydrostatic one: zero to rounding (1e-12 of rho g H).
  EXPECT_LT(r.hydrostatic_error, 1e-12);
  EXPECT_EQ(r.interior_surface, 0U);
  EXPECT_EQ(r.tripped_names(), "");
}

TEST(FailureDetectors, OverspeedTripsAboveFiveTimesTheFreeFallSpeed) {
  Block b;
  const FailureDetectors d(b.params(), b.s, kDx, kRho0, kG);
  const Real U = std::sqrt(2 * 9.81 * kRows * kDx);
  EXPECT_NEAR(d.reference_speed(), U, 1e-12);
  b.s.vx[b.at(10, 10)] = 4.9 * U;  // fast, but below the limit
  EXPECT_FALSE(b.read(d).has(index_of(FailureKind::Overspeed)));
  b.s.vy[b.at(10, 10)] = 4.9 * U;  // |v| = 6.9 U
  const DetectorReadings r = b.read(d);
  EXPECT_TRUE(r.has(index_of(FailureKind::Overspeed)));
  EXPECT_NEAR(r.speed_ratio, 4.9 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(r.tripped_names(), "overspeed");
}

TEST(FailureDetectors, ClusteringTripsBelowThreeTenthsOfASpacing) {
  Block b;
  const FailureDetectors d(b.params(), b.s, kDx, kRho0, kG);
  const std::size_t i = b.at(10, 10);
  b.s.x[i] += 0.65 * kDx;  // 0.35 dx from its right neighbour
  DetectorReadings r = b.read(d);
  EXPECT_NEAR(r.closest_pair_dx, 0.35, 1e-9);
  EXPECT_FALSE(r.has(index_of(FailureKind::Clustering)));
  b.s.x[i] += 0.1 * kDx;  // 0.25 dx
  r = b.read(d);
  EXPECT_NEAR(r.closest_pair_dx, 0.25, 1e-9);
  EXPECT_TRUE(r.has(index_of(FailureKind::Clustering)));
}

TEST(FailureDetectors, DensityDriftTripsBeyondOnePercentEitherWay) {
  for (const Real factor : {1.02, 0.98}) {
    Block b;
    const FailureDetectors d(b.params(), b.s, kDx, kRho0, kG);
    for (std::size_t i = 0; i < b.s.size(); ++i) b.s.rho[i] *= 1 + 0.45 * (factor - 1);  // 0.9 %: within
    EXPECT_FALSE(b.read(d).has(index_of(FailureKind::DensityDrift))) << factor;
    for (std::size_t i = 0; i < b.s.size(); ++i) b.s.rho[i] *= factor;
    const DetectorReadings r = b.read(d);
    EXPECT_TRUE(r.has(index_of(FailureKind::DensityDrift))) << factor;
    EXPECT_NEAR(r.density_drift, (1 + 0.45 * (factor - 1)) * factor - 1, 1e-12);
  }
}

TEST(FailureDetectors, DensityDriftIgnoresTheSurfaceRow) {
  // The surface particles' sums are deficient and their number changes:
  // halving their density must not read as a drift.
  Block b;
  const FailureDetectors d(b.params(), b.s, kDx, kRho0, kG);
  for (int c = 0; c < kCols; ++c) b.s.rho[b.at(kRows - 1, c)] *= 0.5;
  EXPECT_EQ(b.read(d).density_drift, 0.0);
}

TEST(FailureDetectors, HydrostaticErrorTripsOnlyInASceneAtRest) {
  Block b;
  const Real rho_g_h = kRho0 * 9.81 * (b.y_top + 0.5 * kDx);
  for (std::size_t i = 0; i < b.s.size(); ++i) b.s.p[i] += 0.06 * rho_g_h;  // 6 % everywhere
  const FailureDetectors at_rest(b.params(), b.s, kDx, kRho0, kG);
  const DetectorReadings r = b.read(at_rest);
  EXPECT_NEAR(r.hydrostatic_error, 0.06, 1e-12);
  EXPECT_TRUE(r.has(index_of(FailureKind::HydrostaticError)));
  // A start-up allowance of 25 ms is counted in time, not in steps: read but
  // not tripped at t <= 25 ms, whatever the step that got there (two steps
  // of 12.5 ms or 250 steps of 0.1 ms end at the same t), tripped after it.
  DetectorParameters later = b.params();
  later.hydrostatic_after_time = 0.025;
  const FailureDetectors after(later, b.s, kDx, kRho0, kG);
  const Real support = 2.4 * kDx;
  CellLinkedList cells(support);
  cells.build(b.s.x, b.s.y);
  NeighbourList nl;
  cells.find_neighbours(b.s.x, b.s.y, nl);
  for (const Real t : {1e-4, 0.0125, 0.025}) {
    EXPECT_FALSE(after.read(b.s, nl, support, t).has(index_of(FailureKind::HydrostaticError))) << t;
    EXPECT_NEAR(after.read(b.s, nl, support, t).hydrostatic_error, 0.06, 1e-12) << t;
  }
  for (const Real t : {0.0251, 0.0375, 1.0}) {
    EXPECT_TRUE(after.read(b.s, nl, support, t).has(index_of(FailureKind::HydrostaticError))) << t;
  }
  DetectorParameters moving = b.params();
  moving.at_rest = false;  // a flowing scene: no hydrostatic reference
  const DetectorReadings m = b.read(FailureDetectors(moving, b.s, kDx, kRho0, kG));
  EXPECT_EQ(m.hydrostatic_error, 0.0);
  EXPECT_EQ(m.tripped, 0U);
}

TEST(FailureDetectors, InteriorSurfaceCountsFlagsThreeRowsDownAndNotTwo) {
  // Rows below the top row (the surface, row kRows - 1): at depth 2 the
  // disc of 3.5 dx misses the row 3 above it (its centroid 0.26 dx down),
  // at depth 3 it misses nothing.
  Block b;
  b.s.free_surface[b.at(kRows - 1 - 2, 15)] = 1;
  EXPECT_EQ(count_interior_surface_flags(b.s, kDx), 0U);
  b.s.free_surface[b.at(kRows - 1 - 3, 15)] = 1;
  EXPECT_EQ(count_interior_surface_flags(b.s, kDx), 1U);
  b.s.free_surface[b.at(10, 15)] = 1;
  EXPECT_EQ(count_interior_surface_flags(b.s, kDx), 2U);
  // The side columns are the water's edge (no wall here): not interior.
  b.s.free_surface[b.at(10, 0)] = 1;
  b.s.free_surface[b.at(10, 2)] = 1;
  EXPECT_EQ(count_interior_surface_flags(b.s, kDx), 2U);
  const FailureDetectors d(b.params(), Block().s, kDx, kRho0, kG);
  const DetectorReadings r = b.read(d);
  EXPECT_EQ(r.interior_surface, 2U);
  EXPECT_TRUE(r.has(index_of(FailureKind::InteriorSurface)));
}

TEST(FailureDetectors, EveryFailureHasItsOwnName) {
  std::set<std::string> names;
  for (const auto& [name, kind] : kFailureKinds) {
    EXPECT_EQ(std::string(to_string(kind)), std::string(name));
    names.emplace(name);
  }
  EXPECT_EQ(names.size(), kFailureKinds.size());
  EXPECT_THROW((void)detector_action_from_name("halt"), std::invalid_argument);
  EXPECT_EQ(detector_action_from_name("stop"), DetectorAction::Stop);
}

TEST(JitterFluidPositions, MovesOnlyFluidWithinTheAmplitudeAndRepeatsPerSeed) {
  ParticleSet s;
  for (int i = 0; i < 2000; ++i) s.add(0.01 * i, 0.0, 1, 1, i % 4 == 0 ? ParticleKind::Wall : ParticleKind::Fluid);
  ParticleSet a = s, b = s, c = s;
  jitter_fluid_positions(a, 0.001, 7);
  jitter_fluid_positions(b, 0.001, 7);
  jitter_fluid_positions(c, 0.001, 8);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_NE(a.x, c.x);
  Real largest = 0, mean = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Real dx = a.x[i] - s.x[i], dy = a.y[i] - s.y[i];
    if (s.kind[i] == ParticleKind::Wall) {
      EXPECT_EQ(dx, 0.0);
      EXPECT_EQ(dy, 0.0);
      continue;
    }
    largest = std::max({largest, std::abs(dx), std::abs(dy)});
    mean += dy;
  }
  EXPECT_LE(largest, 0.001);
  EXPECT_GT(largest, 0.00099);  // 3000 draws: the largest within 0.1 % of the bound
  // 1500 uniform draws on [-1, 1] mm: the mean's standard deviation is 0.015 mm; 5 sigma.
  EXPECT_LT(std::abs(mean / 1500), 0.075e-3);
}

}  // namespace
}  // namespace isph
