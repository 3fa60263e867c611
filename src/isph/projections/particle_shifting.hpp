/**
# Particle shifting (an extension: not in the paper)

A Lagrangian step carries particles along streamlines, and where the flow
strains they bunch up along some lines and open gaps along others; ISPH
then loses accuracy and, for the divergence-free projection, stability
(paper/chapters/shifting.md). Shifting moves each fluid particle, after
the step, a small distance towards where particles are sparse, and
corrects its velocity to the new place. The step of the paper has none;
`shifting.method` chooses one by name, `none` by default (then the phase
tables of the projections are the paper's, untouched: projection.hpp).
The labels (S1)-(S4) below are this file's, not the paper's equations.

## lind_2012: Fickian shifting [Lind2012]

The particle concentration C_i = sum_j V_j W_ij (V_j = m_j / rho_j; j = i
included; wall and dummy particles included, so that the support of a
particle next to a wall is full and C carries no wall gradient) is close
to 1 in a uniform distribution. Fick's law says particles diffuse down its
gradient; over one step

    dr_s,i = -D_i grad C_i,      D_i = A h |v_i| dt                    (S1)

[Lind2012, Eqs. (21)-(24)] for the shift, with D in the form of
[Skillen2013, Eq. (13)] (A = 2 by default, `shifting.lind_A`; the brief's
form, and the one PySPH and Chrono use: PySPH's FickianShift cites
[Skillen2013, Eq. (13)] for it). The gradient carries Lind's anti-clumping term
after Monaghan's tensile correction,

    grad C_i = sum_j V_j (1 + R (W_ij / W(dx))^n) grad_i W_ij,  R = 0.2, n = 4   (S2)

(R is `shifting.tensile_R`; 0 drops it). The equation numbers: PySPH's
FickianShift cites [Lind2012, Eqs. (21)-(24)] for (S1)-(S2) as a group;
which of the four numbers holds which line was not checked against the
paper (only its abstract could be read here), so we cite the range.

*At the free surface* the concentration falls to about half across one
kernel radius whatever the particle order, and (S1) would pull surface
particles into the water. Lind's treatment keeps only the part of the
shift along the surface: with the unit outward normal n_i = -g_i/|g_i|,
g_i = sum_j V_j grad_i W_ij the gradient of C without the tensile term,

    dr_s,i <- dr_s,i - (dr_s,i . n_i) n_i      (surface particles only)   (S3)

We apply (S3) to the particles the step flagged as free surface (§3.5, at
r*), and shift all others by (S1). Note what (S3) keeps: without the tensile
term, (S1) lies along g_i exactly and (S3) leaves nothing, so a surface
particle moves only by the tangential part the tensile term adds, which
pushes it away from a close neighbour along the surface. (Later codes of
Lind's group, e.g. King & Lind 2021, take the normal from a separate
surface-normal estimate, which leaves more.)

## xu_2009: the shifting of [Xu2009]

    dr_s,i = C alpha sum_j (rbar_i^2 / r_ij^2) n_ij,  n_ij = r_ij / |r_ij|,
    alpha = U_max dt,  rbar_i = mean of |r_ij| over the neighbours of i     (S4)

[Xu2009, Eq. (35)] (C = 0.04 by default, `shifting.xu_C`; Xu gives 0.01-0.1,
PySPH's SimpleShift 0.04; U_max the largest fluid speed). Each neighbour
pushes i away, the nearer the harder; on a uniform lattice the pushes
cancel. At a free-surface particle they do not (all neighbours are on one
side) and (S4) would push it into the air, so surface particles are not
shifted (our choice: we could not check what Xu does there).

## The same for both

- Only fluid particles move. A shift is capped at `shifting.max_over_dx`
  dx (0.1 by default; Lind's group caps at 0.1 h in its later code, its
  comment attributing the limit to Xu; [Lind2012]'s own cap, if any, was
  not checked).
- Never into a wall: a shift that would bring a particle within 0.5 dx of a
  solid's face (the wall-particle line; BoundaryMap::solids_m, the lines
  the repulsion and the penetration count measure from) and nearer than it
  was is not made (the particle keeps its place).
- The velocity follows the particle by the Taylor term of
  [Xu2009, Eq. (34)], v_i <- v_i + (grad v)_i . dr_s,i, with grad v in the
  difference form sum_j V_j (v_j - v_i) (x) grad_i W_ij (walls and dummies
  at rest), unless `shifting.correct_velocity` is false. Pressure and
  density need none: the next step's PPE and the density summation after
  the shift recompute them.
- All shifts are computed from the positions before any moves (one
  Jacobi sweep), with the neighbour list of the step: the one of the
  search at r* (§3.4), not the final positions r_{t+1}: the particles have
  moved by (r_{t+1} - r*) = O(|dV| dt) since, a small fraction of dx, and
  pairs that entered the support since are at its edge, where W and grad W
  vanish. The phase then hands over to the step's last search at the
  shifted positions.
*/
#pragma once

