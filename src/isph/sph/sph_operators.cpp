#include "isph/sph/sph_operators.hpp"

#include <cmath>
#include <cstddef>

#include "isph/sph/balanced_rows.hpp"

namespace isph {

// book: density_summation
void density_summation(const ParticleSet& s, const NeighbourList& nl,
                       const CubicSplineKernel2D& kernel, std::span<Real> rho_out,
                       std::span<Real> pair_F_out) {
  const Real w0 = kernel.W(0.0);
  if (pair_F_out.empty()) {
    for_each_particle_balanced(nl, s.size(), [&](std::size_t i) {
      Real rho = s.m[i] * w0;  // the self term j = i of Eq. (2)
      for (const Index j : nl.of(i)) {
        const Real dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
        rho += s.m[j] * kernel.W(std::sqrt(dx * dx + dy * dy));  // Eq. (2)
      }
      rho_out[i] = rho;
    });
    return;
  }
  // book: end density_summation
  // The same sums, and each pair's F_ij from the same q and branch of the
  // kernel as its W_ij (W_and_F), for the passes that follow (pair_F).
  check_pair_F(pair_F_out, nl, "density_summation");  // it would write past a shorter one
  for_each_particle_balanced(nl, s.size(), [&](std::size_t i) {
    Real rho = s.m[i] * w0;
    const auto first = static_cast<std::size_t>(nl.offset[i]);
    const std::span<const Index> list = nl.of(i);
    for (std::size_t q = 0; q < list.size(); ++q) {
      const Index j = list[q];
      const Real dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      rho += s.m[j] * kernel.W_and_F(std::sqrt(dx * dx + dy * dy), pair_F_out[first + q]);
    }
    rho_out[i] = rho;
  });
}

// book: divergence_difference
void divergence_difference(const ParticleSet& s, const NeighbourList& nl,
                           const CubicSplineKernel2D& kernel, std::span<const Real> fx,
                           std::span<const Real> fy, std::span<Real> div_out,
                           std::span<const Real> pair_F) {
  check_pair_F(pair_F, nl, "divergence_difference");
  for_each_particle_balanced(nl, s.size(), [&](std::size_t i) {
    Real sum = 0;
    const auto first = static_cast<std::size_t>(nl.offset[i]);
    const std::span<const Index> list = nl.of(i);
    for (std::size_t q = 0; q < list.size(); ++q) {
      const Index j = list[q];
      const Real dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      const Real F = pair_F_or_computed(pair_F, first + q, kernel, dx * dx + dy * dy);  // grad_i W_ij = F r_ij
      sum += s.m[j] * F * ((fx[j] - fx[i]) * dx + (fy[j] - fy[i]) * dy);  // Eq. (3)
    }
    div_out[i] = sum / s.rho[i];
  });
}
// book: end divergence_difference

void divergence_symmetric(const ParticleSet& s, const NeighbourList& nl,
                          const CubicSplineKernel2D& kernel, std::span<const Real> fx,
                          std::span<const Real> fy, std::span<Real> div_out) {
  for_each_particle_balanced(nl, s.size(), [&](std::size_t i) {
    const Real inv_rho_i2 = 1.0 / (s.rho[i] * s.rho[i]);
    Real sum = 0;
    for (const Index j : nl.of(i)) {
      const Real dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      const Real F = kernel.dWdr_over_r(std::sqrt(dx * dx + dy * dy));
      const Real inv_rho_j2 = 1.0 / (s.rho[j] * s.rho[j]);
      const Real gx = fx[j] * inv_rho_j2 + fx[i] * inv_rho_i2;  // f_j/rho_j^2 + f_i/rho_i^2
      const Real gy = fy[j] * inv_rho_j2 + fy[i] * inv_rho_i2;
      sum += s.m[j] * F * (gx * dx + gy * dy);  // Eqs. (4)/(5)
    }
    div_out[i] = s.rho[i] * sum;
  });
}

namespace {
// The pass of Eq. (6)'s viscous term and of the continuity rate
// sum_j m_j (V_i - V_j) . grad_i W_ij (E_d's, Eq. 20): either or both, each
// summed as it is alone, so the fused pass has the bits of the two apart.
template <bool kViscous, bool kRate>
void viscous_and_rate_pass(const ParticleSet& s, const NeighbourList& nl, const CubicSplineKernel2D& kernel,
                           Real mu, Real eta, std::span<const Real> vx, std::span<const Real> vy,
                           std::span<Real> ax_out, std::span<Real> ay_out, bool fluid_only,
                           std::span<Real> rate_out, std::span<const Real> pair_F) {
  check_pair_F(pair_F, nl, "viscous_and_rate_pass");
  const Real eta2 = eta * eta;
  const Real mu_i_plus_mu_j = 2.0 * mu;  // constant viscosity
  for_each_particle_balanced(nl, s.size(), [&](std::size_t i) {
    Real ax = 0, ay = 0, rate = 0;
    // book: viscous_and_rate_pair
    const auto first = static_cast<std::size_t>(nl.offset[i]);
    const std::span<const Index> list = nl.of(i);
    for (std::size_t q = 0; q < list.size(); ++q) {
      const Index j = list[q];
      const Real dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      const Real r2 = dx * dx + dy * dy;
      const Real F = pair_F_or_computed(pair_F, first + q, kernel, r2);
      if constexpr (kRate) rate += s.m[j] * F * ((vx[i] - vx[j]) * dx + (vy[i] - vy[j]) * dy);  // Eq. (20)
      if constexpr (kViscous) {
        if (fluid_only && s.kind[j] != ParticleKind::Fluid) continue;
        const Real rho_sum = s.rho[i] + s.rho[j];
        // Eq. (6): 4 m_j (mu_i + mu_j) (r_ij . grad_i W_ij) / ((rho_i+rho_j)^2 (r^2+eta^2))
        const Real c = 4.0 * s.m[j] * mu_i_plus_mu_j * (F * r2) / (rho_sum * rho_sum * (r2 + eta2));
        ax += c * (vx[i] - vx[j]);
        ay += c * (vy[i] - vy[j]);
      }
    }
    // book: end viscous_and_rate_pair
    if constexpr (kViscous) {
      ax_out[i] = ax;
      ay_out[i] = ay;
    }
    if constexpr (kRate) rate_out[i] = rate;
  });
}
}  // namespace

void viscous_acceleration(const ParticleSet& s, const NeighbourList& nl,
                          const CubicSplineKernel2D& kernel, Real mu, Real eta,
                          std::span<const Real> vx, std::span<const Real> vy,
                          std::span<Real> ax_out, std::span<Real> ay_out, bool fluid_only,
                          std::span<const Real> pair_F) {
  viscous_and_rate_pass<true, false>(s, nl, kernel, mu, eta, vx, vy, ax_out, ay_out, fluid_only, {}, pair_F);
}

void continuity_rate(const ParticleSet& s, const NeighbourList& nl, const CubicSplineKernel2D& kernel,
                     std::span<Real> rate_out) {
  viscous_and_rate_pass<false, true>(s, nl, kernel, 0, 0, s.vx, s.vy, {}, {}, false, rate_out, {});
}

void viscous_acceleration_and_continuity_rate(const ParticleSet& s, const NeighbourList& nl,
                                              const CubicSplineKernel2D& kernel, Real mu, Real eta,
                                              std::span<Real> ax_out, std::span<Real> ay_out, bool fluid_only,
                                              std::span<Real> rate_out, std::span<const Real> pair_F) {
  viscous_and_rate_pass<true, true>(s, nl, kernel, mu, eta, s.vx, s.vy, ax_out, ay_out, fluid_only, rate_out,
                                    pair_F);
}

}  // namespace isph
