// Tests of src/isph/pressure/poisson_solver.hpp: assembly and solution of the PPE.
#include "isph/pressure/poisson_solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "isph/projections/projection_divergence_free.hpp"
#include "test_states.hpp"

namespace isph {
namespace {

using testing::TankState;

// Build the PPE of a tank state in a workspace, with projection 1's source.
struct Prepared {
  TankState t;
  StepWorkspace ws;
  explicit Prepared(unsigned seed = 1, Real jitter = 0.0) : t(seed, jitter), ws(t.params, t.s, t.map) {
    ws.search_and_density();
    ws.flag_free_surface();
    DivergenceFreeProjection::build_source(ws, t.params.time.dt_fixed);
  }
};

// Property (the sign test): water at rest under gravity, V* = g dt. At
// every fluid particle below the top row (the surface, P = 0), at depth
// d = y_top - y, the solved pressure
// - is positive and rises with depth down every column;
// - has a least-squares slope dP/dd in [0.8, 1.05] rho0 g (measured 0.923:
//   the first projection from rest is not yet hydrostatic; the bound is
//   there to catch a wrong sign, a factor 2 or a missing rho, not to grade
//   accuracy);
// - falls short of the hydrostatic rho0 g d by at most a head of 3 dx and
//   is nowhere above it (measured: short by 0.12 dx to 1.59 dx, the most
//   in the bottom fluid row; 2.1 dx at the bed wall, 2.4 dx in the 43-row
//   tank of §6.1; the shortfall is made up over the next steps,
//   verification/hydrostatic_tank.cpp).
// Particles are found by their rank in height within their column, not
// by coordinates, and the whole test runs at three lattice origins
// (code-review.md T1: a shift of dx/2 had made the coordinate match find
// nothing), counting the 20 x 13 particles it checks.
TEST(PressurePoisson, TankAtRestHasPressureRisingWithDepthSec4) {
  for (const Vec2 shift : {Vec2{0.0, 0.0}, Vec2{0.5, 0.5}, Vec2{0.37, -0.61}}) {
    TankState t(1, 0.0);
    const Real dx = t.params.dx, rho_g = t.params.fluid.rho0 * 9.81;
    SCOPED_TRACE("lattice origin shifted by (" + std::to_string(shift.x) + ", " + std::to_string(shift.y) + ") dx");
    for (std::size_t i = 0; i < t.s.size(); ++i) {
      t.s.x[i] += shift.x * dx;
      t.s.y[i] += shift.y * dx;
      if (t.s.kind[i] == ParticleKind::Fluid) {  // at rest: V* = g dt exactly
        t.s.vx[i] = 0.0;
        t.s.vy[i] = t.params.fluid.g.y * t.params.time.dt_fixed;
      }
    }
    StepWorkspace ws(t.params, t.s, t.map);
    ws.search_and_density();
    ws.flag_free_surface();
    DivergenceFreeProjection::build_source(ws, t.params.time.dt_fixed);
    (void)ws.solve_pressure();  // throws unless converged to the tolerance
    Real x_min = 1e9, y_top = -1e9;
    for (std::size_t i = 0; i < t.s.size(); ++i) {
      if (t.s.kind[i] != ParticleKind::Fluid) continue;
      x_min = std::min(x_min, t.s.x[i]);
      y_top = std::max(y_top, t.s.y[i]);
    }
    std::map<long, std::vector<std::pair<Real, Real>>> columns;  // column -> (depth, P), below the top row
    for (std::size_t i = 0; i < t.s.size(); ++i) {
      const Real depth = y_top - t.s.y[i];
      if (t.s.kind[i] != ParticleKind::Fluid || depth < 0.5 * dx) continue;
      columns[std::lround((t.s.x[i] - x_min) / dx)].emplace_back(depth, t.s.p[i]);
    }
    std::size_t checked = 0;
    Real sd = 0, sp = 0, sdd = 0, sdp = 0, worst_short = -1e9, worst_over = -1e9;
    for (auto& [col, points] : columns) {
      std::sort(points.begin(), points.end());
      Real previous = 0.0;  // the surface's P
      for (const auto& [depth, p] : points) {
        EXPECT_GT(p, previous) << "column " << col << " depth " << depth / dx << " dx";
        worst_short = std::max(worst_short, (rho_g * depth - p) / (rho_g * dx));
        worst_over = std::max(worst_over, (p - rho_g * depth) / (rho_g * dx));
        previous = p;
        sd += depth, sp += p, sdd += depth * depth, sdp += depth * p;
        ++checked;
      }
    }
    ASSERT_EQ(checked, 20U * 13U);
    const Real n = static_cast<Real>(checked);
    const Real slope = (sdp - sd * sp / n) / (sdd - sd * sd / n) / rho_g;
    EXPECT_GT(slope, 0.8);
    EXPECT_LT(slope, 1.05);
    EXPECT_LT(worst_short, 3.0);
    EXPECT_LT(worst_over, 0.0);
    const std::string origin = std::to_string(static_cast<int>(100 * shift.x)) + "_" +
                               std::to_string(static_cast<int>(100 * shift.y));
    RecordProperty("slope_over_rho0_g_origin_" + origin, std::to_string(slope));
    RecordProperty("largest_shortfall_dx_origin_" + origin, std::to_string(worst_short));
    RecordProperty("largest_excess_dx_origin_" + origin, std::to_string(worst_over));
  }
}

// Property: the assembled matrix (-A) has a positive diagonal that dominates
// its row (diagonal >= sum of |off-diagonal|, strictly in rows that touch the
// free surface): the discrete Laplacian with Dirichlet and Neumann rows.
TEST(PressurePoisson, MatrixIsDiagonallyDominantSec4) {
  Prepared p(2, testing::kMaxSurfaceJitter);
  (void)p.ws.solve_pressure();
  const auto& A = p.ws.ppe().matrix();
  ASSERT_GT(A.rows(), 0);
  for (int r = 0; r < A.rows(); ++r) {
    Real diag = 0, off = 0;
    for (PressurePoissonSolver::Matrix::InnerIterator it(A, r); it; ++it) {
      if (it.col() == r) diag = it.value();
      else off += std::abs(it.value());
      if (it.col() != r) {
        EXPECT_LE(it.value(), 0.0);
      }
    }
    EXPECT_GT(diag, 0.0);
    EXPECT_GE(diag, off * (1 - 1e-12));
  }
}

// Property: a group of unknowns with no free-surface neighbour (here: every
// particle declared interior) has no unique pressure, and assembly refuses
// it with a message that says so, instead of adding noise.
TEST(PressurePoisson, RefusesSingularSystemSec4) {
  Prepared p;
  std::fill(p.t.s.free_surface.begin(), p.t.s.free_surface.end(), 0);
  try {
    (void)p.ws.solve_pressure();
    FAIL() << "a PPE without Dirichlet anchor was solved";
  } catch (const PpeError& e) {
    EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("solver.unanchored_groups"), std::string::npos) << e.what();
  }
}

// Property: with solver.unanchored_groups = atmospheric, the same unanchored
// system (every particle declared interior: one group, no anchor) is solved
// with the air's pressure, P = 0 exactly, at every unknown, and the report
// counts every unknown as set so; at both preconditioners (jacobi keeps the
// unknowns alone, amg the stable numbering).
TEST(PressurePoisson, AtmosphericGroupsTakeTheAirsPressureSec4) {
  for (const PpePreconditioner pre : {PpePreconditioner::Diagonal, PpePreconditioner::Multigrid}) {
    Prepared p;
    p.t.params.ppe.preconditioner = pre;
    p.t.params.ppe.unanchored_groups = UnanchoredGroups::Atmospheric;
    std::fill(p.t.s.free_surface.begin(), p.t.s.free_surface.end(), 0);
    const PpeReport r = p.ws.solve_pressure();
    EXPECT_GT(r.unknowns, 0u);
    EXPECT_EQ(r.atmospheric, r.unknowns);
    for (std::size_t i = 0; i < p.t.s.size(); ++i) EXPECT_EQ(p.t.s.p[i], 0.0) << "particle " << i;
  }
}

// Property: where every group has its anchor (the normal tank), the
// atmospheric choice changes nothing: the same pressures, to the bit, and
// no particle counted.
TEST(PressurePoisson, AtmosphericChoiceIsInertWhenEveryGroupIsAnchoredSec4) {
  Prepared fail(2, testing::kMaxSurfaceJitter), air(2, testing::kMaxSurfaceJitter);
  air.t.params.ppe.unanchored_groups = UnanchoredGroups::Atmospheric;
  const PpeReport rf = fail.ws.solve_pressure();
  const PpeReport ra = air.ws.solve_pressure();
  EXPECT_EQ(ra.atmospheric, 0u);
  EXPECT_EQ(rf.iterations, ra.iterations);
  ASSERT_EQ(fail.t.s.p.size(), air.t.s.p.size());
  for (std::size_t i = 0; i < fail.t.s.size(); ++i) EXPECT_EQ(fail.t.s.p[i], air.t.s.p[i]) << "particle " << i;
}

// Property: a solve that does not reach the tolerance stops with its
// iteration count and residual in the message.
TEST(PressurePoisson, ReportsNonConvergenceSec4) {
  for (const auto& [krylov, name] : {std::pair{PpeKrylov::Gmres, "GMRES"}, std::pair{PpeKrylov::Bicgstab, "BiCGSTAB"}}) {
    Prepared p(3, testing::kMaxSurfaceJitter);
    p.t.params.ppe.max_iterations = 2;
    p.t.params.ppe.krylov = krylov;
    try {
      (void)p.ws.solve_pressure();
      FAIL() << "an unconverged solve was accepted";
    } catch (const PpeError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("did not converge"), std::string::npos) << what;
      EXPECT_NE(what.find(std::string("after 2 ") + name + " iterations"), std::string::npos) << what;
    }
  }
}

