// Tests of src/isph/projections/step_workspace.hpp: the phases of one step that both
// projections share, each against its equation, on the tank of
// test_states.hpp.
#include "isph/projections/step_workspace.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "isph/pressure/ppe_source.hpp"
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

// Property: the F_ij the density pass of a search keeps (pair_F) are those
// of the pairs at these positions, bit for bit; the summation density of
// that pass, the PPE source of Eq. (25), the PPE matrix, the pressure
// gradient and the viscous term and continuity rate built from them are
// those built without them, bit for bit (the same function of the same
// r_ij); a move drops them and a search keeps them anew.
TEST(StepWorkspace, KeptPairFGiveTheBitsOfComputedOnes) {
  TankState a(4, 0.05);
  StepWorkspace wa(a.params, a.s, a.map);
  wa.search_and_density();
  wa.save_start_of_step();  // r_t for update_positions below
  wa.flag_free_surface();
  const NeighbourList& nl = wa.neighbours();
  const std::span<const Real> F = wa.pair_F();
  ASSERT_EQ(F.size(), nl.pair_count());
  for (std::size_t i = 0; i < a.s.size(); ++i) {
    for (auto k = static_cast<std::size_t>(nl.offset[i]); k < static_cast<std::size_t>(nl.offset[i + 1]); ++k) {
      const auto j = static_cast<std::size_t>(nl.index[k]);
      const Real dx = a.s.x[i] - a.s.x[j], dy = a.s.y[i] - a.s.y[j];
      ASSERT_EQ(F[k], wa.kernel().dWdr_over_r(std::sqrt(dx * dx + dy * dy))) << "pair " << k;
    }
  }
  const std::size_t n = a.s.size();
  std::vector<Real> rho(n);
  density_summation(a.s, nl, wa.kernel(), rho);  // without keeping
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(rho[i], wa.summation_density()[i]) << "particle " << i;
  std::vector<Real> kept(n), computed(n), kept_y(n), computed_y(n), rate_kept(n), rate_computed(n);
  ppe_source_velocity_divergence(a.s, nl, wa.kernel(), a.s.vx, a.s.vy, kDt, kept, F);
  ppe_source_velocity_divergence(a.s, nl, wa.kernel(), a.s.vx, a.s.vy, kDt, computed);
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(kept[i], computed[i]) << "source, particle " << i;
  viscous_acceleration_and_continuity_rate(a.s, nl, wa.kernel(), a.params.fluid.mu, a.params.eta(), kept, kept_y,
                                           true, rate_kept, F);
  viscous_acceleration_and_continuity_rate(a.s, nl, wa.kernel(), a.params.fluid.mu, a.params.eta(), computed,
                                           computed_y, true, rate_computed);
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(kept[i], computed[i]) << "viscous x, particle " << i;
    ASSERT_EQ(kept_y[i], computed_y[i]) << "viscous y, particle " << i;
    ASSERT_EQ(rate_kept[i], rate_computed[i]) << "rate, particle " << i;
  }
  DivergenceFreeProjection::build_source(wa, kDt);
  (void)wa.solve_pressure();  // the matrix with the kept F
  PressurePoissonSolver ppe;
  ppe.assemble(a.s, nl, wa.kernel(), a.params.eta(), a.map, a.params.ppe, a.params.dx);  // computed
  const auto& A = wa.ppe().matrix();
  const auto& B = ppe.matrix();
  ASSERT_EQ(A.nonZeros(), B.nonZeros());
  for (Eigen::Index k = 0; k < A.nonZeros(); ++k) ASSERT_EQ(A.valuePtr()[k], B.valuePtr()[k]) << "entry " << k;
  pressure_gradient_with_walls(a.s, nl, wa.kernel(), a.map, kept, kept_y, F);
  pressure_gradient_with_walls(a.s, nl, wa.kernel(), a.map, computed, computed_y);
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(kept[i], computed[i]) << "grad P x, particle " << i;
    ASSERT_EQ(kept_y[i], computed_y[i]) << "grad P y, particle " << i;
  }
  wa.correct_velocity(kDt);
  EXPECT_FALSE(wa.pair_F().empty());
  wa.update_positions(kDt);
  EXPECT_TRUE(wa.pair_F().empty());
  wa.search_and_density();  // kept again at the new positions
  EXPECT_EQ(wa.pair_F().size(), wa.neighbours().pair_count());
  wa.predict_positions(StepWorkspace::PredictWith::StartVelocity, kDt);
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
  std::vector<Real> fx(t.s.size(), 0.0), fy(t.s.size(), 0.0), div(t.s.size()), rate(t.s.size());
  EXPECT_THROW(divergence_difference(t.s, ws.neighbours(), ws.kernel(), fx, fy, div, wrong), std::logic_error);
  EXPECT_THROW(viscous_acceleration_and_continuity_rate(t.s, ws.neighbours(), ws.kernel(), t.params.fluid.mu,
                                                        t.params.eta(), fx, fy, true, rate, wrong),
               std::logic_error);
  // The writer refuses an array not of this list's length (it would write past it).
  std::vector<Real> rho(t.s.size()), short_F(wrong.size() - 2);
  EXPECT_THROW(density_summation(t.s, ws.neighbours(), ws.kernel(), rho, short_F), std::logic_error);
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
