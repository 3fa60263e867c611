#include "isph/boundaries/free_surface.hpp"

#include <cmath>

namespace isph {

std::size_t flag_free_surface(ParticleSet& s, const NeighbourList& nl,
                              const CubicSplineKernel2D& kernel,
                              std::span<const Real> summation_density, Real rho0,
                              const FreeSurfaceParameters& params) {
  const auto n = static_cast<std::ptrdiff_t>(s.size());
  std::size_t fluid_flagged = 0;
#pragma omp parallel for schedule(static) reduction(+ : fluid_flagged)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    if (s.kind[i] == ParticleKind::Dummy) {
      s.free_surface[i] = 0;
      continue;
    }
    // book: surface_test
    bool surface = false;
    if (params.criterion == FreeSurfaceCriterion::Density) {
      surface = summation_density[i] <= params.beta * rho0;  // Eq. (§3.5a)
    } else {
      Real div_r = 0;
      for (const Index j : nl.of(i)) {
        const Real dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
        const Real r2 = dx * dx + dy * dy;
        // -(m_j/rho_j) r_ij . grad_i W_ij, with rho_j the nominal rho0
        div_r -= (s.m[j] / rho0) * kernel.dWdr_over_r(std::sqrt(r2)) * r2;
      }
      surface = div_r <= params.position_divergence_threshold;
    }
    s.free_surface[i] = surface ? 1 : 0;
    // book: end surface_test
    if (surface && s.kind[i] == ParticleKind::Fluid) ++fluid_flagged;
  }
  return fluid_flagged;
}

}  // namespace isph