// Property: the Jacobi and ILUT preconditioners give the same pressure, to
// 1e-7 of its largest value. Both stop at a relative residual of 1e-9 and
// the matrix's condition number is 351 (cond_2, measured, for the
// fixture's top-row surface), so the worst case is 7e-7; the two solves
// agree to 4.5e-10 (measured), and 1e-7 keeps 200 times that.
TEST(PressurePoisson, PreconditionersAgreeSec4) {
  Prepared a(4, testing::kMaxSurfaceJitter), b(4, testing::kMaxSurfaceJitter);
  b.t.params.ppe.preconditioner = PpePreconditioner::IncompleteLUT;
  const PpeReport ra = a.ws.solve_pressure(), rb = b.ws.solve_pressure();
  Real pmax = 0;
  for (const Real v : a.t.s.p) pmax = std::max(pmax, std::abs(v));
  Real largest = 0;
  for (std::size_t i = 0; i < a.t.s.size(); ++i) {
    EXPECT_NEAR(a.t.s.p[i], b.t.s.p[i], 1e-7 * pmax);
    largest = std::max(largest, std::abs(a.t.s.p[i] - b.t.s.p[i]));
  }
  std::ostringstream relative;
  relative << std::scientific << largest / pmax;
  RecordProperty("relative_pressure_difference", relative.str());
  RecordProperty("iterations_jacobi", ra.iterations);
  RecordProperty("iterations_ilut", rb.iterations);
}

