// Tests of src/isph/sph/sph_operators.hpp on square lattices: each operator is
// compared with an independent evaluation of the same lattice sum, and the
// lattice sum with the continuous operator. Convergence under refinement is
// the subject of verification/operator_convergence.cpp.
#include "isph/sph/sph_operators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "isph/sph/lattice.hpp"

namespace isph {
namespace {

constexpr Real kRho0 = 1000.0;
constexpr Real kDx = 0.0035;  // §6.1
constexpr Real kHOverDx = 1.2;  // §3.3

// An n x n lattice with its neighbour list, and the indices of the particles
// whose whole support (and their neighbours' supports) lies inside the block,
// so that every sum they see is the full-lattice sum.
struct LatticeCase {
  ParticleSet s;
  NeighbourList nl;
  CubicSplineKernel2D kernel{kHOverDx * kDx};
  std::vector<std::size_t> deep_interior;

  explicit LatticeCase(std::size_t n, Real dx = kDx) : kernel(kHOverDx * dx) {
    add_lattice_block(s, 0.0, 0.0, n, n, dx, kRho0, ParticleKind::Fluid);
    CellLinkedList cells(kernel.support_radius());
    cells.build(s.x, s.y);
    cells.find_neighbours(s.x, s.y, nl);
    std::vector<Real> rho(s.size());
    density_summation(s, nl, kernel, rho);
    s.rho = rho;
    const Real margin = 2.0 * kernel.support_radius(), side = static_cast<Real>(n) * dx;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.x[i] > margin && s.x[i] < side - margin && s.y[i] > margin && s.y[i] < side - margin) {
        deep_interior.push_back(i);
      }
    }
  }
};

// Sum of g(a, b) over the offsets (a, b) != (0, 0) of the unit square lattice
// within the support: the lattice sums written out independently of the
// neighbour search and of the operator code.
Real lattice_sum(const std::function<Real(int, int)>& g) {
  Real sum = 0;
  for (int a = -3; a <= 3; ++a) {
    for (int b = -3; b <= 3; ++b) {
      if ((a != 0 || b != 0) && a * a + b * b < kHOverDx * kHOverDx * 4.0) sum += g(a, b);
    }
  }
  return sum;
}

// Independent interior density of the lattice: rho0 sum_j dx^2 W(r_j) (j = i included).
Real lattice_density(const CubicSplineKernel2D& k, Real dx) {
  return kRho0 * dx * dx *
         (k.W(0.0) + lattice_sum([&](int a, int b) { return k.W(dx * std::hypot(a, b)); }));
}

// Property: in the interior of a square lattice with h = 1.2 dx the summation
// density of Eq. (2) is the closed-form lattice sum (to round-off, 1e-12),
// and that sum is 0.99976 rho0: close to rho0, as §3.3 intends, but not
// exactly. We bound |rho/rho0 - 1| by 5e-4: twenty times below the 1e-2 gap
// that the free-surface test rho <= 0.99 rho0 (§3.5) relies on.
TEST(DensitySummation, SquareLatticeInteriorIsCloseToRho0Eq2) {
  for (const Real dx : {kDx, kDx / 2}) {
    LatticeCase c(24, dx);
    const Real expected = lattice_density(c.kernel, dx);
    for (const auto i : c.deep_interior) EXPECT_NEAR(c.s.rho[i], expected, 1e-12 * kRho0);
    EXPECT_NEAR(expected / kRho0, 1.0, 5e-4);
    EXPECT_LT(expected, kRho0);  // measured 0.999757: below rho0
    RecordProperty("interior_rho_over_rho0", std::to_string(expected / kRho0));
  }
}

// Property: particles on the edge of the block see about half of their
// support filled, and at a corner about a quarter (plus the self term), so
// their summation density is well below beta rho0 = 0.99 rho0 (measured:
// 0.614 at a corner, 0.785 mid-edge); this deficit is what §3.5 uses to
// detect the free surface. The second row in is already above the threshold.
TEST(DensitySummation, EdgeParticlesAreBelowFreeSurfaceThresholdEq2) {
  constexpr Real kBeta = 0.99;
  const std::size_t n = 12;
  LatticeCase c(n);
  EXPECT_LT(c.s.rho[0] / kRho0, 0.7);                // corner
  EXPECT_LT(c.s.rho[n / 2] / kRho0, kBeta);          // bottom edge, middle
  EXPECT_GT(c.s.rho[n + n / 2] / kRho0, kBeta);      // one row in
  RecordProperty("corner_rho_over_rho0", std::to_string(c.s.rho[0] / kRho0));
  RecordProperty("edge_rho_over_rho0", std::to_string(c.s.rho[n / 2] / kRho0));
}

