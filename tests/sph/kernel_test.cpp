// Tests of src/isph/sph/kernel.hpp: the cubic B-spline of Eq. (8) and its
// gradient, Eq. (7).
#include "isph/sph/kernel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace isph {
namespace {

// Property: W of Eq. (8) integrates to 1 over the plane. Midpoint rule on a
// Cartesian grid of spacing h/32 over the support square; the rule's error
// for this C2 kernel is 2.3e-10 at that spacing (measured), so 1e-6 (the
// bound asked for) leaves a wide margin and still catches any wrong factor.
TEST(CubicSplineKernel, IntegratesToOneOverThePlaneEq8) {
  constexpr Real kQuadratureTol = 1e-6;
  for (const Real h : {1.0, 0.0042}) {
    const CubicSplineKernel2D kernel(h);
    const int n = 32;
    const Real d = h / n;
    Real integral = 0;
    for (int a = -2 * n; a < 2 * n; ++a) {
      for (int b = -2 * n; b < 2 * n; ++b) {
        integral += kernel.W(std::hypot((a + 0.5) * d, (b + 0.5) * d)) * d * d;
      }
    }
    EXPECT_NEAR(integral, 1.0, kQuadratureTol) << "h = " << h;
  }
}

// Property: the radial integral 2 pi int_0^2h W(r) r dr is 1. Simpson's rule
// on each polynomial piece ([0,h] and [h,2h]): the integrand r W(r) is a
// quartic, so the rule's error is (h/180) (h/n)^4 |f''''| = 0.29 / n^4
// (1.1e-8 measured at n = 64); with n = 256 panels it is 4e-11, and 1e-9
// is the tolerance.
TEST(CubicSplineKernel, RadialIntegralIsOneEq8) {
  constexpr Real kSimpsonTol = 1e-9;
  const Real h = 0.01;
  const CubicSplineKernel2D kernel(h);
  const int n = 256;
  auto simpson = [&](Real a, Real b) {
    const Real step = (b - a) / n;
    Real sum = 0;
    for (int k = 0; k <= n; ++k) {
      const Real r = a + k * step;
      const Real weight = (k == 0 || k == n) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
      sum += weight * 2.0 * std::numbers::pi * r * kernel.W(r);
    }
    return sum * step / 3.0;
  };
  // Stop just short of h so that the first panel never samples the other piece.
  const Real below_h = std::nextafter(h, 0.0);
  EXPECT_NEAR(simpson(0.0, below_h) + simpson(h, 2.0 * h), 1.0, kSimpsonTol);
}

// Property: the support ends at 2h (§3.3): W and dW/dr vanish at and beyond
// 2h and are positive (W) and negative (dW/dr) just inside it.
TEST(CubicSplineKernel, SupportEndsAtTwoHSec33) {
  const Real h = 0.0042;
  const CubicSplineKernel2D kernel(h);
  EXPECT_EQ(kernel.support_radius(), 2.0 * h);
  for (const Real r : {2.0 * h, std::nextafter(2.0 * h, 1.0), 2.5 * h, 10.0 * h}) {
    EXPECT_EQ(kernel.W(r), 0.0) << "r/h = " << r / h;
    EXPECT_EQ(kernel.dWdr(r), 0.0) << "r/h = " << r / h;
  }
  const Real inside = 2.0 * h * (1.0 - 1e-6);
  EXPECT_GT(kernel.W(inside), 0.0);
  EXPECT_LT(kernel.dWdr(inside), 0.0);
}

// Property: W, dW/dr and d2W/dr2 are continuous where the pieces of Eq. (8)
// join (R = 1 and R = 2). Left and right limits are taken 1e-9 h away, so the
// jump of a continuous function is of order 1e-9 times its slope; 1e-7 of the
// kernel's scale W(0) (resp. W(0)/h, W(0)/h^2) separates that from any real
// jump (the pieces would differ by O(1) of the scale).
TEST(CubicSplineKernel, ContinuousWithTwoDerivativesAtJoinsEq8) {
  constexpr Real kJumpTol = 1e-7;
  const Real h = 1.0;
  const CubicSplineKernel2D kernel(h);
  const Real scale = kernel.W(0.0);
  const Real e = 1e-9 * h;
  auto d2 = [&](Real r) {  // central difference of the analytic dW/dr
    const Real s = 1e-5 * h;
    return (kernel.dWdr(r + s) - kernel.dWdr(r - s)) / (2 * s);
  };
  for (const Real join : {1.0 * h, 2.0 * h}) {
    EXPECT_NEAR(kernel.W(join - e), kernel.W(join + e), kJumpTol * scale) << "R = " << join;
    EXPECT_NEAR(kernel.dWdr(join - e), kernel.dWdr(join + e), kJumpTol * scale / h)
        << "R = " << join;
    // One-sided second derivatives from the piece on each side, 1e-3 h away
    // from the join so that the difference stencil stays within one piece:
    // they agree to O(1e-3) of the scale if d2W/dr2 is continuous (it is
    // linear in R on each piece, so the offset costs 1.5e-3 at most).
    EXPECT_NEAR(d2(join - 1e-3 * h), d2(join + 1e-3 * h), 5e-3 * scale / (h * h)) << "R = " << join;
  }
}

// Property: dW/dr is the derivative of W (central differences at random r,
// step 1e-6 h: truncation ~1e-12, round-off ~1e-10 of the scale W(0)/h).
TEST(CubicSplineKernel, DerivativeMatchesFiniteDifferenceEq8) {
  constexpr Real kFdTol = 1e-8;
  const Real h = 0.0042;
  const CubicSplineKernel2D kernel(h);
  const Real scale = kernel.W(0.0) / h;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<Real> u(0.01 * h, 1.99 * h);
  for (int k = 0; k < 200; ++k) {
    const Real r = u(rng);
    const Real s = 1e-6 * h;
    const Real fd = (kernel.W(r + s) - kernel.W(r - s)) / (2 * s);
    EXPECT_NEAR(kernel.dWdr(r), fd, kFdTol * scale) << "r/h = " << r / h;
  }
}

// Property: grad_i W_ij = -grad_j W_ji (Eq. 7), bit for bit: the pair forces
// built on it are antisymmetric, so momentum is conserved exactly.
TEST(CubicSplineKernel, GradientIsAntisymmetricEq7) {
  const CubicSplineKernel2D kernel(0.0042);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<Real> u(-0.009, 0.009);
  for (int k = 0; k < 500; ++k) {
    const Real xi = u(rng), yi = u(rng), xj = u(rng), yj = u(rng);
    const Real r = std::hypot(xi - xj, yi - yj);
    const Vec2 gij = kernel.gradW(xi - xj, yi - yj, r);
    const Vec2 gji = kernel.gradW(xj - xi, yj - yi, r);
    EXPECT_EQ(gij.x, -gji.x);
    EXPECT_EQ(gij.y, -gji.y);
  }
}

// Property: grad_i W_ij points from i towards j (dW/dr < 0), the orientation
// that fixes the sign of the divergence of Eq. (3) (errata E-01).
TEST(CubicSplineKernel, GradientPointsFromITowardsJEq7) {
  const Real h = 0.0042;
  const CubicSplineKernel2D kernel(h);
  // i at the origin, j at (0.7h, 0.3h): grad_i W_ij . (x_j - x_i) > 0.
  const Real xj = 0.7 * h, yj = 0.3 * h;
  const Vec2 g = kernel.gradW(-xj, -yj, std::hypot(xj, yj));
  EXPECT_GT(g.x * xj + g.y * yj, 0.0);
  // Coincident particles: zero, not NaN.
  const Vec2 g0 = kernel.gradW(0.0, 0.0, 0.0);
  EXPECT_EQ(g0.x, 0.0);
  EXPECT_EQ(g0.y, 0.0);
}

// Property: W_and_F, the density pass's evaluation of W and F together
// (StepWorkspace::pair_F), gives the bits of W and of dWdr_over_r called
// apart, at r = 0, at both branch edges (r = h, 2h and the doubles beside
// them), beyond the support and at 1e5 random r in [0, 2.2h]: a change to
// one of the kernel's three copies of its polynomials that misses another
// fails here.
TEST(CubicSplineKernel, WAndFHaveTheBitsOfWAndDwdrOverR) {
  for (const Real h : {1.0, 0.0042}) {
    const CubicSplineKernel2D kernel(h);
    std::vector<Real> radii = {0.0, h, 2.0 * h, 3.0 * h, std::nextafter(h, 0.0), std::nextafter(h, 3.0 * h),
                               std::nextafter(2.0 * h, 0.0), std::nextafter(2.0 * h, 3.0 * h)};
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<Real> r_of(0.0, 2.2 * h);
    for (int k = 0; k < 100000; ++k) radii.push_back(r_of(rng));
    for (const Real r : radii) {
      Real F = -1;
      const Real W = kernel.W_and_F(r, F);
      ASSERT_EQ(W, kernel.W(r)) << "h = " << h << ", r = " << r;
      ASSERT_EQ(F, kernel.dWdr_over_r(r)) << "h = " << h << ", r = " << r;
    }
  }
}

}  // namespace
}  // namespace isph
