/**
# What a run measures of the flow (§6)

The paper compares ISPH with VOF through the free-surface elevation
(Fig. 4, Table 2, Fig. 10), and discusses the jet under the gate (Fig. 6,
V = sqrt(2 g h)). These functions measure the same things on a particle set:

- the **free-surface elevation** y(x) at fixed stations, defined as a VOF
  user would: the highest y at which the kernel-interpolated fluid fraction
      phi(x, y) = sum_{fluid j} (m_j / rho0) W(|x - x_j|)
  equals 1/2 (phi = 0.99976 inside the water at h = 1.2 dx, 0 in the air),
  the analogue of the alpha = 0.5 iso-line. Stations inside a solid are
  skipped, so nothing is interpolated across the gate; a station with no
  water reports NaN. (paper/errata.md, E-16.)
- the **front position**: the largest x of the fluid particles on the bed
  (within 2.5 dx of it);
- the **discharge** per unit width through a vertical section x = x_s:
  q = sum_{|x_j - x_s| < dx} (m_j/rho0) u_j / (2 dx) [m^2/s].
- the **pressure noise**: the particle-to-particle scatter of the pressure
  that a smooth field does not have (not a measure of the paper's; the
  one of paper/chapters/wcsph.md, where pressure_noise.py computes it from
  a particles CSV):
      noise = sqrt( (1/N) sum_i (P_i - <P>_i)^2 ) / P_ref,
      <P>_i = sum_{j != i} W_ij P_j / sum_{j != i} W_ij,
  i over the N fluid particles not flagged as free surface, j over the
  fluid particles within the support of W (Eq. 8); P_ref = rho0 g H.
  A pressure linear in x and y has <P>_i = P_i wherever i's neighbours sit
  symmetrically about it, so on a lattice the measure is zero for a
  hydrostatic column away from its boundaries.
*/
#pragma once

#include <string>
#include <vector>

#include "isph/sph/kernel.hpp"
#include "isph/sph/particles.hpp"
#include "isph/sph/types.hpp"

namespace isph {

/// y of the phi = 1/2 surface above each station (NaN where dry).
/// `skip` lists x intervals [a, b] (solid plates) where no station is taken.
struct SurfaceProfile {
  std::vector<Real> x, y;
};
[[nodiscard]] SurfaceProfile free_surface_profile(const ParticleSet& s, const CubicSplineKernel2D& kernel,
                                                  Real rho0, Real x0, Real x1, Real spacing,
                                                  const std::vector<std::pair<Real, Real>>& skip);

/// The RMS difference of two surface profiles, the measure of Table 2 and
/// Fig. 10, defined here once: profile b is interpolated linearly in x onto
/// the stations of a (stations of a outside b's range are left out; between
/// a wet and a dry column of b, the nearer one counts); at each
/// station where either is wet, a dry profile counts as the bed (y = 0), and
/// the RMS is taken over those stations. Returns NaN if no station is wet.
[[nodiscard]] Real profile_rms_difference(const SurfaceProfile& a, const SurfaceProfile& b);

/// Read a profile written by surface_csv or the VOF extractor ("x,y" rows
/// after '#' comment lines and the header; "nan" = dry).
[[nodiscard]] SurfaceProfile read_surface_csv(const std::string& path);

/// Largest x of the fluid on the bed (y < bed + 2.5 dx); -inf if none.
[[nodiscard]] Real front_position(const ParticleSet& s, Real bed_y, Real dx);

/// Discharge per unit width through x = x_section [m^2/s].
[[nodiscard]] Real discharge(const ParticleSet& s, Real x_section, Real dx, Real rho0);

/// The pressure noise of s (see above), over reference_pressure (rho0 g H);
/// NaN if no interior fluid particle has a fluid neighbour.
[[nodiscard]] Real pressure_noise(const ParticleSet& s, const CubicSplineKernel2D& kernel, Real reference_pressure);

}  // namespace isph