// Property: the rule that sets the multigrid up anew. With the defaults
// (at most 10 solves, growth 2): a set-up whose first solve took 10
// iterations serves solves of up to 20 and is stale at 21; one of 1
// iteration serves up to 3 (the "2 more" floor) and is stale at 4; any is
// stale at its 10th solve. Growth 1.5, the rule before 2026-12-18 (the
// bits of its integer 3/2), is stale at 16 after 10 and at 17 after 11.
TEST(PressurePoisson, MultigridSetUpIsRenewedByItsRuleSec4) {
  PpeParameters p;
  EXPECT_EQ(p.amg_rebuild_steps, 10);
  EXPECT_EQ(p.amg_rebuild_growth, 2.0);
  EXPECT_FALSE(amg_set_up_is_stale(3, 10, 20, p));
  EXPECT_TRUE(amg_set_up_is_stale(3, 10, 21, p));
  EXPECT_FALSE(amg_set_up_is_stale(3, 1, 3, p));
  EXPECT_TRUE(amg_set_up_is_stale(3, 1, 4, p));
  EXPECT_FALSE(amg_set_up_is_stale(9, 10, 10, p));
  EXPECT_TRUE(amg_set_up_is_stale(10, 10, 10, p));
  p.amg_rebuild_growth = 1.5;
  EXPECT_FALSE(amg_set_up_is_stale(3, 10, 15, p));
  EXPECT_TRUE(amg_set_up_is_stale(3, 10, 16, p));
  EXPECT_FALSE(amg_set_up_is_stale(3, 11, 16, p));
  EXPECT_TRUE(amg_set_up_is_stale(3, 11, 17, p));
  for (int fresh = 0; fresh < 200; ++fresh) {  // the integer rule of before, to the iteration
    for (int last = 0; last < 400; ++last) {
      ASSERT_EQ(amg_set_up_is_stale(3, fresh, last, p), last > std::max(fresh * 3 / 2, fresh + 2))
          << fresh << " " << last;
    }
  }
}

}  // namespace
}  // namespace isph
