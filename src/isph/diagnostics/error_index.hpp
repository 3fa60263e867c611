/**
# §4.3 The density error index, Eq. (24)

The paper measures how well a run keeps the water incompressible by the mean
relative density error over the N' interior fluid particles,

    E_d(t) = (1/N') sum_{i=1..N'} (rho_i(t) - rho0) / rho0,       Eq. (24)

with rho_i "from Eq. (20) with rho_{t+1} in place of rho*": the density the
continuity equation gives over one step of the velocity just computed,

    rho_i = rho0 + dt sum_j m_j (V_i - V_j) . grad_i W_ij

(errata E-01 for the sign, E-10 for this reading). Figures 8 and 9 plot it
for the interior particles and for all fluid particles. We record, every
step, both averages for this continuity density and for the summation
density of Eq. (2), and the mean of |rho - rho0|/rho0 over the interior
(summation), which, unlike Eq. (24), cannot hide errors of opposite sign.

Interior: fluid particles not flagged as free surface (free_surface.hpp).
*/
#pragma once

#include <span>

#include "isph/sph/kernel.hpp"
#include "isph/sph/neighbour_search.hpp"
#include "isph/sph/particles.hpp"
#include "isph/sph/types.hpp"

namespace isph {

struct DensityErrorIndex {
  Real interior_continuity = 0;  ///< Eq. (24) as the paper defines it (Fig. 8)
  Real all_continuity = 0;       ///< the same over all fluid particles (Fig. 9)
  Real interior_summation = 0;   ///< Eq. (24) with the density of Eq. (2)
  Real all_summation = 0;
  Real interior_mean_abs_summation = 0;  ///< mean |rho - rho0| / rho0, interior, Eq. (2)
  std::size_t interior_count = 0, fluid_count = 0;
};

/// Evaluate every variant for the state in s (positions, velocities, flags),
/// with `summation_density` from Eq. (2) at the same positions and the step dt.
[[nodiscard]] DensityErrorIndex density_error_index(const ParticleSet& s, const NeighbourList& nl,
                                                    const CubicSplineKernel2D& kernel,
                                                    std::span<const Real> summation_density,
                                                    Real rho0, Real dt);

/// The same from the continuity rates sum_j m_j (V_i - V_j) . grad_i W_ij of
/// every particle, computed elsewhere (viscous_acceleration_and_continuity_rate
/// computes them in the viscous term's pass): the bits of density_error_index.
[[nodiscard]] DensityErrorIndex density_error_index_from_rates(const ParticleSet& s,
                                                               std::span<const Real> continuity_rate,
                                                               std::span<const Real> summation_density,
                                                               Real rho0, Real dt);

}  // namespace isph
