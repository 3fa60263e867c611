// Tests of src/isph/diagnostics/error_index.hpp: the density error index, Eq. (24).
#include "isph/diagnostics/error_index.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <omp.h>

#include "isph/sph/lattice.hpp"
#include "isph/sph/sph_operators.hpp"

namespace isph {
namespace {

constexpr Real kRho0 = 1000.0, kDx = 0.0035, kDt = 1e-3;

struct Block {
  ParticleSet s;
  NeighbourList nl;
  CubicSplineKernel2D kernel{1.2 * kDx};
  std::vector<Real> rho;
  explicit Block(std::size_t n) {
    add_lattice_block(s, 0.0, 0.0, n, n, kDx, kRho0, ParticleKind::Fluid);
    CellLinkedList cells(kernel.support_radius());
    cells.build(s.x, s.y);
    cells.find_neighbours(s.x, s.y, nl);
    rho.resize(s.size());
    density_summation(s, nl, kernel, rho);
    s.rho = rho;
    // Interior = not on the block's outer two rows (stands in for the
    // free-surface flags of §3.5).
    for (std::size_t i = 0; i < s.size(); ++i) {
      const Real side = static_cast<Real>(n) * kDx, m = 2.5 * kDx;
      s.free_surface[i] = (s.x[i] < m || s.x[i] > side - m || s.y[i] < m || s.y[i] > side - m) ? 1 : 0;
    }
  }
};

// Property: at rest the continuity form of Eq. (24) is exactly zero and the
// summation form is the lattice density error, 0.999757 - 1 = -2.43e-4, for
// the interior; with the deficient edge rows "all particles" is lower.
TEST(ErrorIndex, RestLatticeGivesLatticeDensityErrorEq24) {
  Block b(20);
  const DensityErrorIndex e = density_error_index(b.s, b.nl, b.kernel, b.rho, kRho0, kDt);
  EXPECT_EQ(e.interior_continuity, 0.0);
  EXPECT_EQ(e.all_continuity, 0.0);
  EXPECT_NEAR(e.interior_summation, 0.999757306732231 - 1.0, 1e-12);
  EXPECT_NEAR(e.interior_mean_abs_summation, 1.0 - 0.999757306732231, 1e-12);
  EXPECT_LT(e.all_summation, e.interior_summation);
  EXPECT_EQ(e.interior_count, 16U * 16U);
  EXPECT_EQ(e.fluid_count, 400U);
}

// Property: a uniform velocity changes no density: the continuity form is
// exactly zero, edges included.
TEST(ErrorIndex, UniformVelocityGivesZeroEq24) {
  Block b(12);
  std::fill(b.s.vx.begin(), b.s.vx.end(), 0.7);
  std::fill(b.s.vy.begin(), b.s.vy.end(), -0.2);
  const DensityErrorIndex e = density_error_index(b.s, b.nl, b.kernel, b.rho, kRho0, kDt);
  EXPECT_EQ(e.interior_continuity, 0.0);
  EXPECT_EQ(e.all_continuity, 0.0);
}

// Property (sign): an expanding flow V = c (x, y) lowers the density. In the
// interior the continuity form is -dt rho_i div V / rho0 with div V by
// Eq. (3) (2 c M, M = 0.991 the lattice moment), to round-off.
TEST(ErrorIndex, ExpandingFlowLowersDensityEq24) {
  Block b(20);
  const Real c = 0.5;  // 1/s
  for (std::size_t i = 0; i < b.s.size(); ++i) {
    b.s.vx[i] = c * b.s.x[i];
    b.s.vy[i] = c * b.s.y[i];
  }
  std::vector<Real> div(b.s.size());
  divergence_difference(b.s, b.nl, b.kernel, b.s.vx, b.s.vy, div);
  Real expected = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < b.s.size(); ++i) {
    if (b.s.free_surface[i]) continue;
    expected += -kDt * b.rho[i] * div[i] / kRho0;
    ++n;
  }
  expected /= static_cast<Real>(n);
  const DensityErrorIndex e = density_error_index(b.s, b.nl, b.kernel, b.rho, kRho0, kDt);
  EXPECT_LT(e.interior_continuity, 0.0);
  EXPECT_NEAR(e.interior_continuity, expected, 1e-15);
  EXPECT_NEAR(e.interior_continuity, -kDt * 2.0 * c * 0.991 * 0.99976, 2e-3 * kDt * c);
}

// Property: the index is the same bit for bit at 1, 2, 3 and 4 threads (the
// fixed-block sums of error_index.cpp), on a block of 90 x 90 particles
// (eight blocks of the sum) in a swirling flow whose per-particle terms do not
// cancel. With the former OpenMP reduction(+), the threads' partial sums were
// added in arrival order: 1 and 2 threads differed in the last bits, and 3 or
// more could differ from run to run.
TEST(ErrorIndex, SameBitsAtAnyThreadCount) {
  Block b(90);
  for (std::size_t i = 0; i < b.s.size(); ++i) {
    b.s.vx[i] = std::sin(37.0 * b.s.y[i]) + 0.1 * b.s.x[i];
    b.s.vy[i] = std::cos(23.0 * b.s.x[i] * b.s.y[i] + 1.0);
  }
  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(1);
  const DensityErrorIndex one = density_error_index(b.s, b.nl, b.kernel, b.rho, kRho0, kDt);
  ASSERT_NE(one.interior_continuity, 0.0);
  for (const int threads : {2, 3, 4}) {
    omp_set_num_threads(threads);
    for (int repeat = 0; repeat < 5; ++repeat) {
      const DensityErrorIndex e = density_error_index(b.s, b.nl, b.kernel, b.rho, kRho0, kDt);
      EXPECT_EQ(e.interior_continuity, one.interior_continuity) << threads << " threads";
      EXPECT_EQ(e.all_continuity, one.all_continuity) << threads << " threads";
      EXPECT_EQ(e.interior_summation, one.interior_summation) << threads << " threads";
      EXPECT_EQ(e.all_summation, one.all_summation) << threads << " threads";
      EXPECT_EQ(e.interior_mean_abs_summation, one.interior_mean_abs_summation) << threads << " threads";
    }
  }
  omp_set_num_threads(threads_before);
}

// Property: the pass that computes the viscous term and the continuity rates
// together (sph_operators.hpp; StepWorkspace runs it at the end of a step,
// for E_d and for the next step's viscous term) gives the bits of the two
// passes it replaces: the viscous acceleration of viscous_acceleration and
// the E_d of density_error_index, exactly, with wall neighbours seen
// (no-slip) and left out (free slip). Two columns of wall particles make the
// two wall rules differ; a swirl makes every term non-zero.
TEST(ErrorIndex, OnePassWithTheViscousTermGivesTheBitsOfTwoPasses) {
  Block b(30);
  for (std::size_t i = 0; i < b.s.size(); ++i) {
    b.s.vx[i] = std::sin(37.0 * b.s.y[i]) + 0.1 * b.s.x[i];
    b.s.vy[i] = std::cos(23.0 * b.s.x[i] * b.s.y[i] + 1.0);
    if (b.s.x[i] < 1.5 * kDx) {
      b.s.kind[i] = ParticleKind::Wall;
      b.s.rho[i] = kRho0;
      b.s.vx[i] = b.s.vy[i] = 0.0;
    }
  }
  const Real mu = 1e-3, eta = 0.1 * b.kernel.h();
  const std::size_t n = b.s.size();
  std::vector<Real> ax_no_slip(n);
  for (const bool fluid_only : {false, true}) {
    std::vector<Real> ax1(n), ay1(n), ax2(n), ay2(n), rate(n);
    viscous_acceleration(b.s, b.nl, b.kernel, mu, eta, b.s.vx, b.s.vy, ax1, ay1, fluid_only);
    const DensityErrorIndex two = density_error_index(b.s, b.nl, b.kernel, b.rho, kRho0, kDt);
    viscous_acceleration_and_continuity_rate(b.s, b.nl, b.kernel, mu, eta, ax2, ay2, fluid_only, rate);
    const DensityErrorIndex one = density_error_index_from_rates(b.s, rate, b.rho, kRho0, kDt);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(ax1[i], ax2[i]) << "particle " << i << (fluid_only ? ", free slip" : ", no slip");
      ASSERT_EQ(ay1[i], ay2[i]) << "particle " << i << (fluid_only ? ", free slip" : ", no slip");
    }
    EXPECT_NE(one.interior_continuity, 0.0);
    EXPECT_EQ(one.interior_continuity, two.interior_continuity);
    EXPECT_EQ(one.all_continuity, two.all_continuity);
    EXPECT_EQ(one.interior_summation, two.interior_summation);
    EXPECT_EQ(one.all_summation, two.all_summation);
    EXPECT_EQ(one.interior_mean_abs_summation, two.interior_mean_abs_summation);
    if (!fluid_only) {
      ax_no_slip = ax1;
    } else {
      EXPECT_NE(ax_no_slip, ax1);  // the walls were seen in one and not the other
    }
  }
}

}  // namespace
}  // namespace isph