#include <span>
#include <string_view>

#include "isph/boundaries/boundaries.hpp"
#include "isph/sph/kernel.hpp"
#include "isph/sph/named_choice.hpp"
#include "isph/sph/neighbour_search.hpp"
#include "isph/sph/particles.hpp"
#include "isph/sph/types.hpp"

namespace isph {

enum class ShiftingMethod { None, Lind2012, Xu2009 };
inline constexpr NameTable<ShiftingMethod, 3> kShiftingMethods{{{"none", ShiftingMethod::None},
                                                                 {"lind_2012", ShiftingMethod::Lind2012},
                                                                 {"xu_2009", ShiftingMethod::Xu2009}}};
[[nodiscard]] inline ShiftingMethod shifting_method_from_name(std::string_view name) {
  return choose_by_name("shifting method", name, kShiftingMethods);
}
[[nodiscard]] inline const char* to_string(ShiftingMethod m) { return name_of(m, kShiftingMethods); }

struct ShiftingParameters {
  ShiftingMethod method = ShiftingMethod::None;
  Real lind_A = 2.0;              ///< A of D = A h |v| dt, (S1)
  Real tensile_R = 0.2;           ///< R of (S2) (n = 4)
  Real xu_C = 0.04;               ///< C of (S4)
  Real max_over_dx = 0.1;         ///< largest shift in one step, in dx
  bool correct_velocity = true;   ///< the Taylor term of [Xu2009, Eq. (34)]
};

/// What one shifting phase did.
struct ShiftSummary {
  std::size_t shifted = 0;          ///< fluid particles moved
  std::size_t capped = 0;           ///< of them, shortened to the cap
  std::size_t held_at_walls = 0;    ///< shifts not made: they would have entered the wall layer
  Real max_over_dx = 0;             ///< the longest shift made, in dx
};

/// C_i = sum_j V_j W_ij, V_j = m_j / rho_j, j = i included [Lind2012, Eqs. (21)-(24)].
/// Every particle with a neighbour list (the caller reads the fluid ones).
void concentration(const ParticleSet& s, const NeighbourList& nl, const CubicSplineKernel2D& kernel,
                   std::span<Real> c_out);

/// (S2): grad C_i = sum_j V_j (1 + R (W_ij / W(dx))^4) grad_i W_ij
/// [Lind2012, Eqs. (21)-(24)]; R = 0 gives the plain gradient of C.
void concentration_gradient(const ParticleSet& s, const NeighbourList& nl, const CubicSplineKernel2D& kernel,
                            Real tensile_R, Real dx, std::span<Real> gx_out, std::span<Real> gy_out);

/// (S1)-(S3): dr_s = -A h |v_i| dt grad C_i [Lind2012, Eqs. (21)-(24)],
/// [Skillen2013, Eq. (13)], only its tangential part at surface particles
/// (s.free_surface); zero for wall and dummy particles.
void fickian_shift_lind2012(const ParticleSet& s, const NeighbourList& nl, const CubicSplineKernel2D& kernel,
                            const ShiftingParameters& p, Real dx, Real dt, std::span<Real> sx_out,
                            std::span<Real> sy_out);

/// (S4): dr_s = C U_max dt sum_j (rbar_i^2 / r_ij^2) n_ij [Xu2009, Eq. (35)];
/// zero at surface particles and for wall and dummy particles.
void simple_shift_xu2009(const ParticleSet& s, const NeighbourList& nl, const ShiftingParameters& p, Real dt,
                         std::span<Real> sx_out, std::span<Real> sy_out);

/// Make the shifts (sx, sy) of the fluid particles: capped at p.max_over_dx dx,
/// none into the wall layer, the velocity corrected by v += (grad v) . dr_s
/// [Xu2009, Eq. (34)] when p.correct_velocity. (sx, sy) are overwritten with
/// the shifts made.
ShiftSummary apply_shift(ParticleSet& s, const NeighbourList& nl, const CubicSplineKernel2D& kernel,
                         const BoundaryMap& map, const ShiftingParameters& p, Real dx, std::span<Real> sx,
                         std::span<Real> sy);

}  // namespace isph
