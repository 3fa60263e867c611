#include "isph/pressure/ppe_source.hpp"

#include <cmath>

#include "isph/sph/balanced_rows.hpp"
#include "isph/sph/sph_operators.hpp"

namespace isph {

// book: velocity_divergence
void ppe_source_velocity_divergence(const ParticleSet& s, const NeighbourList& nl,
                                    const CubicSplineKernel2D& kernel, std::span<const Real> vx,
                                    std::span<const Real> vy, Real dt, std::span<Real> b,
                                    std::span<const Real> pair_F) {
  divergence_difference(s, nl, kernel, vx, vy, b, pair_F);  // Eq. (3)
  for (auto& v : b) v /= dt;                         // Eq. (25)
}
// book: end velocity_divergence

// book: density_invariant
void ppe_source_density_invariant_aas2008(const ParticleSet& s, const NeighbourList& nl,
                                          const CubicSplineKernel2D& kernel,
                                          std::span<const Real> vx, std::span<const Real> vy,
                                          Real rho0, Real dt, std::span<Real> b) {
  // Written out as its own sum, not as a rescaled Eq. (25), so that the
  // equivalence test compares two independent evaluations.
  const Real factor = 1.0 / (rho0 * dt);
  for_each_particle_balanced(nl, s.size(), [&](std::size_t i) {
    Real sum = 0;
    for (const Index j : nl.of(i)) {
      const Real dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      const Real F = kernel.dWdr_over_r(std::sqrt(dx * dx + dy * dy));
      sum += s.m[j] * F * ((vx[j] - vx[i]) * dx + (vy[j] - vy[i]) * dy);  // m_j V*_ji . grad_i W_ij
    }
    b[i] = factor * sum;  // Eq. (20), (26), sign of errata E-01
  });
}
// book: end density_invariant

void ppe_source_density_invariant_shaolo2003(std::span<const Real> rho_star, Real rho0, Real dt,
                                             std::span<Real> b) {
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = (rho0 - rho_star[i]) / (rho0 * dt * dt);  // Eq. (19)
}

}  // namespace isph
