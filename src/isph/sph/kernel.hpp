/**
# §3.2–§3.3 The smoothing kernel

SPH replaces a field f by its kernel average, Eq. (1):

    <f(x)> = sum_j (m_j / rho_j) f(x_j) W(x - x_j, h),

so the kernel W decides the accuracy and the stability of every operator that
follows. The paper uses Monaghan's cubic B-spline in its 2-D normalisation,
Eq. (8), with R = r/h:

    W(R) = 10/(7 pi h^2) (1 - 3/2 R^2 + 3/4 R^3)   0 <= R < 1
         = 10/(28 pi h^2) (2 - R)^3                1 <= R < 2
         = 0                                       R >= 2

It is C2 (W, dW/dr and d2W/dr2 are continuous at R = 1 and R = 2), positive,
and integrates to one over the plane; tests/sph/kernel_test.cpp proves each of
these. Its support is a disc of radius 2h, the "influence radius" kh with
k = 2 of §3.3, which is also the cell size of the neighbour search (§3.4).

§3.3 chooses h so that the initial interior density equals rho0 and states the
result as 1.2 times the initial particle spacing; we read that as h = 1.2 dx
(errata E-04 records the alternative reading, support = 1.2 dx, and why we
reject it). On a square lattice h = 1.2 dx gives a summation density of
0.99976 rho0 (tests/sph/sph_operators_test.cpp).

The gradient, Eq. (7), is taken with respect to the position of particle i:

    grad_i W_ij = (dW/dr) (x_i - x_j) / r_ij.

Because dW/dr < 0 inside the support, grad_i W_ij points from i towards j.
This orientation fixes the sign of every divergence in the suite (errata E-01).

The class is header-only and branch-light: it is evaluated in the innermost
loops, about 20 times per particle per operator.
*/
#pragma once

#include <cmath>
#include <numbers>

#include "isph/sph/types.hpp"

namespace isph {

class CubicSplineKernel2D {
 public:
  /// h: smoothing length [m], h > 0.
  explicit CubicSplineKernel2D(Real h)
      : h_(h), inv_h_(1.0 / h), sigma_(10.0 / (7.0 * std::numbers::pi * h * h)) {}

  [[nodiscard]] Real h() const { return h_; }

  /// Radius beyond which W and grad W vanish: kh with k = 2 (§3.3).
  [[nodiscard]] Real support_radius() const { return 2.0 * h_; }

  // book: kernel_eq8
  /// Eq. (8): W(r) for r >= 0.
  [[nodiscard]] Real W(Real r) const {
    const Real q = r * inv_h_;
    if (q < 1.0) return sigma_ * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    if (q < 2.0) {
      const Real t = 2.0 - q;
      return 0.25 * sigma_ * t * t * t;
    }
    return 0.0;
  }

  /// dW/dr of Eq. (8), the radial derivative used by Eq. (7).
  [[nodiscard]] Real dWdr(Real r) const {
    const Real q = r * inv_h_;
    if (q < 1.0) return sigma_ * inv_h_ * (-3.0 * q + 2.25 * q * q);
    if (q < 2.0) {
      const Real t = 2.0 - q;
      return -0.75 * sigma_ * inv_h_ * t * t;
    }
    return 0.0;
  }
  // book: end kernel_eq8

  /// Eq. (7): grad_i W_ij, with (dx, dy) = x_i - x_j and r = |x_i - x_j|.
  /// Coincident particles (r = 0) get a zero gradient: the direction is
  /// undefined and dW/dr(0) = 0 anyway.
  [[nodiscard]] Vec2 gradW(Real dx, Real dy, Real r) const {
    if (r <= 0.0) return {0.0, 0.0};
    const Real f = dWdr(r) / r;
    return {f * dx, f * dy};
  }

  /// F_ij = (dW/dr) / r, so that grad_i W_ij = F_ij (x_i - x_j). Operators use
  /// it to avoid a square root per pair where only r^2 is known.
  [[nodiscard]] Real dWdr_over_r(Real r) const { return r > 0.0 ? dWdr(r) / r : 0.0; }

  /// W(r), and F = dWdr_over_r(r) into `F`, from one q and one branch: the
  /// bits of the two calls (the same expressions, in the same order).
  [[nodiscard]] Real W_and_F(Real r, Real& F) const {
    const Real q = r * inv_h_;
    if (q < 1.0) {
      F = r > 0.0 ? sigma_ * inv_h_ * (-3.0 * q + 2.25 * q * q) / r : 0.0;
      return sigma_ * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    }
    if (q < 2.0) {
      const Real t = 2.0 - q;
      F = -0.75 * sigma_ * inv_h_ * t * t / r;
      return 0.25 * sigma_ * t * t * t;
    }
    F = 0.0;
    return 0.0;
  }

 private:
  Real h_;
  Real inv_h_;
  Real sigma_;  // 10 / (7 pi h^2), the 2-D normalisation of Eq. (8)
};

}  // namespace isph
