// Tests of src/isph/pressure/pressure_laplacian.hpp: the two Laplacian forms of §5.
#include "isph/pressure/pressure_laplacian.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "isph/sph/lattice.hpp"
#include "isph/sph/sph_operators.hpp"

namespace isph {
namespace {

constexpr Real kRho0 = 1000.0, kDx = 0.0035;

struct Block {
  ParticleSet s;
  NeighbourList nl;
  CubicSplineKernel2D kernel{1.2 * kDx};
  Real eta = 0.1 * 1.2 * kDx;
  explicit Block(std::size_t n) {
    add_lattice_block(s, 0.0, 0.0, n, n, kDx, kRho0, ParticleKind::Fluid);
    CellLinkedList cells(kernel.support_radius());
    cells.build(s.x, s.y);
    cells.find_neighbours(s.x, s.y, nl);
  }
  std::vector<Real> apply(PressureLaplacian form, const std::vector<Real>& p) const {
    std::vector<Real> out(s.size());
    apply_pressure_laplacian(form, s, nl, kernel, eta, p, out);
    return out;
  }
};

Real norm(const std::vector<Real>& v) {
  Real sum = 0;
  for (const Real x : v) sum += x * x;
  return std::sqrt(sum);
}

std::vector<Real> random_pressure(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<Real> u(0.0, 1500.0);
  std::vector<Real> p(n);
  for (auto& v : p) v = u(rng);
  return p;
}

// Property: with all densities equal, Eq. (27) and Eq. (28) (divided by
// rho_i, errata E-09) are the same operator: 8/(2 rho)^2 = 2/rho^2. Checked
// on a random pressure to 1e-13 of its norm (round-off of two different
// evaluation orders).
TEST(PressureLaplacian, FormsCoincideForEqualDensitiesEq27Eq28) {
  Block b(16);
  const auto p = random_pressure(b.s.size(), 1);
  const auto l27 = b.apply(PressureLaplacian::ShaoLo2003, p);
  const auto l28 = b.apply(PressureLaplacian::Lee2008, p);
  std::vector<Real> d(l27.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = l27[i] - l28[i];
  EXPECT_LT(norm(d), 1e-13 * norm(l27));
}

// Property: with densities rho_j = rho0 (1 + e xi_j), xi_j uniform in
// [-1, 1], the two forms differ at first order in e: doubling e doubles
// |L27 - L28| / |L27| (to 5 %: the O(e^2) remainder is 1e-3 of it at
// e = 1e-3), and the relative difference is of order e itself.
TEST(PressureLaplacian, FormsDifferInProportionToDensityVariationEq27Eq28) {
  Block b(16);
  const auto p = random_pressure(b.s.size(), 2);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<Real> u(-1.0, 1.0);
  std::vector<Real> xi(b.s.size());
  for (auto& v : xi) v = u(rng);
  auto relative_difference = [&](Real e) {
    for (std::size_t i = 0; i < b.s.size(); ++i) b.s.rho[i] = kRho0 * (1.0 + e * xi[i]);
    const auto l27 = b.apply(PressureLaplacian::ShaoLo2003, p);
    const auto l28 = b.apply(PressureLaplacian::Lee2008, p);
    std::vector<Real> d(l27.size());
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = l27[i] - l28[i];
    return norm(d) / norm(l27);
  };
  const Real d1 = relative_difference(1e-3), d2 = relative_difference(2e-3), d4 = relative_difference(4e-3);
  EXPECT_NEAR(d2 / d1, 2.0, 0.1);
  EXPECT_NEAR(d4 / d2, 2.0, 0.1);
  EXPECT_GT(d1, 1e-4);  // of order e = 1e-3, not round-off
  EXPECT_LT(d1, 1e-2);
  RecordProperty("relative_difference_at_e_1e-3", std::to_string(d1));
}

// Property: for P = x^2 + y^2 (lap P = 4) both forms give (4/rho) Q in the
// deep interior, with Q the lattice factor of the Brookshaw form computed
// independently here (to 1e-10), and Q within 2 % of 1 at h = 1.2 dx,
// eta = 0.1 h (measured 0.981).
TEST(PressureLaplacian, QuadraticPressureGivesLatticeLaplacianEq27) {
  const std::size_t n = 24;
  Block b(n);
  std::vector<Real> p(b.s.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = b.s.x[i] * b.s.x[i] + b.s.y[i] * b.s.y[i];
  const auto l27 = b.apply(PressureLaplacian::ShaoLo2003, p);
  const Real m = kRho0 * kDx * kDx;
  Real q = 0;  // (2 m / rho^2) sum_j F r^2 / (r^2 + eta^2) (-(r^2)) / (4/rho), with rho = rho0
  for (int a = -3; a <= 3; ++a) {
    for (int c = -3; c <= 3; ++c) {
      const Real r2 = kDx * kDx * (a * a + c * c);
      if (r2 == 0 || r2 >= std::pow(2.4 * kDx, 2)) continue;
      q += (2.0 * m / (kRho0 * kRho0)) * b.kernel.dWdr_over_r(std::sqrt(r2)) * r2 /
           (r2 + b.eta * b.eta) * (-r2);
    }
  }
  q /= 4.0 / kRho0;
  const Real margin = 2.4 * kDx, side = static_cast<Real>(n) * kDx;
  for (std::size_t i = 0; i < b.s.size(); ++i) {
    if (b.s.x[i] < margin || b.s.x[i] > side - margin || b.s.y[i] < margin || b.s.y[i] > side - margin) continue;
    EXPECT_NEAR(l27[i], 4.0 / kRho0 * q, 1e-10 * 4.0 / kRho0);
  }
  EXPECT_NEAR(q, 1.0, 2e-2);
  RecordProperty("brookshaw_lattice_factor", std::to_string(q));
}

// Property: the forms are chosen by name; an unknown name is refused.
TEST(PressureLaplacian, FormIsChosenByName) {
  EXPECT_EQ(pressure_laplacian_from_name("shao_lo_2003"), PressureLaplacian::ShaoLo2003);
  EXPECT_EQ(pressure_laplacian_from_name("lee_2008"), PressureLaplacian::Lee2008);
  EXPECT_THROW((void)pressure_laplacian_from_name("brookshaw"), std::invalid_argument);
}

}  // namespace
}  // namespace isph
