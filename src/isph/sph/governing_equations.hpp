/**
# §2 Governing equations

The paper models water as an incompressible, viscous, Newtonian fluid in two
dimensions, in the Lagrangian frame that moves with each fluid parcel:

    (1/rho) D rho / Dt + div V = 0                        Eq. (§2a), continuity
    D V / Dt = -(1/rho) grad P + g + (1/rho) div tau      Eq. (§2b), momentum

with tau the viscous stress of a Newtonian fluid, so that for constant dynamic
viscosity mu the last term is (mu/rho) lap V. The pressure P carries no
equation of state: incompressibility (D rho / Dt = 0, equivalently div V = 0)
is what fixes it. This is the difference between ISPH and weakly compressible
SPH, and §4 shows that the two projections enforce either the density form
(D rho/Dt = 0, projection 2) or the velocity form (div V = 0, projection 1) of
that one constraint.

Everything that follows is a discretisation of these two equations:
- kernel.hpp (§3.2) and sph_operators.hpp (§3.1) turn the continuous operators
  div, grad and lap into sums over neighbouring particles;
- neighbour_search.hpp (§3.4) finds those neighbours.

This file holds only the physical model: no algorithm.
*/
#pragma once

#include "isph/sph/types.hpp"

namespace isph {

/// The material and body-force parameters of Eq. (§2a)–(§2b).
struct FluidProperties {
  Real rho0 = 1000.0;  ///< reference (rest) density of water [kg/m^3]
  Real mu = 1.0e-3;    ///< dynamic viscosity of water at 20 C [Pa s]
  Vec2 g{0.0, -9.81};  ///< gravity [m/s^2]; y points up, so g_y < 0

  /// Kinematic viscosity nu = mu / rho0 [m^2/s], the "nu" of Eqs. (10), (16).
  [[nodiscard]] Real nu() const { return mu / rho0; }
};

}  // namespace isph
