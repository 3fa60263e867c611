#include "isph/sph/lattice.hpp"

#include <stdexcept>

namespace isph {

Index add_lattice_block(ParticleSet& s, Real x0, Real y0, std::size_t nx, std::size_t ny, Real dx,
                        Real rho0, ParticleKind kind) {
  if (!(dx > 0.0)) throw std::invalid_argument("add_lattice_block: dx must be positive");
  const auto first = static_cast<Index>(s.size());
  s.reserve(s.size() + nx * ny);
  const Real mass = rho0 * dx * dx;
  for (std::size_t b = 0; b < ny; ++b) {
    for (std::size_t a = 0; a < nx; ++a) {
      s.add(x0 + (static_cast<Real>(a) + 0.5) * dx, y0 + (static_cast<Real>(b) + 0.5) * dx, mass,
            rho0, kind);
    }
  }
  return first;
}

}  // namespace isph
