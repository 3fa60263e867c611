// Tests of src/isph/boundaries/free_surface_pressure.hpp: the air_ghost condition (E-13).
#include "isph/boundaries/free_surface_pressure.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "isph/boundaries/geometry.hpp"
#include "isph/pressure/poisson_solver.hpp"
#include "isph/sph/sph_operators.hpp"

namespace isph {
namespace {

constexpr Real kDx = 0.0035;

struct Tank {
  ParticleSet s;
  BoundaryMap map;
  NeighbourList nl;
  CubicSplineKernel2D kernel{1.2 * kDx};
  Real eta = 0.1 * 1.2 * kDx;
  Tank() {
    map = lay_particles(tank_geometry(12 * kDx, 9 * kDx, 14 * kDx, kDx), FluidProperties{}, s);
    CellLinkedList cells(kernel.support_radius());
    cells.build(s.x, s.y);
    cells.find_neighbours(s.x, s.y, nl);
  }
  // sum_j m_j (r_ij . grad_i W_ij)/(r^2 + eta^2): the geometric weight of i's real support
  Real support(std::size_t i) const {
    Real sum = 0;
    for (const Index j : nl.of(i)) {
      const Real dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j], r2 = dx * dx + dy * dy;
      sum += s.m[j] * kernel.dWdr_over_r(std::sqrt(r2)) * r2 / (r2 + eta * eta);
    }
    return sum;
  }
  std::size_t fluid_at(Real x, Real y) const {
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.kind[i] == ParticleKind::Fluid && std::abs(s.x[i] - x) < 1e-9 && std::abs(s.y[i] - y) < 1e-9) return i;
    }
    return s.size();
  }
};

// Property: an interior fluid particle of the lattice has the full support, so
// its air deficit G_full - sum_j m_j g_ij is zero; a top-row particle misses
// less than half of it (the sites strictly above its row) and more than a quarter.
TEST(FreeSurfacePressure, LatticeDeficitZeroInsideAndPartialAtTheTop) {
  Tank t;
  const Real full = lattice_laplacian_weight(t.kernel, t.eta, kDx);
  ASSERT_LT(full, 0.0);
  std::size_t inner = t.s.size(), top = t.s.size();
  for (std::size_t i = 0; i < t.s.size(); ++i) {
    if (t.s.kind[i] != ParticleKind::Fluid) continue;
    if (inner == t.s.size() && t.s.y[i] > 3.5 * kDx && t.s.y[i] < 5.5 * kDx && t.s.x[i] > 4.5 * kDx &&
        t.s.x[i] < 7.5 * kDx) inner = i;
    if (std::abs(t.s.y[i] - 9 * kDx) < 1e-9 && t.s.x[i] > 4.5 * kDx && t.s.x[i] < 7.5 * kDx) top = i;
  }
  ASSERT_LT(inner, t.s.size());
  ASSERT_LT(top, t.s.size());
  EXPECT_NEAR(t.support(inner), t.s.m[inner] * full, 1e-12 * std::abs(t.s.m[inner] * full));
  const Real missing = (t.s.m[top] * full - t.support(top)) / (t.s.m[top] * full);
  EXPECT_GT(missing, 0.25);
  EXPECT_LT(missing, 0.5);
}

