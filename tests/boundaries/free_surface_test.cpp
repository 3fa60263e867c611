// Tests of src/isph/boundaries/free_surface.hpp: the free-surface criteria of §3.5.
#include "isph/boundaries/free_surface.hpp"

#include <gtest/gtest.h>

#include "isph/boundaries/geometry.hpp"
#include "isph/sph/sph_operators.hpp"

namespace isph {
namespace {

constexpr Real kDx = 0.0035;

struct Tank {
  ParticleSet s;
  NeighbourList nl;
  CubicSplineKernel2D kernel{1.2 * kDx};
  std::vector<Real> rho;
  Tank() {
    (void)lay_particles(tank_geometry(12 * kDx, 9 * kDx, 14 * kDx, kDx), FluidProperties{}, s);
    CellLinkedList cells(kernel.support_radius());
    cells.build(s.x, s.y);
    cells.find_neighbours(s.x, s.y, nl);
    rho.resize(s.size());
    density_summation(s, nl, kernel, rho);
  }
};

// Property: in a tank at rest both criteria flag exactly the top row of the
// water (12 particles at y = 9 dx) among the fluid particles: the fluid next
// to the walls and the bed has a full support (wall + dummies) and is not
// flagged. Dry wall particles above the water are flagged (Dirichlet), wet
// ones are not, and dummies never are.
TEST(FreeSurface, BothCriteriaFlagExactlyTheTopRowSec35a) {
  for (const auto criterion : {FreeSurfaceCriterion::Density, FreeSurfaceCriterion::PositionDivergence}) {
    Tank t;
    FreeSurfaceParameters p;
    p.criterion = criterion;
    const std::size_t n = flag_free_surface(t.s, t.nl, t.kernel, t.rho, 1000.0, p);
    EXPECT_EQ(n, 12U) << to_string(criterion);
    for (std::size_t i = 0; i < t.s.size(); ++i) {
      const bool top = std::abs(t.s.y[i] - 9 * kDx) < 1e-9;
      if (t.s.kind[i] == ParticleKind::Fluid) {
        EXPECT_EQ(t.s.free_surface[i] == 1, top) << t.s.y[i] / kDx;
      }
      if (t.s.kind[i] == ParticleKind::Dummy) {
        EXPECT_EQ(t.s.free_surface[i], 0);
      }
      if (t.s.kind[i] == ParticleKind::Wall && t.s.y[i] > 11.5 * kDx) {
        EXPECT_EQ(t.s.free_surface[i], 1);
      }
      if (t.s.kind[i] == ParticleKind::Wall && t.s.y[i] < 7.5 * kDx) {
        EXPECT_EQ(t.s.free_surface[i], 0);
      }
    }
  }
}

// Property: beta is honoured: with beta = 0.5 no fluid particle of the tank
// is flagged (the top row has 0.78 rho0), with beta = 0.999 the second row
// (0.9965 rho0) joins the first.
TEST(FreeSurface, DensityThresholdBetaIsHonouredSec35a) {
  Tank t;
  FreeSurfaceParameters p;
  p.beta = 0.5;
  EXPECT_EQ(flag_free_surface(t.s, t.nl, t.kernel, t.rho, 1000.0, p), 0U);
  p.beta = 0.999;
  EXPECT_EQ(flag_free_surface(t.s, t.nl, t.kernel, t.rho, 1000.0, p), 24U);
}

// Property: methods are chosen by name, and an unknown name is refused with
// the known ones listed.
TEST(FreeSurface, CriterionIsChosenByName) {
  EXPECT_EQ(free_surface_criterion_from_name("density"), FreeSurfaceCriterion::Density);
  EXPECT_EQ(free_surface_criterion_from_name("position_divergence"), FreeSurfaceCriterion::PositionDivergence);
  EXPECT_THROW((void)free_surface_criterion_from_name("colour"), std::invalid_argument);
}

}  // namespace
}  // namespace isph
