// Tests of src/isph/projections/particle_shifting.hpp (an extension, not the paper's):
// the shifts of [Lind2012] and [Xu2009] on manufactured lattices, the wall
// and the cap, the velocity correction, and that `none` leaves the step of
// the paper as it was.
#include "isph/projections/particle_shifting.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "isph/boundaries/geometry.hpp"
#include "isph/projections/projection_density_invariant.hpp"
#include "isph/projections/projection_divergence_free.hpp"
#include "isph/simulation/simulation.hpp"
#include "test_states.hpp"

namespace isph {
namespace {

constexpr Real kDx = 0.0035, kRho0 = 1000.0, kDt = 1e-3;

// A block of n x n fluid particles on the lattice of spacing dx, at rest
// but for a uniform speed u in x (the Fickian coefficient scales with |v|).
struct Block {
  ParticleSet s;
  NeighbourList nl;
  CubicSplineKernel2D kernel{1.2 * kDx};
  int n;
  Block(int n_, Real u) : n(n_) {
    for (int b = 0; b < n; ++b) {
      for (int a = 0; a < n; ++a) {
        const Index i = s.add(a * kDx, b * kDx, kRho0 * kDx * kDx, kRho0, ParticleKind::Fluid);
        s.vx[i] = u;
      }
    }
  }
  [[nodiscard]] std::size_t at(int a, int b) const { return static_cast<std::size_t>(b * n + a); }
  void search() { find_neighbours_all_pairs(s.x, s.y, kernel.support_radius(), nl); }
};

ShiftingParameters lind() {
  ShiftingParameters p;
  p.method = ShiftingMethod::Lind2012;
  return p;
}
ShiftingParameters xu() {
  ShiftingParameters p;
  p.method = ShiftingMethod::Xu2009;
  return p;
}

// Property: on a uniform lattice the interior (3 rows from the edges, the
// support is 2.4 dx) has grad C = 0 and both shifts are zero, to rounding
// (1e-12 of the scale of one neighbour's term, V |grad W| ~ 1/h).
TEST(ParticleShifting, UniformInteriorLatticeIsNotShifted) {
  Block b(12, 1.0);
  b.search();
  const std::size_t n = b.s.size();
  std::vector<Real> gx(n), gy(n), c(n), lx(n), ly(n), xx(n), xy(n);
  concentration(b.s, b.nl, b.kernel, c);
  concentration_gradient(b.s, b.nl, b.kernel, 0.2, kDx, gx, gy);
  fickian_shift_lind2012(b.s, b.nl, b.kernel, lind(), kDx, kDt, lx, ly);
  simple_shift_xu2009(b.s, b.nl, xu(), kDt, xx, xy);
  for (int y = 3; y < b.n - 3; ++y) {
    for (int x = 3; x < b.n - 3; ++x) {
      const std::size_t i = b.at(x, y);
      EXPECT_NEAR(c[i], 1.0, 0.01) << "C of a full lattice support is 1 (to the lattice moment)";
      EXPECT_NEAR(gx[i], 0.0, 1e-12 / kDx);
      EXPECT_NEAR(gy[i], 0.0, 1e-12 / kDx);
      EXPECT_NEAR(lx[i], 0.0, 1e-15 * kDx);
      EXPECT_NEAR(ly[i], 0.0, 1e-15 * kDx);
      EXPECT_NEAR(xx[i], 0.0, 1e-15 * kDx);
      EXPECT_NEAR(xy[i], 0.0, 1e-15 * kDx);
    }
  }
}

// Property: a particle with its neighbours crowded on one side (the columns
// right of it squeezed to 0.8 dx) sits in a concentration gradient pointing
// right; both shifts move it left, down the gradient, away from the crowd,
// and by nearly nothing along y.
TEST(ParticleShifting, ShiftPointsDownTheConcentrationGradient) {
  Block b(12, 1.0);
  const int mid = 6;
  const Real x_mid = mid * kDx;
  for (std::size_t i = 0; i < b.s.size(); ++i) {
    if (b.s.x[i] > x_mid) b.s.x[i] = x_mid + 0.8 * (b.s.x[i] - x_mid);
  }
  b.search();
  const std::size_t n = b.s.size(), i = b.at(mid, mid);
  std::vector<Real> gx(n), gy(n), lx(n), ly(n), xx(n), xy(n);
  concentration_gradient(b.s, b.nl, b.kernel, 0.2, kDx, gx, gy);
  fickian_shift_lind2012(b.s, b.nl, b.kernel, lind(), kDx, kDt, lx, ly);
  simple_shift_xu2009(b.s, b.nl, xu(), kDt, xx, xy);
  EXPECT_GT(gx[i], 0.0) << "C grows towards the crowd";
  EXPECT_LT(lx[i], 0.0);
  EXPECT_LT(xx[i], 0.0);
  EXPECT_LT(std::abs(ly[i]), 1e-9 * std::abs(lx[i]));
  EXPECT_LT(std::abs(xy[i]), 1e-9 * std::abs(xx[i]));
  // (S1) scales with |v|: at rest, no Fickian shift.
  for (std::size_t k = 0; k < n; ++k) b.s.vx[k] = 0.0;
  fickian_shift_lind2012(b.s, b.nl, b.kernel, lind(), kDx, kDt, lx, ly);
  EXPECT_EQ(lx[i], 0.0);
  EXPECT_EQ(ly[i], 0.0);
}

// Property: (S3): a surface particle keeps only the tangential part of
// its Fickian shift (normal from the plain gradient of C): with a close
// neighbour along the surface its shift is along the surface, away from
// that neighbour, with no normal part (1e-9 of it); without the tensile
// term (R = 0) it is zero. Xu's shift is zero at the surface. The particle
// below gets its full shift.
TEST(ParticleShifting, SurfaceParticlesKeepOnlyTheTangentialPart) {
  Block b(12, 1.0);
  const int mid = 6, top = b.n - 1;
  b.s.x[b.at(mid + 1, top)] -= 0.3 * kDx;  // a neighbour along the surface, close
  b.search();
  const std::size_t n = b.s.size(), i = b.at(mid, top), below = b.at(mid, top - 1);
  for (int a = 0; a < b.n; ++a) b.s.free_surface[b.at(a, top)] = 1;
  std::vector<Real> nx(n), ny(n), lx(n), ly(n), xx(n), xy(n);
  concentration_gradient(b.s, b.nl, b.kernel, 0.0, kDx, nx, ny);
  fickian_shift_lind2012(b.s, b.nl, b.kernel, lind(), kDx, kDt, lx, ly);
  const Real g = std::hypot(nx[i], ny[i]);
  const Real normal = (lx[i] * -nx[i] + ly[i] * -ny[i]) / g;
  const Real length = std::hypot(lx[i], ly[i]);
  EXPECT_GT(length, 0.0);
  EXPECT_LT(std::abs(normal), 1e-9 * length);
  EXPECT_LT(lx[i], 0.0) << "away from the close neighbour on the right";
  // The interior particle below: the full shift, with a normal part.
  EXPECT_GT(std::abs(ly[below]), 0.0);

  ShiftingParameters plain = lind();
  plain.tensile_R = 0.0;
  fickian_shift_lind2012(b.s, b.nl, b.kernel, plain, kDx, kDt, lx, ly);
  EXPECT_NEAR(lx[i], 0.0, 1e-15 * kDx);
  EXPECT_NEAR(ly[i], 0.0, 1e-15 * kDx);

  simple_shift_xu2009(b.s, b.nl, xu(), kDt, xx, xy);
  EXPECT_EQ(xx[i], 0.0);
  EXPECT_EQ(xy[i], 0.0);
  EXPECT_NE(xx[below], 0.0);
}

// Property: apply_shift caps a shift at max_over_dx dx, makes none that
// would bring a particle within 0.5 dx of a solid's face (nearer than it
// was), moves only fluid particles, and reports what it did.
TEST(ParticleShifting, ShiftsAreCappedAndNeverEnterTheWallLayer) {
  ParticleSet s;
  const Real m = kRho0 * kDx * kDx;
  s.add(0.0, 0.55 * kDx, m, kRho0, ParticleKind::Fluid);  // 0.55 dx above the bed's face
  s.add(5 * kDx, 5 * kDx, m, kRho0, ParticleKind::Fluid);  // far from it
  s.add(0.0, 0.0, m, kRho0, ParticleKind::Wall);
  BoundaryMap map;
  map.dx = kDx;
  map.solids_m.push_back({-10 * kDx, -3 * kDx, 10 * kDx, 0.0});  // the bed, face at y = 0
  NeighbourList nl;
  const CubicSplineKernel2D kernel(1.2 * kDx);
  find_neighbours_all_pairs(s.x, s.y, kernel.support_radius(), nl);
  ShiftingParameters p = lind();
  std::vector<Real> sx = {0.0, 0.5 * kDx, 0.1 * kDx}, sy = {-0.08 * kDx, 0.0, 0.1 * kDx};
  const ShiftSummary r = apply_shift(s, nl, kernel, map, p, kDx, sx, sy);
  EXPECT_EQ(r.held_at_walls, 1U);
  EXPECT_EQ(r.capped, 1U);
  EXPECT_EQ(r.shifted, 1U);
  EXPECT_DOUBLE_EQ(s.y[0], 0.55 * kDx) << "not into the wall layer (0.47 dx)";
  EXPECT_NEAR(s.x[1], 5.1 * kDx, 1e-15);
  EXPECT_NEAR(r.max_over_dx, 0.1, 1e-12);
  EXPECT_EQ(s.x[2], 0.0) << "a wall particle never moves";
  // Away from the wall is allowed even inside the layer.
  s.y[0] = 0.4 * kDx;
  sx = {0.0, 0.0, 0.0};
  sy = {0.05 * kDx, 0.0, 0.0};
  (void)apply_shift(s, nl, kernel, map, p, kDx, sx, sy);
  EXPECT_NEAR(s.y[0], 0.45 * kDx, 1e-15);
}

// Property: [Xu2009, Eq. (34)]: the velocity of a shifted interior
// particle follows the field to first order: in a linear shear
// v = (k y, 0) a shift dy changes vx by k dy (to the lattice moment of
// the gradient, 2 %).
TEST(ParticleShifting, VelocityFollowsTheShiftByTheTaylorTerm) {
  Block b(12, 0.0);
  const Real k = 10.0;
  for (std::size_t i = 0; i < b.s.size(); ++i) b.s.vx[i] = k * b.s.y[i];
  b.search();
  const std::size_t i = b.at(6, 6);
  std::vector<Real> sx(b.s.size(), 0.0), sy(b.s.size(), 0.0);
  sy[i] = 0.05 * kDx;
  const Real before = b.s.vx[i];
  BoundaryMap map;
  map.dx = kDx;
  (void)apply_shift(b.s, b.nl, b.kernel, map, lind(), kDx, sx, sy);
  EXPECT_NEAR(b.s.vx[i] - before, k * 0.05 * kDx, 0.02 * k * 0.05 * kDx);
  EXPECT_NEAR(b.s.vy[i], 0.0, 1e-15);
}

// Property: with shifting `none` the projections are the paper's: the same
// phase table (the same object), and a Simulation's steps are bit for bit
// the steps of the plain projection run on a workspace by hand. With a
// method, the table is the paper's with the shift inserted just before the
// last phase (the state at r_{t+1}), and the paper's own table is unchanged.
TEST(ParticleShifting, NoneLeavesTheStepOfThePaperBitIdentical) {
  for (const char* name : {"divergence_free", "density_invariant"}) {
    const auto plain = make_projection(name);
    const auto none = make_projection(name, ShiftingMethod::None);
    const auto shifted = make_projection(name, ShiftingMethod::Lind2012);
    EXPECT_EQ(plain->phases().data(), none->phases().data()) << name;
    ASSERT_EQ(shifted->phases().size(), plain->phases().size() + 1) << name;
    const auto ps = plain->phases(), ss = shifted->phases();
    for (std::size_t k = 0; k + 1 < ps.size(); ++k) EXPECT_EQ(ss[k].action, ps[k].action);
    EXPECT_EQ(ss[ss.size() - 2].action, shifting_phase::kLind2012.action);
    EXPECT_EQ(ss.back().action, shared_phase::kStateAtNew.action);
    EXPECT_EQ(shifted->name(), plain->name());
  }

  IsphParameters p;  // shifting none by default
  ASSERT_EQ(p.shifting.method, ShiftingMethod::None);
  const LatticeGeometry g = tank_geometry(0.035, 0.028, 0.04, p.dx);
  ParticleSet s;
  BoundaryMap map = lay_particles(g, p.fluid, s);
  for (std::size_t i = 0; i < s.size(); ++i) {  // some motion, so that the steps do something
    if (s.kind[i] == ParticleKind::Fluid) s.vx[i] = 0.05 * std::sin(300.0 * s.y[i]);
  }
  ParticleSet by_hand = s;
  Simulation sim(s, map, p, flow_box_m(g));
  StepWorkspace ws(p, by_hand, map);
  ws.search_and_density();
  ws.flag_free_surface();
  const DivergenceFreeProjection paper;
  for (int step = 0; step < 3; ++step) {
    (void)sim.step();
    StepReport r;
    paper.advance(ws, p.time.dt_fixed, r);
  }
  EXPECT_EQ(sim.particles().x, by_hand.x);
  EXPECT_EQ(sim.particles().y, by_hand.y);
  EXPECT_EQ(sim.particles().vx, by_hand.vx);
  EXPECT_EQ(sim.particles().vy, by_hand.vy);
  EXPECT_EQ(sim.particles().p, by_hand.p);
}

// Property: a step with lind_2012 on the tank of test_states.hpp (moving,
// jittered) moves fluid particles by at most the cap, reports it, and
// leaves wall and dummy particles where they were.
TEST(ParticleShifting, AShiftedStepMovesOnlyFluidWithinTheCap) {
  testing::TankState t(3, 0.1);
  t.params.shifting.method = ShiftingMethod::Lind2012;
  t.params.shifting.lind_A = 100.0;  // large, so that the cap is reached
  const std::vector<Real> x0 = t.s.x;
  StepWorkspace ws(t.params, t.s, t.map);
  ws.search_and_density();
  ws.flag_free_surface();
  const auto projection = make_projection("divergence_free", ShiftingMethod::Lind2012);
  StepReport r;
  projection->advance(ws, kDt, r);
  EXPECT_GT(r.shift.shifted, 0U);
  EXPECT_GT(r.shift.capped, 0U);
  EXPECT_LE(r.shift.max_over_dx, t.params.shifting.max_over_dx * (1 + 1e-12));
  for (std::size_t i = 0; i < t.s.size(); ++i) {
    if (t.s.kind[i] != ParticleKind::Fluid) {
      EXPECT_EQ(t.s.x[i], x0[i]);
    }
  }
}

}  // namespace
}  // namespace isph