// Property: with the air term, the symmetric gradient of a surface particle
// loses its self part, sum_j m_j (P_i/rho_i^2) grad_i W_ij + (air) = 0, and
// becomes sum_j m_j (P_j/rho_j^2) grad_i W_ij: for a uniform P on the water
// and P = 0 in the air above a top-row particle, (1/rho) grad P points down
// (the water below pushes it up), left-right symmetric; unflagged particles
// get no air term.
TEST(FreeSurfacePressure, AirTermCancelsTheSelfPartOfTheSymmetricGradient) {
  Tank t;
  for (std::size_t i = 0; i < t.s.size(); ++i) {
    t.s.p[i] = 1.0;
    t.s.free_surface[i] = 0;
  }
  const std::size_t top = t.fluid_at(6 * kDx, 9 * kDx), below = t.fluid_at(6 * kDx, 8 * kDx);
  ASSERT_LT(top, t.s.size());
  ASSERT_LT(below, t.s.size());
  t.s.free_surface[top] = 1;
  std::vector<Real> gx(t.s.size()), gy(t.s.size());
  pressure_gradient_over_rho(t.s, t.nl, t.kernel, t.s.p, gx, gy);
  const Real gx_below = gx[below], gy_below = gy[below];
  add_air_ghost_gradient(t.s, t.nl, t.kernel, gx, gy, FreeSurfacePressure::AirGhost, kDx);
  EXPECT_EQ(gx[below], gx_below);
  EXPECT_EQ(gy[below], gy_below);
  Real ex = 0, ey = 0;  // sum_j m_j P_j/rho_j^2 grad_i W_ij
  for (const Index j : t.nl.of(top)) {
    const Real dx = t.s.x[top] - t.s.x[j], dy = t.s.y[top] - t.s.y[j];
    const Real F = t.kernel.dWdr_over_r(std::sqrt(dx * dx + dy * dy));
    ex += t.s.m[j] * t.s.p[j] / (t.s.rho[j] * t.s.rho[j]) * F * dx;
    ey += t.s.m[j] * t.s.p[j] / (t.s.rho[j] * t.s.rho[j]) * F * dy;
  }
  EXPECT_NEAR(gy[top], ey, 1e-12 * std::abs(ey));
  EXPECT_NEAR(gx[top], ex, 1e-12 * std::abs(ey));
  EXPECT_NEAR(gx[top], 0.0, 1e-9 * std::abs(ey));
  EXPECT_LT(gy[top], 0.0);
}

// The water column of the tank with a hydrostatic pressure that vanishes half
// a spacing above its top row (y = 9 dx), every density rho0 and the top row
// flagged: the state the extrapolated ghosts are built to reproduce.
struct HydrostaticColumn : Tank {
  static constexpr Real kTop = 9 * kDx, kRhoG = 1000.0 * 9.81;
  HydrostaticColumn() {
    for (std::size_t i = 0; i < s.size(); ++i) {
      s.rho[i] = 1000.0;
      s.p[i] = kRhoG * (kTop + air_ghost_surface_distance(kDx) - s.y[i]);
      s.free_surface[i] = s.kind[i] == ParticleKind::Fluid && std::abs(s.y[i] - kTop) < 1e-9 ? 1 : 0;
    }
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.kind[i] == ParticleKind::Dummy) s.p[i] = s.p[map.mirror[i]];
    }
  }
  // (-A P)_i of the assembled PPE row of particle i, in units of its diagonal times P_i.
  Real row_residual(FreeSurfacePressure mode, std::size_t i) const {
    PressurePoissonSolver ppe;
    PpeParameters params;
    params.free_surface_pressure = mode;
    ppe.assemble(s, nl, kernel, eta, map, params, kDx);
    const auto& A = ppe.matrix();
    const int r = ppe.unknown_of()[i];
    Real sum = 0, diag = 0;
    for (PressurePoissonSolver::Matrix::InnerIterator it(A, r); it; ++it) {
      sum += it.value() * s.p[ppe.particle_of()[static_cast<std::size_t>(it.col())]];
      if (it.col() == r) diag = it.value();
    }
    return sum / (diag * s.p[i]);
  }
};

// Property [Gibou2002, Sec. 2]: with ghosts extrapolated linearly to P = 0
// half a spacing above the surface particle, a pressure that is linear and
// vanishes there is a discrete solution of the Laplacian row of a top-row
// particle, as it is of an interior one (both about 1e-15 of the diagonal
// term: round-off, the lattice being exact). The P = 0 ghosts of `air_ghost`
// put the zero on the missing lattice sites, one and two spacings up, and
// the same pressure leaves a residual of several per cent of the diagonal:
// the test tells the two apart.
TEST(FreeSurfacePressure, ExtrapolatedGhostsMakeTheHydrostaticPressureASolution) {
  HydrostaticColumn t;
  const std::size_t top = t.fluid_at(6 * kDx, 9 * kDx), inner = t.fluid_at(6 * kDx, 5 * kDx);
  ASSERT_LT(top, t.s.size());
  ASSERT_LT(inner, t.s.size());
  EXPECT_NEAR(t.row_residual(FreeSurfacePressure::AirGhostExtrapolated, top), 0.0, 1e-12);
  EXPECT_NEAR(t.row_residual(FreeSurfacePressure::AirGhostExtrapolated, inner), 0.0, 1e-12);
  EXPECT_GT(std::abs(t.row_residual(FreeSurfacePressure::AirGhost, top)), 0.02);
}

