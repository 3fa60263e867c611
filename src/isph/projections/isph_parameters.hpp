/**
# The parameters of one ISPH run

Everything a time step needs, with the paper's values as defaults. Methods
are chosen by name (the `*_from_name` functions next to each enum); scene
files (src/scene/scene.hpp) fill this structure.
*/
#pragma once

#include <cstdio>
#include <limits>
#include <string>

#include "isph/boundaries/boundaries.hpp"
#include "isph/diagnostics/failure_detectors.hpp"
#include "isph/boundaries/free_surface.hpp"
#include "isph/projections/particle_shifting.hpp"
#include "isph/sph/governing_equations.hpp"
#include "isph/pressure/poisson_solver.hpp"
#include "isph/pressure/ppe_source.hpp"
#include "isph/projections/time_step.hpp"
#include "isph/projections/weakly_compressible_model.hpp"

namespace isph {


struct IsphParameters {
  FluidProperties fluid;
  // book: smoothing_length
  Real dx = 0.0035;        ///< initial particle spacing l0 [m] (§6.1)
  Real h_over_dx = 1.2;    ///< §3.3, errata E-04
  Real eta_over_h = 0.1;   ///< Eqs. (6), (27), (28), errata E-05
  // book: end smoothing_length

  /// incompressible (the PPE of §4, the paper's) or weakly_compressible
  /// (an equation of state, the baseline: scheme_weakly_compressible.hpp).
  Scheme scheme = Scheme::Incompressible;
  WcsphParameters wcsph;   ///< weakly_compressible only
  std::string projection = "divergence_free";  ///< or "density_invariant" (incompressible only)
  DensitySource density_source = DensitySource::AtaieAshtianiShobeyri2008;  ///< projection 2 only
  /// Projection 1 only: the paper's Eq. (25), or with a density term (density_error_source.hpp, E-13).
  DensityCorrection density_correction = DensityCorrection::None;
  PpeParameters ppe;
  FreeSurfaceParameters free_surface;
  Real surface_gradient_factor = 2.0;  ///< §3.5: pressure gradient doubled at the surface
  WallRepulsion repulsion;
  /// An extension, not the paper's: particle shifting after the step
  /// (particle_shifting.hpp); none by default.
  ShiftingParameters shifting;
  bool no_slip = true;  ///< false: free-slip walls (the viscous term ignores wall and dummy particles)
  TimeStepParameters time;
  std::size_t penetration_limit = 0;  ///< fluid particles allowed inside a solid before failing
  /// A fluid particle inside a solid: fail the run (the default), or push it
  /// out through the nearest face (boundaries.hpp, errata E-22).
  PenetrationResponse penetrated = PenetrationResponse::Fail;
  /// Fluid particles allowed outside the flow domain (not through the
  /// outflow) before the run fails: water lost where it cannot go.
  std::size_t outside_limit = 0;
  /// A step shorter than this [s] fails the run as a blow-up: the CFL,
  /// force or acoustic limit then follows a particle at a speed or an
  /// acceleration no flow of the scene has (0: no bound).
  Real min_step = 0;
  /// An outflow: fluid particles beyond this x [m] leave the domain and are
  /// removed (counted, with their mass). Infinity: no outflow.
  Real outflow_x = std::numeric_limits<Real>::infinity();
  /// The reach the domain was laid for (src/scene/domain_reach.hpp): a
  /// fluid particle past x = reach_x or above y = reach_y fails the run,
  /// for the solids beyond were not laid. Infinity: the scene's own domain.
  Real reach_x = std::numeric_limits<Real>::infinity();
  Real reach_y = std::numeric_limits<Real>::infinity();
  /// The measured failure detectors: limits, and whether they stop the run.
  DetectorParameters detectors;

  [[nodiscard]] Real h() const { return h_over_dx * dx; }
  [[nodiscard]] Real eta() const { return eta_over_h * h(); }
};

/// "past x = X m", "above y = Y m" or both: the finite bounds of a reach
/// (IsphParameters::reach_x, reach_y), for messages.
[[nodiscard]] inline std::string reach_bound_text(Real x, Real y) {
  char buf[96];
  const bool fx = x < std::numeric_limits<Real>::infinity(), fy = y < std::numeric_limits<Real>::infinity();
  if (fx && fy) std::snprintf(buf, sizeof buf, "past x = %.4g m or above y = %.4g m", x, y);
  else if (fx) std::snprintf(buf, sizeof buf, "past x = %.4g m", x);
  else if (fy) std::snprintf(buf, sizeof buf, "above y = %.4g m", y);
  else std::snprintf(buf, sizeof buf, "anywhere (no reach)");
  return buf;
}

}  // namespace isph
