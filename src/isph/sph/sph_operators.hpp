/**
# §3.1 SPH approximations of the operators

With the kernel of §3.2 and the neighbours of §3.4, the continuous operators
of §2 become sums over neighbours. Notation: r_ij = x_i - x_j, r = |r_ij|,
grad_i W_ij from Eq. (7), V_ij = V_i - V_j, m_j the particle mass.

- Eq. (2), density by summation:     rho_i = sum_j m_j W_ij (j = i included)
- Eq. (3), divergence, difference form:
      div f_i = (1/rho_i) sum_j m_j (f_j - f_i) . grad_i W_ij
  Exact for a linear field on a full neighbourhood, zero for a constant one.
  Eq. (3) as printed carries (f_j - f_i); note it: the paper's later Eqs. (20),
  (25), (26) print (V_i - V_j) instead (errata E-01).
- Eqs. (4)/(5), divergence, symmetric form:
      div f_i = rho_i sum_j m_j (f_j/rho_j^2 + f_i/rho_i^2) . grad_i W_ij
  (Eq. (5) is Eq. (4) for f = V; the print drops m_j, errata E-02). It is not
  zero for a constant field near a boundary, because sum_j m_j grad_i W_ij only
  vanishes on a full, symmetric neighbourhood.
- Eq. (6), laminar viscous term (Morris-type):
      (mu/rho) lap V_i = sum_j 4 m_j (mu_i + mu_j) (r_ij . grad_i W_ij)
                         / ((rho_i + rho_j)^2 (r^2 + eta^2)) V_ij,  eta = 0.1 h.
  eta keeps the denominator away from zero for close pairs.
- The pressure gradient the projections use, the symmetric form
      (1/rho_i) grad P_i = sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2) grad_i W_ij,
  which is Eq. (4) written for a gradient. We choose it over the difference
  form (1/rho_i^2) sum_j m_j (P_j - P_i) grad_i W_ij because it is the form of
  both papers the projections come from [ShaoLo2003, Eq. (11)]
  [CumminsRudman1999, §3] and because it is antisymmetric in i and j: the
  pressure force of i on j is minus that of j on i, so the pressure forces
  conserve linear momentum exactly. On a full neighbourhood both forms are
  exact for a linear pressure; at the free surface (P_i = 0, half a
  neighbourhood) both give half the true gradient, which is what the doubling
  of §3.5 corrects.

Each operator evaluates every particle i of the set (fluid, wall and dummy);
the caller reads the entries it needs. Inputs and outputs are plain arrays so
that tests can feed manufactured fields. Loops run in parallel over i with
OpenMP; each i writes only its own entry, so results do not depend on the
thread count.
*/
#pragma once

#include <cmath>
#include <span>
#include <stdexcept>
#include <string>

#include "isph/sph/balanced_rows.hpp"
#include "isph/sph/kernel.hpp"
#include "isph/sph/neighbour_search.hpp"
#include "isph/sph/particles.hpp"
#include "isph/sph/types.hpp"