// Property: with the extrapolated ghosts the symmetric gradient of that
// pressure at a top-row particle equals the gradient at an interior particle
// (the full-lattice sum; 1e-12 relative: round-off), pointing down, with no
// sideways part; the P = 0 ghosts give a different one.
TEST(FreeSurfacePressure, ExtrapolatedGhostsCompleteTheGradientAtTheSurface) {
  HydrostaticColumn t;
  const std::size_t top = t.fluid_at(6 * kDx, 9 * kDx), inner = t.fluid_at(6 * kDx, 5 * kDx);
  ASSERT_LT(top, t.s.size());
  ASSERT_LT(inner, t.s.size());
  std::vector<Real> gx(t.s.size()), gy(t.s.size());
  pressure_gradient_over_rho(t.s, t.nl, t.kernel, t.s.p, gx, gy);
  std::vector<Real> ex = gx, ey = gy;
  add_air_ghost_gradient(t.s, t.nl, t.kernel, ex, ey, FreeSurfacePressure::AirGhostExtrapolated, kDx);
  EXPECT_LT(gy[inner], 0.0);
  EXPECT_NEAR(ey[top], gy[inner], 1e-12 * std::abs(gy[inner]));
  EXPECT_NEAR(ex[top], 0.0, 1e-12 * std::abs(gy[inner]));
  EXPECT_EQ(ey[inner], gy[inner]);  // unflagged: untouched
  add_air_ghost_gradient(t.s, t.nl, t.kernel, gx, gy, FreeSurfacePressure::AirGhost, kDx);
  EXPECT_GT(std::abs(gy[top] - gy[inner]), 0.05 * std::abs(gy[inner]));
}

// Property: the ghosts on the empty lattice sites complete the summation
// density of a top-row particle of the lattice to that of an interior
// particle (1e-12 relative: round-off) and add nothing to an unflagged one;
// when its two row neighbours close in by 0.1 dx, the sites above stay empty
// and it reads denser than the lattice (the feedback of Eq. 19 the surface
// row has with them), while the P = 0 completion of `air_ghost` would read
// the lattice density whatever the row does.
TEST(FreeSurfacePressure, EmptySitesCompleteTheSurfaceDensity) {
  Tank t;
  const std::size_t top = t.fluid_at(6 * kDx, 9 * kDx), inner = t.fluid_at(6 * kDx, 5 * kDx);
  const std::size_t left = t.fluid_at(5 * kDx, 9 * kDx), right = t.fluid_at(7 * kDx, 9 * kDx);
  ASSERT_LT(std::max({top, inner, left, right}), t.s.size());
  for (std::size_t i = 0; i < t.s.size(); ++i) t.s.free_surface[i] = 0;
  t.s.free_surface[top] = 1;
  std::vector<Real> rho(t.s.size());
  density_summation(t.s, t.nl, t.kernel, rho);
  std::vector<Real> completed = rho;
  add_empty_site_density(t.s, t.nl, t.kernel, kDx, completed);
  EXPECT_LT(rho[top], 0.85 * rho[inner]);
  EXPECT_NEAR(completed[top], rho[inner], 1e-12 * rho[inner]);
  EXPECT_EQ(completed[inner], rho[inner]);
  t.s.x[left] += 0.1 * kDx;
  t.s.x[right] -= 0.1 * kDx;
  density_summation(t.s, t.nl, t.kernel, rho);
  completed = rho;
  add_empty_site_density(t.s, t.nl, t.kernel, kDx, completed);
  EXPECT_GT(completed[top], rho[inner] * (1 + 1e-3));
}

TEST(FreeSurfacePressure, ChosenByName) {
  EXPECT_EQ(free_surface_pressure_from_name("dirichlet_on_particles"), FreeSurfacePressure::DirichletOnParticles);
  EXPECT_EQ(free_surface_pressure_from_name("air_ghost"), FreeSurfacePressure::AirGhost);
  EXPECT_THROW((void)free_surface_pressure_from_name("ghost"), std::invalid_argument);
  EXPECT_STREQ(to_string(FreeSurfacePressure::AirGhost), "air_ghost");
  EXPECT_EQ(free_surface_pressure_from_name("air_ghost_extrapolated"), FreeSurfacePressure::AirGhostExtrapolated);
}

}  // namespace
}  // namespace isph
