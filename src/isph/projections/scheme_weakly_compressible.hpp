/**
# A weakly compressible SPH (WCSPH) baseline on the same particles

The paper dismisses weakly compressible SPH for gates in one sentence (§1).
This scheme lets the suite test that claim: the same kernel (Eq. 8), the same
neighbour search, the same wall and dummy particles and the same repulsive
force (boundaries.hpp), the same scenes, with the pressure from an equation
of state instead of a Poisson equation. It is chosen by name
(`method.scheme = weakly_compressible`) and runs through the same
Simulation::step as the projections, as a table of phases.

The equations, for fluid particle i and its neighbours j (r_ij = r_i - r_j,
V_ij = V_i - V_j, grad_i W_ij = F_ij r_ij with F_ij = W'(r)/r, Eq. 7):

    p_i = B ((rho_i / rho0)^gamma - 1)                              [Monaghan1994]
    drho_i/dt = sum_j m_j V_ij . grad_i W_ij                        [Monaghan1992]
              + 2 delta h c0 sum_j (m_j / rho_j) (rho_j - rho_i)
                    (r_ji . grad_i W_ij) / |r_ij|^2   (fluid j only) [MolteniColagrossi2009]
    dV_i/dt   = - sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad_i W_ij   [Monaghan1992]
              + (mu/rho) lap V_i (Eq. 6) + wall repulsion (E-08) + g
    Pi_ij     = - alpha c0 h mu_ij / rho_ij   if V_ij . r_ij < 0, else 0,
    mu_ij     = V_ij . r_ij / (|r_ij|^2 + 0.01 h^2),  rho_ij = (rho_i + rho_j) / 2   [Monaghan1992]

Walls. Wall particles (type 1) do not carry a density of their own; their
pressure is extrapolated from the fluid around them with the hydrostatic
term of a wall at rest [Adami2012],

    p_w = (sum_f p_f W_wf + g . sum_f rho_f (r_w - r_f) W_wf) / sum_f W_wf,

and a dummy (type 2) seen from particle i carries the pressure of its facing
wall w (the wall nearest to i among its candidates, errata E-15, the ISPH's
own map) continued hydrostatically to the dummy:

    p_d = p_w + rho0 g . (r_d - r_w).

Both are clamped at p >= 0: a wall that pulls (negative pressure) holds
water on it instead of letting it go, the detachment the paper names (a
dummy wall with negative pressure sucking fluid up is a known failure of
this wall model in other codes). Walls and dummies keep the density rho0
(errata E-11, as in the ISPH) and V = 0; they enter the continuity sum with
V_j = 0, and are left out of the delta term, whose one-sided sum at a wall
would otherwise pull the hydrostatic density excess of the bottom layer
into the wall. The hydrostatic continuation here is the one the ISPH cannot
use (boundaries.hpp: it counts the wall flux twice in the PPE); an explicit
scheme has no PPE flux to count.

Time integration: a two-stage predictor-corrector, explicit midpoint for V
and rho and the trapezoidal rule for r (the "symplectic" form of
[Monaghan2005] as weakly compressible codes use it; we update rho linearly):

    r^(n+1/2) = r^n + dt/2 V^n,   V^(n+1/2) = V^n + dt/2 a^n,   rho^(n+1/2) = rho^n + dt/2 D^n
    V^(n+1)   = V^n + dt a^(n+1/2),   rho^(n+1) = rho^n + dt D^(n+1/2)
    r^(n+1)   = r^n + dt (V^n + V^(n+1)) / 2

with (a, D) = (dV/dt, drho/dt) evaluated at the state named. The rates at
t^n are evaluated by time_step(), because the time-step limits
(weakly_compressible_model.hpp) need the accelerations; the first phase of
the table names them. Two evaluations per step, and nothing is carried from
one step to the next but r, V and rho: a resumed run continues bit for bit.

At the start (Simulation's constructor) the fluid density is set
hydrostatic, rho_i = tait_density(rho0 |g| (y_top - y_i)), with y_top half a
spacing above the highest fluid particle: a tank at rest starts at rest.

Not used by this scheme: the free-surface flag and the PPE (the flags and the
summation density are still computed at the end of each step, for the
outputs and E_d of Eq. (24)).
*/
#pragma once

#include "isph/projections/projection.hpp"

namespace isph {

class WeaklyCompressibleScheme final : public Projection {
 public:
  [[nodiscard]] std::string_view name() const override { return "weakly_compressible"; }
  [[nodiscard]] std::span<const StepPhase> phases() const override;
  /// Evaluates the rates at t (kept for the first phase), then the least of
  /// the acoustic, viscous and force limits and the scene's cap.
  [[nodiscard]] Real time_step(StepWorkspace& ws, StepReport& r) const override;
};

/// The speed of sound a run uses: the key's value (std::invalid_argument if
/// it is not positive), or when it is not given, 10 sqrt(2 |g| H) with H the height of the highest fluid particle above the
/// lowest in s (the state at the start). Throws std::invalid_argument if
/// that gives no positive speed (no fluid, or a single row without gravity).
[[nodiscard]] Real resolve_sound_speed(const WcsphParameters& w, const FluidProperties& fluid,
                                       const ParticleSet& s);

/// Set the fluid densities and pressures of s hydrostatic under the surface
/// half a spacing dx above the highest fluid particle (see the header).
void set_hydrostatic_start(ParticleSet& s, const FluidProperties& fluid, Real B, Real gamma, Real dx);

/// p = B ((rho/rho0)^gamma - 1) for every fluid particle [Monaghan1994].
void apply_equation_of_state(ParticleSet& s, Real rho0, Real B, Real gamma);

/// The wall pressures of [Adami2012] and the dummies' (for output: their
/// facing wall's, continued hydrostatically), clamped at 0.
void apply_wall_pressure(ParticleSet& s, const NeighbourList& nl, const CubicSplineKernel2D& kernel,
                         const BoundaryMap& map, const FluidProperties& fluid);

/// The rates (dV/dt, drho/dt) of every fluid particle at the workspace's
/// state, into ws.explicit_step.{ax, ay, drho}, and the largest |dV/dt|.
/// The pressures must be those of the state (apply_equation_of_state,
/// apply_wall_pressure). The repulsion's cap uses the scene's dt cap.
void evaluate_rates(StepWorkspace& ws);

}  // namespace isph
