// Tests of src/isph/projections/step_workspace.hpp: the phases of one step that both
// projections share, each against its equation, on the tank of
// test_states.hpp.
#include "isph/projections/step_workspace.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "isph/projections/projection_divergence_free.hpp"
#include "isph/sph/sph_operators.hpp"
#include "test_states.hpp"

namespace isph {
namespace {

using testing::TankState;

constexpr Real kDt = 1e-3;

// Property: Eqs. (10)-(11) at rest: with V_t = 0 the viscous term vanishes
// and no fluid particle is within the repulsion's reach (r0 = 0.5 dx of
// the wall lines; the nearest fluid row is 1 dx away), so V* = g dt for
// every fluid particle, exactly: g points down (-9.81 m/s^2 in y).
TEST(StepWorkspace, PredictedVelocityAtRestIsGravityEq10Eq11) {
  TankState t(1, 0.0);
  for (std::size_t i = 0; i < t.s.size(); ++i) t.s.vx[i] = t.s.vy[i] = 0.0;
  StepWorkspace ws(t.params, t.s, t.map);
  ws.search_and_density();
  ws.body_and_viscous_acceleration(kDt);
  ws.save_start_of_step();
  ws.predict_velocity(kDt);
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < t.s.size(); ++i) {
    if (t.s.kind[i] != ParticleKind::Fluid) continue;
    ++fluid;
    EXPECT_EQ(t.s.vx[i], 0.0);
    EXPECT_EQ(t.s.vy[i], -9.81 * kDt);
  }
  EXPECT_EQ(fluid, 280U);
}

// Property: the F_ij the PPE source of Eq. (25) keeps (pair_F) are those
// of the pairs at these positions, bit for bit, and the PPE matrix and the
// corrected velocities built from them are those built without them, bit
// for bit (the same function of the same r_ij); a search or a move drops
// them. The second workspace drops them by searching again after the
// source: the same positions, so the same list and densities.
TEST(StepWorkspace, KeptPairFGiveTheBitsOfComputedOnes) {
  TankState a(4, 0.05), b(4, 0.05);
  StepWorkspace wa(a.params, a.s, a.map), wb(b.params, b.s, b.map);
  for (StepWorkspace* w : {&wa, &wb}) {
    w->search_and_density();
    w->save_start_of_step();  // r_t for update_positions below
    w->flag_free_surface();
    EXPECT_TRUE(w->pair_F().empty());
    DivergenceFreeProjection::build_source(*w, kDt);
  }
  const NeighbourList& nl = wa.neighbours();
  ASSERT_EQ(wa.pair_F().size(), nl.pair_count());
  for (std::size_t i = 0; i < a.s.size(); ++i) {
    for (auto k = static_cast<std::size_t>(nl.offset[i]); k < static_cast<std::size_t>(nl.offset[i + 1]); ++k) {
      const auto j = static_cast<std::size_t>(nl.index[k]);
      const Real dx = a.s.x[i] - a.s.x[j], dy = a.s.y[i] - a.s.y[j];
      ASSERT_EQ(wa.pair_F()[k], wa.kernel().dWdr_over_r(std::sqrt(dx * dx + dy * dy))) << "pair " << k;
    }
  }
  wb.search_and_density();
  wb.flag_free_surface();
  EXPECT_TRUE(wb.pair_F().empty());
  (void)wa.solve_pressure();
  (void)wb.solve_pressure();
  const auto& A = wa.ppe().matrix();
  const auto& B = wb.ppe().matrix();
  ASSERT_EQ(A.nonZeros(), B.nonZeros());
  for (Eigen::Index k = 0; k < A.nonZeros(); ++k) ASSERT_EQ(A.valuePtr()[k], B.valuePtr()[k]) << "entry " << k;
  wa.correct_velocity(kDt);
  wb.correct_velocity(kDt);
  for (std::size_t i = 0; i < a.s.size(); ++i) {
    ASSERT_EQ(a.s.p[i], b.s.p[i]) << "particle " << i;
    ASSERT_EQ(a.s.vx[i], b.s.vx[i]) << "particle " << i;
    ASSERT_EQ(a.s.vy[i], b.s.vy[i]) << "particle " << i;
  }
  EXPECT_FALSE(wa.pair_F().empty());
  wa.update_positions(kDt);
  EXPECT_TRUE(wa.pair_F().empty());
  DivergenceFreeProjection::build_source(wa, kDt);  // kept again, then a search drops them
  EXPECT_FALSE(wa.pair_F().empty());
  wa.search_and_density();
  EXPECT_TRUE(wa.pair_F().empty());
}

// Property: F_ij of another list are refused, naming the call.
TEST(StepWorkspace, PairFOfAnotherListAreRefused) {
  TankState t(1, 0.0);
  StepWorkspace ws(t.params, t.s, t.map);
  ws.search_and_density();
  ws.flag_free_surface();
  const std::vector<Real> wrong(ws.neighbours().pair_count() + 1, 1.0);
  PressurePoissonSolver ppe;
  EXPECT_THROW(ppe.assemble(t.s, ws.neighbours(), ws.kernel(), t.params.eta(), t.map, t.params.ppe, t.params.dx,
                            wrong),
               std::logic_error);
  std::vector<Real> gx(t.s.size()), gy(t.s.size());
  EXPECT_THROW(pressure_gradient_with_walls(t.s, ws.neighbours(), ws.kernel(), t.map, gx, gy, wrong),
               std::logic_error);
  // The writer refuses an array not of this list's length (it would write past it).
  std::vector<Real> fx(t.s.size(), 0.0), fy(t.s.size(), 0.0), div(t.s.size()), short_F(wrong.size() - 2);
  EXPECT_THROW(divergence_difference(t.s, ws.neighbours(), ws.kernel(), fx, fy, div, short_F),
               std::logic_error);
  // Kept without a fill, or with a search between the fill and the keep: nothing kept.
  ws.pair_F_kept();
  EXPECT_TRUE(ws.pair_F().empty());
  (void)ws.pair_F_to_fill();
  ws.search_and_density();
  ws.pair_F_kept();
  EXPECT_TRUE(ws.pair_F().empty());
}

// Property: §3.5's doubled pressure gradient at the surface: from the same
// V* and P, V_{t+1} - V* with surface_gradient_factor 2 is twice that with
// factor 1 at surface particles (to round-off, 1e-12 of the change) and
// the same elsewhere; and the surface change is not zero (the top row
// sees the pressure of the rows below).
TEST(StepWorkspace, SurfaceGradientFactorScalesTheSurfaceCorrectionOnlySec35) {
  TankState t(1, 0.0);
  StepWorkspace ws(t.params, t.s, t.map);
  ws.search_and_density();
  ws.flag_free_surface();
  DivergenceFreeProjection::build_source(ws, kDt);
  (void)ws.solve_pressure();
  const std::vector<Real> vx_star = t.s.vx, vy_star = t.s.vy;
  std::vector<Real> dvx[2], dvy[2];
  for (const int k : {0, 1}) {
    t.s.vx = vx_star;
    t.s.vy = vy_star;
    t.params.surface_gradient_factor = k == 0 ? 1.0 : 2.0;  // the workspace reads the parameters by reference
    ws.correct_velocity(kDt);
    for (std::size_t i = 0; i < t.s.size(); ++i) {
      dvx[k].push_back(t.s.vx[i] - vx_star[i]);
      dvy[k].push_back(t.s.vy[i] - vy_star[i]);
    }
  }
  Real surface_change = 0;
  std::size_t surface = 0;
  for (std::size_t i = 0; i < t.s.size(); ++i) {
    if (t.s.kind[i] != ParticleKind::Fluid) continue;
    const Real scale = t.s.free_surface[i] ? 2.0 : 1.0;
    const Real tol = 1e-12 * (std::abs(dvx[1][i]) + std::abs(dvy[1][i]));
    EXPECT_NEAR(dvx[1][i], scale * dvx[0][i], tol);
    EXPECT_NEAR(dvy[1][i], scale * dvy[0][i], tol);
    if (t.s.free_surface[i]) {
      ++surface;
      surface_change = std::max(surface_change, std::abs(dvy[0][i]));
    }
  }
  EXPECT_EQ(surface, 20U);
  EXPECT_GT(surface_change, 0.1 * 9.81 * kDt);
}

// Property: Eqs. (15), (23): r_{t+1} = r_t + (V_t + V_{t+1}) dt / 2, the
// trapezoid of the start and end velocities, for fluid particles; wall and
// dummy particles stay where they are. Checked with V_t and V_{t+1} chosen
// independently per particle (1e-15 m: round-off of coordinates of 0.07 m).
TEST(StepWorkspace, PositionUpdateIsTheTrapezoidOfStartAndEndVelocityEq15Eq23) {
  TankState t(2, testing::kMaxSurfaceJitter);
  StepWorkspace ws(t.params, t.s, t.map);
  const std::vector<Real> x_t = t.s.x, y_t = t.s.y, vx_t = t.s.vx, vy_t = t.s.vy;
  ws.save_start_of_step();
  for (std::size_t i = 0; i < t.s.size(); ++i) {  // V_{t+1}: another field
    t.s.vx[i] = 0.3 * std::cos(100.0 * t.s.y[i]);
    t.s.vy[i] = -0.2 * std::sin(100.0 * t.s.x[i]);
  }
  ws.update_positions(kDt);
  for (std::size_t i = 0; i < t.s.size(); ++i) {
    if (t.s.kind[i] != ParticleKind::Fluid) {
      EXPECT_EQ(t.s.x[i], x_t[i]);
      EXPECT_EQ(t.s.y[i], y_t[i]);
      continue;
    }
    EXPECT_NEAR(t.s.x[i], x_t[i] + 0.5 * (vx_t[i] + t.s.vx[i]) * kDt, 1e-15);
    EXPECT_NEAR(t.s.y[i], y_t[i] + 0.5 * (vy_t[i] + t.s.vy[i]) * kDt, 1e-15);
  }
}

}  // namespace
}  // namespace isph
