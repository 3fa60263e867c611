// Particle states shared by the tests of the ISPH step: a tank with walls,
// dummies and a free surface, its fluid positions perturbed at random.
#pragma once

#include <cmath>
#include <random>

#include "isph/boundaries/geometry.hpp"
#include "isph/projections/isph_parameters.hpp"
#include "isph/projections/step_workspace.hpp"

namespace isph::testing {

/// A 0.07 m x 0.05 m tank at dx = 3.5 mm (20 x 14 fluid particles), fluid
/// displaced by up to `jitter` dx at random (seed), with a smooth velocity
/// field V = (U sin(pi x/L) cos(pi y/L), -U cos(pi x/L) sin(pi y/L)) + g dt.
///
/// The free surface is the top row, as in the gate's water block, and not a
/// scatter of interior particles: at h = 1.2 dx the summation density is
/// sensitive to disorder (a jitter of 0.05 dx spreads the interior over
/// 0.954-1.043 rho0, 0.25 dx over 0.81-1.22), so the paper's beta = 0.99
/// would flag a third of the interior and perforate the PPE with Dirichlet
/// holes (cond_2 8 to 21 instead of 351; code-review.md T3). Hence
/// kJitteredBeta = 0.9 here, between the top row (at most 0.837 rho0) and
/// the interior (at least 0.954), for jitters up to kMaxSurfaceJitter
/// (tests/test_states_test.cpp asserts the top row, and only it, for the
/// seeds the tests use).
inline constexpr Real kJitteredBeta = 0.9;
inline constexpr Real kMaxSurfaceJitter = 0.05;

struct TankState {
  IsphParameters params;
  ParticleSet s;
  BoundaryMap map;

  TankState(unsigned seed, Real jitter, Real dt = 1e-3) {
    // The tests compare solves "to solver tolerance" (Sec. 5's identities):
    // tighter than the production default of 1e-5.
    params.ppe.tolerance = 1e-9;
    // The unknowns alone as rows (the multigrid's stable numbering adds the
    // surface particles as identity rows; tests/pressure/ppe_multigrid_test.cpp).
    params.ppe.preconditioner = PpePreconditioner::Diagonal;
    params.free_surface.beta = kJitteredBeta;
    const LatticeGeometry g = tank_geometry(0.07, 0.049, 0.06, params.dx);
    map = lay_particles(g, params.fluid, s);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<Real> u(-jitter * params.dx, jitter * params.dx);
    const Real U = 0.2, L = 0.07;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.kind[i] != ParticleKind::Fluid) continue;
      s.x[i] += u(rng);
      s.y[i] += u(rng);
      const Real k = std::numbers::pi / L;
      s.vx[i] = U * std::sin(k * s.x[i]) * std::cos(k * s.y[i]) + params.fluid.g.x * dt;
      s.vy[i] = -U * std::cos(k * s.x[i]) * std::sin(k * s.y[i]) + params.fluid.g.y * dt;
    }
  }
};

}  // namespace isph::testing
