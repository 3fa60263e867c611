/**
# Where the free-surface condition P = 0 sits (errata E-13)

§3.5 of the paper puts the Dirichlet condition P = 0 *on* the surface
particles: they are not unknowns of the PPE, and their pressure gradient is
doubled. Errata E-13 measures what this does to a tank at rest: a top row at
P = 0 pushes nothing sideways (its zig-zag stiffness on itself is -46 s^-2),
the second row couples to it strongly through the pair force (-1596 and
-798 s^-2), and the 2 x 2 stiffness of the top two rows has a positive
eigenvalue: the surface layer overturns at 18 /s.

The alternatives, chosen by name (`method.free_surface_pressure`):

- `dirichlet_on_particles` (the paper's, the default): as above.
- `air_ghost`: P = 0 is imposed on the (absent) air just outside the water,
  not on the surface particles. A surface particle stays a PPE unknown; the
  part of its kernel support that is empty is taken as filled with ghost
  particles of its own kind at P = 0, on the lattice the water was laid on.
  This is the "missing neighbours at atmospheric pressure" reading of a
  free surface: mirror/ghost particles at P = 0 outside the surface, or the
  kernel-deficit (truncated-support) Dirichlet terms of implicit SPH solvers
  (e.g. Schwaiger 2008, IJNME 75, for a linear free-surface condition in an
  implicit SPH Laplacian; Band et al. 2018, ACM TOG 37(2), "Pressure
  boundaries for implicit incompressible SPH"; cited for the idea, the
  discretisation below is ours).
- `air_ghost_extrapolated`: the same ghosts, but carrying the pressure
  extrapolated linearly from P_i to P = 0 half a spacing beyond the surface
  particle (the top of the cell of water it stands for), the ghost-fluid
  treatment of a Dirichlet condition on a boundary between nodes
  [Gibou2002: Gibou, Fedkiw, Cheng & Kang, JCP 176 (2002), Sec. 2]. With
  `air_ghost` the zero of the pressure lands between the first and second
  missing rows (1.2-1.5 dx above the top row, measured, E-13); with the
  extrapolation a linear pressure vanishing at the top of the water is an
  exact discrete solution of the surface rows (tests/boundaries/free_surface_pressure_test.cpp).

## The Laplacian row (Eqs. 27/28 with air)
Both Laplacian forms are L(P)_i = sum_j a_ij (P_i - P_j) with
a_ij = c(rho_i, rho_j) m_j g_ij, g_ij = (r_ij . grad_i W_ij)/(r^2 + eta^2)
(pressure_laplacian.hpp). A full support is the square lattice of spacing
dx around i, so the geometric weight a full support would have is

    G_full = m_i sum_{k != 0, |k dx| < 2h} g(|k| dx)      (k over lattice offsets)

(computed once per kernel; all masses are rho0 dx^2). The air fills the
deficit D_i = G_full - sum_j m_j g_ij (negative: g < 0; a support that is
fuller than the lattice gets no air, D_i = min(D_i, 0)). The ghosts are
images of particle i, so they carry rho_i, and Eqs. (27) and (28) agree on
their coefficient, 8/(2 rho_i)^2 = 2/rho_i^2:

    L(P)_i = sum_j a_ij (P_i - P_j) + (2 D_i / rho_i^2) (P_i - 0).

The added term sits on the diagonal only; it is the Dirichlet anchor of
the row (poisson_solver.cpp). It applies to every flagged particle that is
not a dummy: fluid, and wall particles above the water line (errata E-12).

## The extrapolated ghosts (`air_ghost_extrapolated`)
A ghost a at distance d_a = (r_a - r_i) . n beyond particle i (n the
outward normal) carries P_a = P_i (1 - d_a / delta), delta = dx/2. In the
row, sum_a c_a (P_i - P_a) = (2 / (delta rho_i^2)) D1_i P_i with
D1_i = sum_a m_a g_ia d_a, the first moment of the deficit along n. On the
lattice sum_k m g_k (r_k - r_i) = 0, so the deficit's first moment is minus
the real support's, S1_i = sum_j m_j g_ij (r_j - r_i), and n is the
direction it points away from: D1_i = -|S1_i|, no normal to estimate.
Where the empty part of the support lies all around (a drop, a particle
thrown clear: S1_i = 0, no one normal), the zeroth-order term of
`air_ghost` is the larger and is taken: the row keeps the stronger of the
two anchors. In the gradient, with T0 = sum_j m_j grad_i W_ij,
B = sum_j m_j grad_i W_ij (r_j - r_i)^T and, on the lattice,
sum_k m grad W_k (r_k)^T = m q_full I (`lattice_gradient_moment`),

    (P_i/rho_i^2) sum_a m_a (2 - d_a/delta) grad_i W_ia
        = (P_i/rho_i^2) [-2 T0 - (m_i q_full n - B n) / delta],  n = -T0/|T0|,

which completes the symmetric sum of a linear pressure to its full-lattice
value (test as above). Measured in the tank at rest (E-13): the fitted zero
of P(y) sits 0.42-0.5 dx above the top row, where it is put, instead of
1.2-1.5 dx.

## The density the ghosts add (Eq. 19)
With the summation-density source of Eq. (19) a surface particle reads its
one-sided support as a density deficit (rho* ~ 0.78 rho0). `air_ghost`
takes the completed support to be the lattice density, whatever the
particles do, so a surface particle has no source of its own: the surface
row has no density feedback, and in the tank it creeps sideways (0.9-2.3 dx
by 1 s, E-13). `air_ghost_extrapolated` counts the ghosts instead: a site
r_i + (a, b) dx of the lattice inside the support is empty when no real
particle (water, wall or dummy) lies within 0.9 dx of it; the mass
m_i W(|(a, b)| dx) of each empty site is added to rho*_i. The radius: at
rest the nearest particle to an empty site is a full spacing away, so any
radius between dx/2 and dx counts the same sites and the tank does not
see the choice; in a moving flow the surface particles are disordered,
and with dx/2 sites inside the water read as empty, the Eq. (19) source of
the surface particles turns repulsive and throws spray (the gate of §6.1:
front at the end of the bed by 0.14 s, 1342 of 1846 particles flagged; 337
with 0.71 dx); with 0.9 dx
the gate runs as with the paper's surface condition (232 surface particles
against 225, front 0.360 m against 0.352 m at 0.14 s; measured, E-13).
A flat surface at rest completes to the lattice density exactly; a surface
row that bunches up keeps its empty sites above and gains real neighbours,
so it reads denser and the pressure pushes it apart; a corner particle's
sites beside the wall are taken by wall particles, not by ghosts.

## The pressure gradient with air
The symmetric gradient of sph_operators.hpp, with the ghosts a (mass m_i,
P_a = 0) added, is

    (1/rho_i) grad P_i = sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2) grad_i W_ij
                         + (P_i/rho_i^2) sum_a m_a grad_i W_ia,

and on the lattice sum_{all k} grad W = 0 by symmetry, so
sum_a m_a grad_i W_ia = -sum_j m_j grad_i W_ij: the air term is
-(P_i/rho_i^2) sum_j m_j grad_i W_ij. It cancels the self part of the
symmetric sum exactly, leaving sum_j m_j (P_j/rho_j^2) grad_i W_ij
(tests/boundaries/free_surface_pressure_test.cpp). The air is outside the system: the
ghosts push i but nothing pushes them, so the pair antisymmetry (momentum
conservation) of sph_operators.hpp holds among the water particles only. It completes the one-sided gradient
that the paper's doubling approximates, so with `air_ghost` the doubling
should be dropped (`method.surface_gradient_factor` = 1); the factor is left
to the scene so that both can be measured (errata E-13).

## What it does not change
The sources of the PPE are untouched. The velocity-divergence sources
(Eqs. 25, 20/26) of a surface particle see its one-sided support, as before;
the summation-density source Eq. (19) at a surface particle would read the
missing support as a density deficit (rho* ~ 0.78 rho0); with the ghosts
filling that support at the rest state, the completed rho* is the lattice
density, so with `air_ghost` a surface particle's Eq. (19) source is 0
(projection_density_invariant.cpp).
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

enum class FreeSurfacePressure { DirichletOnParticles, AirGhost, AirGhostExtrapolated };
inline constexpr NameTable<FreeSurfacePressure, 3> kFreeSurfacePressures{
    {{"dirichlet_on_particles", FreeSurfacePressure::DirichletOnParticles},
     {"air_ghost", FreeSurfacePressure::AirGhost},
     {"air_ghost_extrapolated", FreeSurfacePressure::AirGhostExtrapolated}}};
/// True for the conditions that make surface particles PPE unknowns with air ghosts.
[[nodiscard]] inline bool has_air_ghosts(FreeSurfacePressure f) { return f != FreeSurfacePressure::DirichletOnParticles; }
[[nodiscard]] inline FreeSurfacePressure free_surface_pressure_from_name(std::string_view name) {
  return choose_by_name("free-surface pressure condition", name, kFreeSurfacePressures);
}
[[nodiscard]] inline const char* to_string(FreeSurfacePressure f) { return name_of(f, kFreeSurfacePressures); }

/// sum over the lattice offsets k != 0 inside the support of
/// g(|k| dx) = (r dW/dr / r) r^2/(r^2 + eta^2): the geometric weight of a
/// full support, per unit neighbour mass.
[[nodiscard]] Real lattice_laplacian_weight(const CubicSplineKernel2D& kernel, Real eta, Real dx);

/// q_full = sum over the lattice offsets k != 0 inside the support of
/// -(dW/dr / r) x_k^2: the second moment of the kernel gradient of a full
/// support, per unit neighbour mass (on the square lattice
/// sum_k -(dW/dr/r) r_k r_k^T = q_full I).
[[nodiscard]] Real lattice_gradient_moment(const CubicSplineKernel2D& kernel, Real dx);

/// A lattice site is empty when no real particle lies within this many
/// spacings of it (see the header for why 0.9).
inline constexpr Real kEmptySiteRadius = 0.9;

/// Eq. (19) with `air_ghost_extrapolated`: add to rho (the summation density
/// of every flagged non-dummy particle) the mass of the ghosts standing on
/// the empty sites of the lattice around it: the sites r_i + (a, b) dx inside
/// the support with no real particle within kEmptySiteRadius dx (see the header).
void add_empty_site_density(const ParticleSet& s, const NeighbourList& nl,
                            const CubicSplineKernel2D& kernel, Real dx, std::span<Real> rho);

/// Where the extrapolated ghosts put P = 0: half a spacing beyond the
/// surface particle, the top of the water a particle stands for.
[[nodiscard]] inline Real air_ghost_surface_distance(Real dx) { return 0.5 * dx; }

/// Add the air ghosts' term to the symmetric gradient (gx, gy) of every
/// flagged non-dummy particle (see the header): for `air_ghost`
/// -(P_i/rho_i^2) sum_j m_j grad_i W_ij; for `air_ghost_extrapolated` the
/// term of ghosts at P_a = P_i (1 - d_a / delta). `dx` is the lattice spacing.
void add_air_ghost_gradient(const ParticleSet& s, const NeighbourList& nl,
                            const CubicSplineKernel2D& kernel, std::span<Real> gx,
                            std::span<Real> gy, FreeSurfacePressure mode, Real dx);

}  // namespace isph