namespace isph {

/// eta of Eqs. (6), (27), (28): 0.1 h, as the paper (after [Monaghan1992]).
[[nodiscard]] inline Real default_eta(const CubicSplineKernel2D& kernel) {
  return 0.1 * kernel.h();
}

/// Eq. (2): rho_i = sum_j m_j W_ij over the neighbours and i itself.
/// With `pair_F_out` (one entry per pair of nl, in nl's order) it also keeps
/// F_ij = (dW/dr)/r of every pair, grad_i W_ij = F_ij r_ij, for the passes
/// that follow at the same positions (pair_F below): W and F share the
/// pair's square root and the kernel's branch (CubicSplineKernel2D::W_and_F).
void density_summation(const ParticleSet& s, const NeighbourList& nl,
                       const CubicSplineKernel2D& kernel, std::span<Real> rho_out,
                       std::span<Real> pair_F_out = {});

/// Eq. (3): difference-form divergence of (fx, fy), using s.rho and s.m,
/// with the pairs' F_ij read from `pair_F` where it is given (pair_F below).
void divergence_difference(const ParticleSet& s, const NeighbourList& nl,
                           const CubicSplineKernel2D& kernel, std::span<const Real> fx,
                           std::span<const Real> fy, std::span<Real> div_out,
                           std::span<const Real> pair_F = {});

/// The F_ij a pass reads instead of computing (`pair_F`: empty, or one per
/// pair of nl, kept by density_summation at these very positions):
/// the same function of the same r_ij, so the same bits.
/// Throws std::logic_error naming `where` if pair_F is neither empty nor
/// one entry per pair of nl (F_ij of another list would be read as this one's).
inline void check_pair_F(std::span<const Real> pair_F, const NeighbourList& nl, const char* where) {
  if (!pair_F.empty() && pair_F.size() != nl.pair_count()) {
    throw std::logic_error(std::string(where) + ": pair_F is not of this neighbour list");
  }
}
[[nodiscard]] inline Real pair_F_or_computed(std::span<const Real> pair_F, std::size_t pair,
                                             const CubicSplineKernel2D& kernel, Real r2) {
  return pair_F.empty() ? kernel.dWdr_over_r(std::sqrt(r2)) : pair_F[pair];
}

/// Eqs. (4)/(5): symmetric-form divergence of (fx, fy), using s.rho and s.m.
void divergence_symmetric(const ParticleSet& s, const NeighbourList& nl,
                          const CubicSplineKernel2D& kernel, std::span<const Real> fx,
                          std::span<const Real> fy, std::span<Real> div_out);

/// Eq. (6): (mu/rho) lap V of the velocity (vx, vy), constant viscosity mu.
/// With `fluid_only`, wall and dummy neighbours are left out (free-slip walls);
/// with `pair_F`, the pairs' F_ij are read, not computed (pair_F below).
void viscous_acceleration(const ParticleSet& s, const NeighbourList& nl,
                          const CubicSplineKernel2D& kernel, Real mu, Real eta,
                          std::span<const Real> vx, std::span<const Real> vy,
                          std::span<Real> ax_out, std::span<Real> ay_out, bool fluid_only = false,
                          std::span<const Real> pair_F = {});

/// The continuity rate of every particle, rate_i = sum_j m_j (V_i - V_j) .
/// grad_i W_ij with V = (s.vx, s.vy): Eq. (20)'s right-hand side, which E_d
/// of Eq. (24) reads (error_index.hpp).
void continuity_rate(const ParticleSet& s, const NeighbourList& nl, const CubicSplineKernel2D& kernel,
                     std::span<Real> rate_out);

/// viscous_acceleration and, in the same pass over the pairs, the continuity
/// rate of every particle, rate_i = sum_j m_j (V_i - V_j) . grad_i W_ij
/// (Eq. 20's right-hand side, which E_d of Eq. (24) reads: error_index.hpp),
/// each to the bits of its own pass. The state at the end of a step is the
/// one the next step's viscous term reads, so one pass serves both
/// (StepWorkspace::error_index_and_next_viscous).
void viscous_acceleration_and_continuity_rate(const ParticleSet& s, const NeighbourList& nl,
                                              const CubicSplineKernel2D& kernel, Real mu, Real eta,
                                              std::span<Real> ax_out, std::span<Real> ay_out, bool fluid_only,
                                              std::span<Real> rate_out, std::span<const Real> pair_F = {});

/// (1/rho) grad P in the symmetric form (see the header), where particle i
/// reads the pressure of neighbour j as p_seen(i, j) (a dummy's depends on
/// who looks, boundaries.hpp). Inline template: one loop for every caller.
// book: pressure_gradient
template <class PressureSeen>
void pressure_gradient_over_rho_seen(const ParticleSet& s, const NeighbourList& nl,
                                     const CubicSplineKernel2D& kernel, std::span<const Real> p,
                                     PressureSeen&& p_seen, std::span<Real> gx_out,
                                     std::span<Real> gy_out, std::span<const Real> pair_F = {}) {
  check_pair_F(pair_F, nl, "pressure_gradient_over_rho_seen");
  for_each_particle_balanced(nl, s.size(), [&](std::size_t i) {
    const Real pi_over_rho_i2 = p[i] / (s.rho[i] * s.rho[i]);
    Real gx = 0, gy = 0;
    const auto first = static_cast<std::size_t>(nl.offset[i]);
    const std::span<const Index> list = nl.of(i);
    for (std::size_t q = 0; q < list.size(); ++q) {
      const Index j = list[q];
      const Real dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      const Real F = pair_F_or_computed(pair_F, first + q, kernel, dx * dx + dy * dy);
      const Real c = s.m[j] * (pi_over_rho_i2 + p_seen(i, j) / (s.rho[j] * s.rho[j])) * F;
      gx += c * dx;  // [ShaoLo2003, Eq. (11)]: m_j (P_i/rho_i^2 + P_j/rho_j^2) grad_i W_ij
      gy += c * dy;
    }
    gx_out[i] = gx;
    gy_out[i] = gy;
  });
}
// book: end pressure_gradient

/// (1/rho) grad P in the symmetric form, of the pressure p as it stands.
inline void pressure_gradient_over_rho(const ParticleSet& s, const NeighbourList& nl,
                                       const CubicSplineKernel2D& kernel, std::span<const Real> p,
                                       std::span<Real> gx_out, std::span<Real> gy_out) {
  pressure_gradient_over_rho_seen(
      s, nl, kernel, p, [&p](std::size_t, Index j) { return p[j]; }, gx_out, gy_out);
}

}  // namespace isph
