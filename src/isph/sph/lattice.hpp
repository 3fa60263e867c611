/**
# Square lattices of particles

ISPH starts from particles on a square lattice of spacing dx, each carrying
the mass of its cell, m = rho0 dx^2 (per metre of depth). This is the initial
condition of every scene of the paper and the test bed of every operator.
*/
#pragma once

#include <cstddef>

#include "isph/sph/particles.hpp"
#include "isph/sph/types.hpp"

namespace isph {

/// Append an nx x ny block of particles at cell centres
/// (x0 + (a + 1/2) dx, y0 + (b + 1/2) dy), a < nx, b < ny, each of mass
/// rho0 dx^2 and density rho0, at rest. Returns the index of the first.
Index add_lattice_block(ParticleSet& s, Real x0, Real y0, std::size_t nx, std::size_t ny, Real dx,
                        Real rho0, ParticleKind kind);

}  // namespace isph
