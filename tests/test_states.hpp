// Particle states shared by the tests of the ISPH step: a tank with walls,
// dummies and a free surface, its fluid positions perturbed at random.
#pragma once

#include <cmath>
#include <random>

#include "isph/geometry.hpp"
#include "isph/isph_parameters.hpp"
#include "isph/step_workspace.hpp"

namespace isph::testing {

/// A 0.07 m x 0.05 m tank at dx = 3.5 mm (20 x 14 fluid particles), fluid
/// displaced by up to `jitter` dx at random (seed), with a smooth velocity
/// field V = (U sin(pi x/L) cos(pi y/L), -U cos(pi x/L) sin(pi y/L)) + g dt.
struct TankState {
  IsphParameters params;
  ParticleSet s;
  BoundaryMap map;

  TankState(unsigned seed, Real jitter, Real dt = 1e-3) {
    // The tests compare solves "to solver tolerance" (Sec. 5's identities):
    // tighter than the production default of 1e-6.
    params.ppe.tolerance = 1e-9;
    // The unknowns alone as rows (the multigrid's stable numbering adds the
    // surface particles as identity rows; tests/ppe_multigrid_test.cpp).
    params.ppe.preconditioner = PpePreconditioner::Diagonal;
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
