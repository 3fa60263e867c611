/**
# §3.5 The free surface

A particle on the free surface has part of its kernel support empty, so its
summation density (Eq. 2) is low. The paper flags particle i as a surface
particle when

    rho_i <= beta rho0,   beta in [0.8, 0.99], usually 0.99    Eq. (§3.5a)

and then
- sets P_i = 0 (gauge pressure of the atmosphere): a Dirichlet condition;
- leaves it out of the unknowns of the PPE;
- doubles its pressure gradient, because a one-sided neighbourhood gives
  about half of it (sph_operators.hpp explains why; `surface_gradient_factor`
  of the step parameters, 2 by default).

We apply the test to fluid *and* wall particles (errata E-12): a wall particle above the
water line has an empty half-support too, and must be a Dirichlet node, or
its PPE row would couple only to other boundary particles and make the matrix
singular. Dummy particles are never tested: their pressure follows their wall.

The alternative criterion, chosen by name, is the divergence of position,
div r_i = -sum_j (m_j/rho_j) r_ij . grad_i W_ij, which is 2 (times the lattice
moment 0.991) in the interior of a 2-D fluid and falls at the surface; a
particle is on the surface if div r_i <= threshold (1.5 in 2-D, after
[Lee2008], as DualSPHysics and the Manchester ISPH use).

Both criteria on a square lattice at h = 1.2 dx flag exactly the outer row
(tests/boundaries/free_surface_test.cpp): the summation density of the second row is
above 0.99 rho0.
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

enum class FreeSurfaceCriterion { Density, PositionDivergence };
inline constexpr NameTable<FreeSurfaceCriterion, 2> kFreeSurfaceCriteria{
    {{"density", FreeSurfaceCriterion::Density},
     {"position_divergence", FreeSurfaceCriterion::PositionDivergence}}};
[[nodiscard]] inline FreeSurfaceCriterion free_surface_criterion_from_name(std::string_view name) {
  return choose_by_name("free-surface criterion", name, kFreeSurfaceCriteria);
}
[[nodiscard]] inline const char* to_string(FreeSurfaceCriterion c) { return name_of(c, kFreeSurfaceCriteria); }

struct FreeSurfaceParameters {
  FreeSurfaceCriterion criterion = FreeSurfaceCriterion::Density;
  Real beta = 0.99;                        ///< Eq. (§3.5a)
  Real position_divergence_threshold = 1.5;
};

/// Flag s.free_surface for fluid and wall particles (dummies: 0). The
/// density criterion reads `summation_density` (Eq. 2 at the current
/// positions, every particle kind included); the position-divergence one
/// reads the neighbour list. Returns the number of flagged fluid particles.
std::size_t flag_free_surface(ParticleSet& s, const NeighbourList& nl,
                              const CubicSplineKernel2D& kernel,
                              std::span<const Real> summation_density, Real rho0,
                              const FreeSurfaceParameters& params);

}  // namespace isph
