/**
# §4–§5 The right-hand sides of the PPE, and why they are one equation

Substituting the correction V_{t+1} = V* - (dt/rho) grad P into the
incompressibility constraint gives the PPE of either projection:

- projection 1 asks div V_{t+1} = 0:
      div((1/rho) grad P) = div V* / dt                          Eq. (12)
- projection 2 asks rho_{t+1} = rho0, with rho* the density the predicted
  motion would produce:
      div((1/rho) grad P) = (rho0 - rho*) / (rho0 dt^2)           Eq. (19)

## The signs (errata E-01)
With grad_i W_ij pointing from i towards j (Eq. 7), the divergence of
Eq. (3) is div V_i = (1/rho_i) sum_j m_j (V_j - V_i) . grad_i W_ij and the
SPH continuity equation reads

    d rho_i/dt = -rho_i div V_i = sum_j m_j (V_i - V_j) . grad_i W_ij.

Projection 2's predicted density over one step from rho_t = rho0 is then
rho*_i = rho0 + dt sum_j m_j (V*_i - V*_j) . grad_i W_ij, and

    (rho0 - rho*_i)/(rho0 dt^2) = (1/(rho0 dt)) sum_j m_j (V*_j - V*_i) . grad_i W_ij   Eq. (20), (26)

which is the Ataie-Ashtiani & Shobeyri source the paper uses, with the sign
of the sum opposite to the print. Discretising Eq. (12) with Eq. (3):

    div V*_i / dt = (1/(rho_i dt)) sum_j m_j (V*_j - V*_i) . grad_i W_ij        Eq. (25)

again opposite to the printed (V_i - V_j). A converging flow has
div V* < 0 and so a *negative* source; the Laplacian on the left is
negative where P peaks, so the pressure comes out highest where the flow
converges and pushes it apart. (The solver stores both sides negated,
-A P = -b, poisson_solver.hpp: in that form a converging flow has a
positive right-hand side.) In a tank at rest under gravity V* = g dt is
uniform in the water, so b = 0 in the interior; b < 0 only where the falling
water meets the motionless wall (the bed's wall row and the two fluid rows
above it), and the pressure that comes out rises with depth
(`PressurePoisson.TankAtRestHasPressureRisingWithDepthSec4` in
tests/pressure/poisson_solver_test.cpp is the sign test; verification/hydrostatic_tank.cpp
follows it in time; paper/introduction.md, section 5, explains why the
wall rows make it hydrostatic).

## The equivalence of §5, exactly
Eqs. (25) and (26) differ only in the density that divides the sum: rho_i
in (25), rho0 in (26). Built from the same density they coincide to
round-off; otherwise b26_i = (rho_i / rho0) b25_i exactly
(tests/projections/projection_equivalence_test.cpp). The original Shao & Lo source,
Eq. (19) with rho* by summation (Eq. 2) at the predicted positions, is also
offered (`shao_lo_2003`); it is a different discretisation, and the paper's
equivalence does not cover it.

Each function fills b_i for every particle (boundary particles have V = 0,
and their nominal density rho0 in s.rho).
*/
#pragma once

#include <span>
#include <string_view>

#include "isph/sph/kernel.hpp"
#include "isph/sph/named_choice.hpp"
#include "isph/sph/neighbour_search.hpp"
#include "isph/sph/particles.hpp"
#include "isph/sph/types.hpp"

namespace isph {

/// The density-invariant sources, chosen by name.
enum class DensitySource { AtaieAshtianiShobeyri2008, ShaoLo2003 };
inline constexpr NameTable<DensitySource, 2> kDensitySources{
    {{"ataie_ashtiani_shobeyri_2008", DensitySource::AtaieAshtianiShobeyri2008},
     {"shao_lo_2003", DensitySource::ShaoLo2003}}};
[[nodiscard]] inline DensitySource density_source_from_name(std::string_view name) {
  return choose_by_name("density-invariant source", name, kDensitySources);
}
[[nodiscard]] inline const char* to_string(DensitySource d) { return name_of(d, kDensitySources); }

/// Projection 1's source: the paper's alone, or with the density term.
enum class DensityCorrection { None, Relaxed };
inline constexpr NameTable<DensityCorrection, 2> kDensityCorrections{
    {{"none", DensityCorrection::None}, {"relaxed", DensityCorrection::Relaxed}}};
[[nodiscard]] inline DensityCorrection density_correction_from_name(std::string_view name) {
  return choose_by_name("density correction", name, kDensityCorrections);
}
[[nodiscard]] inline const char* to_string(DensityCorrection d) { return name_of(d, kDensityCorrections); }

/// gamma of `relaxed`: the smallest spectral radius of the step's density map
/// (density_error_source.hpp).
inline constexpr Real kRelaxedDensityGain = 2.0 / 3.0;

/// Eq. (12) with Eq. (25): b_i = div V*_i / dt, divergence by Eq. (3) with s.rho.
/// With `pair_F`, the pairs' F_ij are read, not computed (divergence_difference).
void ppe_source_velocity_divergence(const ParticleSet& s, const NeighbourList& nl,
                                    const CubicSplineKernel2D& kernel, std::span<const Real> vx,
                                    std::span<const Real> vy, Real dt, std::span<Real> b,
                                    std::span<const Real> pair_F = {});

/// Eq. (20) = Eq. (26): b_i = (1/(rho0 dt)) sum_j m_j (V*_j - V*_i) . grad_i W_ij.
void ppe_source_density_invariant_aas2008(const ParticleSet& s, const NeighbourList& nl,
                                          const CubicSplineKernel2D& kernel,
                                          std::span<const Real> vx, std::span<const Real> vy,
                                          Real rho0, Real dt, std::span<Real> b);

/// Eq. (19): b_i = (rho0 - rho*_i) / (rho0 dt^2), rho* by summation.
void ppe_source_density_invariant_shaolo2003(std::span<const Real> rho_star, Real rho0, Real dt,
                                             std::span<Real> b);

}  // namespace isph