// Property: Eq. (3) of a constant field is zero everywhere, edges included
// (f_j - f_i = 0 term by term).
TEST(DivergenceDifference, ZeroForConstantFieldEq3) {
  LatticeCase c(12);
  const std::vector<Real> fx(c.s.size(), 3.7), fy(c.s.size(), -1.2);
  std::vector<Real> div(c.s.size());
  divergence_difference(c.s, c.nl, c.kernel, fx, fy, div);
  for (const Real d : div) EXPECT_EQ(d, 0.0);
}

// Lattice first moment M = sum_j (m_j/rho_i) (x_j - x_i) d_x W_ij: the factor
// by which the SPH divergence of a linear field differs from the exact one.
Real lattice_first_moment(const CubicSplineKernel2D& k, Real dx, Real rho_i) {
  const Real m = kRho0 * dx * dx;
  return (m / rho_i) * lattice_sum([&](int a, int b) {
           const Real rx = dx * a, r = dx * std::hypot(a, b);
           return -k.dWdr_over_r(r) * rx * rx;  // (x_j - x_i) * F * (x_i - x_j)
         });
}

// Property: for a linear field f = A x + c, Eq. (3) gives trace(A) M in the
// interior, with M the lattice moment (to 1e-10), and M = 0.9910 at
// h = 1.2 dx: the divergence of a linear field carries a 0.9 % lattice
// error that refinement at fixed h/dx does not remove (it is scale-free).
// We assert |M - 1| < 1e-2 with that reason; a wrong factor (2, rho, ...)
// would miss it by far.
TEST(DivergenceDifference, LinearFieldGivesTraceTimesLatticeMomentEq3) {
  LatticeCase c(24);
  std::vector<Real> fx(c.s.size()), fy(c.s.size());
  for (std::size_t i = 0; i < c.s.size(); ++i) {
    fx[i] = 2.0 * c.s.x[i] - 0.5 * c.s.y[i] + 0.3;
    fy[i] = 0.7 * c.s.x[i] + 1.5 * c.s.y[i] - 4.0;
  }
  std::vector<Real> div(c.s.size());
  divergence_difference(c.s, c.nl, c.kernel, fx, fy, div);
  const Real M = lattice_first_moment(c.kernel, kDx, c.s.rho[c.deep_interior[0]]);
  for (const auto i : c.deep_interior) EXPECT_NEAR(div[i], 3.5 * M, 1e-10 * 3.5);
  EXPECT_NEAR(M, 1.0, 1e-2);
  RecordProperty("lattice_first_moment", std::to_string(M));
}

// Property: the symmetric form of Eqs. (4)/(5) equals the difference form in
// the deep interior for a linear field (the extra 2 f_i sum_j m_j grad W_ij
// vanishes on a symmetric neighbourhood, to round-off), but not at a corner,
// where it is not zero even for a constant field.
TEST(DivergenceSymmetric, MatchesDifferenceFormInInteriorNotAtCornersEq4) {
  LatticeCase c(24);
  std::vector<Real> fx(c.s.size()), fy(c.s.size());
  for (std::size_t i = 0; i < c.s.size(); ++i) {
    fx[i] = 2.0 * c.s.x[i] + 0.3;
    fy[i] = 1.5 * c.s.y[i] - 0.4;
  }
  std::vector<Real> sym(c.s.size()), dif(c.s.size());
  divergence_symmetric(c.s, c.nl, c.kernel, fx, fy, sym);
  divergence_difference(c.s, c.nl, c.kernel, fx, fy, dif);
  // Round-off: |f| ~ 0.4 divided by dx ~ 3.5e-3 through grad W, times 1e-15.
  for (const auto i : c.deep_interior) EXPECT_NEAR(sym[i], dif[i], 1e-11);
  const std::vector<Real> cx(c.s.size(), 1.0), cy(c.s.size(), 1.0);
  divergence_symmetric(c.s, c.nl, c.kernel, cx, cy, sym);
  EXPECT_GT(std::abs(sym[0]), 10.0);  // corner: of order |f| / dx = 290
}

