#include "isph/projections/density_error_source.hpp"

#include <vector>

#include "isph/boundaries/free_surface_pressure.hpp"

namespace isph {

void add_density_error_source(StepWorkspace& ws, Real dt, Real weight, std::span<Real> b) {
  const auto& s = ws.particles();
  const auto& p = ws.parameters();
  const FreeSurfacePressure surface = p.ppe.free_surface_pressure;
  std::vector<Real> rho_star(ws.summation_density());  // once per step, not per pair
  if (surface == FreeSurfacePressure::AirGhostExtrapolated) {
    add_empty_site_density(s, ws.neighbours(), ws.kernel(), p.dx, rho_star);
  }
  std::vector<Real> term(s.size());
  ppe_source_density_invariant_shaolo2003(rho_star, p.fluid.rho0, dt, term);  // Eq. (19)
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (surface == FreeSurfacePressure::AirGhost && s.free_surface[i]) continue;  // completed: no source
    b[i] += weight * term[i];
  }
}

}  // namespace isph
