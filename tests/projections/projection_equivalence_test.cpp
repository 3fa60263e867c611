// The headline test of the suite: the paper's §5 claim that the two
// projections are the same equation when discretised alike (Eqs. 25, 26).
//
// For the same particle state (a tank with walls, dummies and a free
// surface, fluid positions perturbed at random, several seeds) we build the
// right-hand side of each projection with its own code
// (DivergenceFreeProjection::build_source, DensityInvariantProjection::build_source)
// and compare: the sources, the pressures and the corrected velocities.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "isph/projections/projection_density_invariant.hpp"
#include "isph/projections/projection_divergence_free.hpp"
#include "test_states.hpp"

namespace isph {
namespace {

using testing::TankState;

constexpr unsigned kSeeds[] = {1, 2, 3, 4};
constexpr Real kJitter = testing::kMaxSurfaceJitter;  // the surface stays the top row (test_states.hpp)
constexpr Real kDt = 1e-3;

struct Case {
  TankState t;
  StepWorkspace ws;
  Case(unsigned seed, bool rho0_everywhere) : t(seed, kJitter, kDt), ws(t.params, t.s, t.map) {
    ws.search_and_density();
    ws.flag_free_surface();
    if (rho0_everywhere) std::fill(t.s.rho.begin(), t.s.rho.end(), t.params.fluid.rho0);
  }
  std::vector<Real> source_of(const Projection& p) {
    if (p.name() == "divergence_free") DivergenceFreeProjection::build_source(ws, kDt);
    else DensityInvariantProjection::build_source(ws, kDt);
    return ws.source();
  }
};

Real max_abs(const std::vector<Real>& v) {
  Real m = 0;
  for (const Real x : v) m = std::max(m, std::abs(x));
  return m;
}

// Property: built from the same density (rho_i = rho0 in Eq. 25), the
// right-hand sides of Eq. (25) and Eq. (26) coincide to round-off (1e-12 of
// their largest value: two independent sums of about 20 terms each).
// book: equal_sources
TEST(ProjectionEquivalence, SourcesCoincideForTheSameDensityEq25Eq26) {
  for (const unsigned seed : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Case c(seed, true);
    const auto b25 = c.source_of(DivergenceFreeProjection{});
    const auto b26 = c.source_of(DensityInvariantProjection{});
    const Real scale = max_abs(b25);
    ASSERT_GT(scale, 1.0);  // a real, non-trivial source (of order U/(dx dt))
    for (std::size_t i = 0; i < b25.size(); ++i) EXPECT_NEAR(b25[i], b26[i], 1e-12 * scale);
  }
}
// book: end equal_sources

// Property: with the summation density rho_i in Eq. (25) and rho0 in
// Eq. (26), the two differ by exactly the factor the algebra predicts,
// b26_i = (rho_i / rho0) b25_i, particle by particle (to round-off), and the
// factor is not trivially 1 (fluid densities spread by a few per cent).
// book: ratio_sources
TEST(ProjectionEquivalence, SourcesDifferByDensityRatioOtherwiseEq25Eq26) {
  for (const unsigned seed : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Case c(seed, false);
    const auto b25 = c.source_of(DivergenceFreeProjection{});
    const auto b26 = c.source_of(DensityInvariantProjection{});
    const Real scale = max_abs(b25), rho0 = c.t.params.fluid.rho0;
    Real spread = 0;
    for (std::size_t i = 0; i < b25.size(); ++i) {
      EXPECT_NEAR(b26[i], c.t.s.rho[i] / rho0 * b25[i], 1e-12 * scale);
      if (c.t.s.kind[i] == ParticleKind::Fluid && !c.t.s.free_surface[i]) {
        spread = std::max(spread, std::abs(c.t.s.rho[i] / rho0 - 1.0));
      }
    }
    EXPECT_GT(spread, 1e-3);
  }
}
// book: end ratio_sources

// Run the phases of `projection` from the start of a step up to, not
// including, its PPE source: on return s.x, s.y hold r* and s.vx, s.vy V*.
// Returns false if the table has no phase named "PPE source ...".
bool advance_to_source(const Projection& projection, StepWorkspace& ws, Real dt) {
  StepReport report;
  for (const StepPhase& phase : projection.phases()) {
    if (phase.action.starts_with("PPE source")) return true;
    phase.run(ws, dt, report);
  }
  return false;
}

// Property: the two projections differ, before their sources, in one
// place only, the velocity that predicts the positions: r*_1 = r_t + V_t dt
// (Eq. 9) and r*_2 = r_t + V* dt (Eq. 18), from the same V* = V_t + a dt
// (Eqs. 10-11 = 16-17). So, run by their own phase tables from the same
// state, V*_2 = V*_1 exactly and r*_2 - r*_1 = (V* - V_t) dt, particle by
// particle, to round-off: 1e-15 m, a few ulp of coordinates of 0.07 m
// (the difference itself is of order g dt^2 = 1e-5 m, asserted below).
TEST(ProjectionEquivalence, PredictedPositionsDifferByVelocityChangeEq9Eq18) {
  for (const unsigned seed : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Case one(seed, false), two(seed, false);
    const std::vector<Real> vx_t = one.t.s.vx, vy_t = one.t.s.vy;
    ASSERT_TRUE(advance_to_source(DivergenceFreeProjection{}, one.ws, kDt));
    ASSERT_TRUE(advance_to_source(DensityInvariantProjection{}, two.ws, kDt));
    Real largest = 0;
    std::size_t fluid = 0;
    for (std::size_t i = 0; i < one.t.s.size(); ++i) {
      EXPECT_EQ(one.t.s.vx[i], two.t.s.vx[i]);
      EXPECT_EQ(one.t.s.vy[i], two.t.s.vy[i]);
      EXPECT_NEAR(two.t.s.x[i] - one.t.s.x[i], (two.t.s.vx[i] - vx_t[i]) * kDt, 1e-15);
      EXPECT_NEAR(two.t.s.y[i] - one.t.s.y[i], (two.t.s.vy[i] - vy_t[i]) * kDt, 1e-15);
      if (one.t.s.kind[i] != ParticleKind::Fluid) continue;
      ++fluid;
      largest = std::max(largest, std::abs(two.t.s.y[i] - one.t.s.y[i]));
    }
    EXPECT_EQ(fluid, 280U);
    EXPECT_GT(largest, 0.5 * 9.81 * kDt * kDt);  // the projections did predict different positions
  }
}

// Property: for the same state and density, both projections give the same
// pressure and the same corrected velocity. The residual tolerance 1e-9
// and the PPE's condition number, 351 (cond_2, measured; the fixture's
// surface is the top row, test_states.hpp), bound the difference by
// 2 x 351 x 1e-9 = 7e-7 of the largest pressure; but the two solves see
// the same matrix and start, with right-hand sides equal to round-off, and
// agree much closer (measured 8e-16 to 6.5e-10 over the seeds), so we
// allow 1e-8 of the largest value: 15 times the largest measured.
TEST(ProjectionEquivalence, SamePressureAndVelocityForTheSameStateSec5) {
  for (const unsigned seed : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::vector<Real> p[2], vx[2], vy[2];
    int k = 0;
    for (const bool divergence_free : {true, false}) {
      Case c(seed, true);
      if (divergence_free) c.source_of(DivergenceFreeProjection{});
      else c.source_of(DensityInvariantProjection{});
      const PpeReport r = c.ws.solve_pressure();
      EXPECT_LE(r.residual, c.t.params.ppe.tolerance);
      c.ws.correct_velocity(kDt);
      p[k] = c.t.s.p;
      vx[k] = c.t.s.vx;
      vy[k] = c.t.s.vy;
      ++k;
    }
    const Real pmax = max_abs(p[0]);
    ASSERT_GT(pmax, 10.0);
    Real largest = 0;
    for (std::size_t i = 0; i < p[0].size(); ++i) {
      EXPECT_NEAR(p[0][i], p[1][i], 1e-8 * pmax);
      EXPECT_NEAR(vx[0][i], vx[1][i], 1e-8);
      EXPECT_NEAR(vy[0][i], vy[1][i], 1e-8);
      largest = std::max(largest, std::abs(p[0][i] - p[1][i]));
    }
    std::ostringstream relative;
    relative << std::scientific << largest / pmax;
    RecordProperty("seed" + std::to_string(seed) + "_relative_pressure_difference", relative.str());
  }
}

// Property: with the summation density in Eq. (25), the pressures of the
// two projections differ, but by no more than the density spread allows.
// The PPE reads L P = b with L = -M, M an M-matrix
// (MatrixIsDiagonallyDominantSec4), so M^{-1} >= 0 entry by entry. By
// linearity P26 - P25 = -M^{-1} ((rho/rho0 - 1) b25), hence
//   |P26 - P25| <= e M^{-1} |b25| = -e L^{-1} |b25|,   e = max_i |rho_i/rho0 - 1|,
// particle by particle. We solve L Q = |b25| (Q <= 0) and check the bound
// with -Q (the solver tolerance as slack), and that the difference is not zero.
TEST(ProjectionEquivalence, PressureDifferenceBoundedByDensitySpreadSec5) {
  for (const unsigned seed : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Case c(seed, false);
    const Real rho0 = c.t.params.fluid.rho0;
    const auto b25 = c.source_of(DivergenceFreeProjection{});
    (void)c.ws.solve_pressure();
    const auto p25 = c.t.s.p;
    const auto b26 = c.source_of(DensityInvariantProjection{});
    (void)c.ws.solve_pressure();
    const auto p26 = c.t.s.p;
    Real e = 0;
    for (std::size_t i = 0; i < b25.size(); ++i) {
      if (c.ws.ppe().unknown_of()[i] >= 0) e = std::max(e, std::abs(c.t.s.rho[i] / rho0 - 1.0));
    }
    auto& b = c.ws.source();
    for (std::size_t i = 0; i < b.size(); ++i) b[i] = std::abs(b25[i]);
    std::fill(c.t.s.p.begin(), c.t.s.p.end(), 0.0);
    (void)c.ws.solve_pressure();
    std::vector<Real> bound(c.t.s.size());
    for (std::size_t i = 0; i < bound.size(); ++i) bound[i] = -c.t.s.p[i];  // M^{-1} |b25|
    const Real slack = 1e-7 * max_abs(bound);
    for (std::size_t i = 0; i < bound.size(); ++i) EXPECT_GE(bound[i], -slack);  // M^{-1} >= 0
    Real largest = 0;
    for (std::size_t i = 0; i < b25.size(); ++i) {
      if (c.ws.ppe().unknown_of()[i] < 0) continue;
      EXPECT_LE(std::abs(p26[i] - p25[i]), e * bound[i] + slack);
      largest = std::max(largest, std::abs(p26[i] - p25[i]));
    }
    EXPECT_GT(largest, 1e-3 * e * max_abs(p25));
    RecordProperty("seed" + std::to_string(seed) + "_relative_pressure_difference",
                   std::to_string(largest / max_abs(p25)));
  }
}

}  // namespace
}  // namespace isph