// Property: Eq. (6) of a quadratic velocity V = (y^2, x^2), whose exact value
// is (mu/rho) lap V = (2 mu/rho, 2 mu/rho), equals the independent lattice sum
// in the interior (to 1e-10), and that sum is within 2 % of the exact value
// (measured: the lattice factor of the Brookshaw form at h = 1.2 dx, with
// eta = 0.1 h). A uniform velocity gives exactly zero.
TEST(ViscousTerm, QuadraticVelocityGivesLatticeLaplacianEq6) {
  LatticeCase c(24);
  const Real mu = 1e-3;
  const Real eta = default_eta(c.kernel);
  std::vector<Real> vx(c.s.size()), vy(c.s.size()), ax(c.s.size()), ay(c.s.size());
  for (std::size_t i = 0; i < c.s.size(); ++i) {
    vx[i] = c.s.y[i] * c.s.y[i];
    vy[i] = c.s.x[i] * c.s.x[i];
  }
  viscous_acceleration(c.s, c.nl, c.kernel, mu, eta, vx, vy, ax, ay);
  const Real rho = c.s.rho[c.deep_interior[0]];
  const Real m = kRho0 * kDx * kDx;
  // (2 mu m / rho^2) sum_j F r^2/(r^2 + eta^2) (V_i - V_j), V = y^2: V_i - V_j -> -(y_j - y_i)^2
  const Real expected = (2.0 * mu * m / (rho * rho)) * lattice_sum([&](int a, int b) {
                          const Real r2 = kDx * kDx * (a * a + b * b);
                          const Real dy = kDx * b;
                          return c.kernel.dWdr_over_r(std::sqrt(r2)) * r2 / (r2 + eta * eta) *
                                 (-dy * dy);
                        });
  const Real exact = 2.0 * mu / rho;
  for (const auto i : c.deep_interior) {
    EXPECT_NEAR(ax[i], expected, 1e-10 * exact);
    EXPECT_NEAR(ay[i], expected, 1e-10 * exact);
  }
  EXPECT_NEAR(expected / exact, 1.0, 2e-2);
  RecordProperty("viscous_lattice_factor", std::to_string(expected / exact));

  const std::vector<Real> ux(c.s.size(), 0.4), uy(c.s.size(), -0.1);
  viscous_acceleration(c.s, c.nl, c.kernel, mu, eta, ux, uy, ax, ay);
  for (std::size_t i = 0; i < c.s.size(); ++i) {
    EXPECT_EQ(ax[i], 0.0);
    EXPECT_EQ(ay[i], 0.0);
  }
}

// Property: the symmetric pressure gradient of a hydrostatic pressure
// P = rho0 g (H - y) gives (1/rho) grad P = (0, -g M rho0/rho) in the deep
// interior: pointing down, with the same lattice moment M as Eq. (3) (so
// within 1 % of -g). This is the sign a hydrostatic tank needs: the pressure
// force (-1/rho) grad P points up and balances gravity.
TEST(PressureGradient, HydrostaticPressureGivesGravityEq4) {
  LatticeCase c(24);
  const Real g = 9.81, H = 24 * kDx;
  std::vector<Real> p(c.s.size()), gx(c.s.size()), gy(c.s.size());
  for (std::size_t i = 0; i < c.s.size(); ++i) p[i] = kRho0 * g * (H - c.s.y[i]);
  pressure_gradient_over_rho(c.s, c.nl, c.kernel, p, gx, gy);
  const Real rho = c.s.rho[c.deep_interior[0]];
  const Real M = lattice_first_moment(c.kernel, kDx, rho);
  for (const auto i : c.deep_interior) {
    EXPECT_NEAR(gx[i], 0.0, 1e-9 * g);
    EXPECT_NEAR(gy[i], -g * M * kRho0 / rho, 1e-9 * g);
    EXPECT_LT(gy[i], 0.0);
  }
}

// Property: the symmetric form is antisymmetric pair by pair, so the total
// pressure force sum_i m_i (1/rho_i) grad P_i of an isolated set vanishes
// (to round-off) for any pressure and any densities: linear momentum is
// conserved. Random pressures and densities on a perturbed lattice.
TEST(PressureGradient, ConservesLinearMomentumForAnyPressure) {
  LatticeCase c(16);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<Real> u(0.0, 1.0);
  for (std::size_t i = 0; i < c.s.size(); ++i) c.s.rho[i] = kRho0 * (0.95 + 0.1 * u(rng));
  std::vector<Real> p(c.s.size()), gx(c.s.size()), gy(c.s.size());
  for (auto& v : p) v = 1500.0 * u(rng);
  pressure_gradient_over_rho(c.s, c.nl, c.kernel, p, gx, gy);
  Real fx = 0, fy = 0, scale = 0;
  for (std::size_t i = 0; i < c.s.size(); ++i) {
    fx += c.s.m[i] * gx[i];
    fy += c.s.m[i] * gy[i];
    scale += c.s.m[i] * std::hypot(gx[i], gy[i]);
  }
  EXPECT_NEAR(fx, 0.0, 1e-12 * scale);
  EXPECT_NEAR(fy, 0.0, 1e-12 * scale);
}

}  // namespace
}  // namespace isph
