// Tests of src/isph/projections/density_error_source.hpp: Eq. (19) as a source term, and
// projection 1's relaxed density correction (errata E-13).
#include "isph/projections/density_error_source.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "isph/projections/projection_divergence_free.hpp"
#include "test_states.hpp"

namespace isph {
namespace {

using testing::TankState;

// The tank at rest on its lattice (no jitter), neighbours, densities and
// surface flags at r_t, under the given surface condition.
struct RestingTank {
  TankState t;
  StepWorkspace ws;
  explicit RestingTank(FreeSurfacePressure surface) : t(lattice_with(surface)), ws(t.params, t.s, t.map) {
    ws.search_and_density();
    ws.flag_free_surface();
  }
  static TankState lattice_with(FreeSurfacePressure surface) {
    TankState state(1, 0.0);
    state.params.ppe.free_surface_pressure = surface;
    return state;
  }
};

// Property: the term is weight x Eq. (19), (rho0 - rho*)/(rho0 dt^2), at every
// unflagged particle (to round-off), for any weight.
TEST(DensityErrorSource, IsTheWeightedEquation19) {
  RestingTank r(FreeSurfacePressure::DirichletOnParticles);
  const Real dt = 1e-3, rho0 = r.t.params.fluid.rho0;
  std::vector<Real> b(r.t.s.size(), 0.0);
  add_density_error_source(r.ws, dt, kRelaxedDensityGain, b);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < r.t.s.size(); ++i) {
    if (r.t.s.free_surface[i]) continue;
    const Real expected = kRelaxedDensityGain * (rho0 - r.ws.summation_density()[i]) / (rho0 * dt * dt);
    EXPECT_NEAR(b[i], expected, 1e-9 * (1 + std::abs(expected)));
    ++checked;
  }
  EXPECT_GT(checked, 200u);
}

// Property: at rest on the lattice, a top-row particle's term equals that of
// a particle in the middle of the water (the lattice density's own offset
// from rho0; to 1e-9 of the raw term) with `air_ghost_extrapolated`, its
// empty sites completing it, and is exactly 0 with `air_ghost`; read without
// completion its one-sided support gives a source of about 0.2 / dt^2.
TEST(DensityErrorSource, SurfaceParticlesAreCompletedAtRest) {
  const Real dt = 1e-3;
  for (const FreeSurfacePressure surface :
       {FreeSurfacePressure::AirGhost, FreeSurfacePressure::AirGhostExtrapolated}) {
    RestingTank r(surface);
    const Real dx = r.t.params.dx;
    std::vector<Real> b(r.t.s.size(), 0.0);
    add_density_error_source(r.ws, dt, 1.0, b);
    Real middle = NAN, raw_max = 0;
    std::vector<std::size_t> top;
    for (std::size_t i = 0; i < r.t.s.size(); ++i) {
      if (r.t.s.kind[i] != ParticleKind::Fluid) continue;
      if (std::abs(r.t.s.x[i] - 10 * dx) < 1e-9 && std::abs(r.t.s.y[i] - 7 * dx) < 1e-9) middle = b[i];
      if (!r.t.s.free_surface[i] || r.t.s.x[i] < 4 * dx || r.t.s.x[i] > 0.07 - 3 * dx) continue;
      top.push_back(i);  // top-row fluid particles away from the side walls
      raw_max = std::max(raw_max, std::abs(1000.0 - r.ws.summation_density()[i]) / (1000.0 * dt * dt));
    }
    ASSERT_FALSE(std::isnan(middle));
    ASSERT_GT(top.size(), 10u);
    EXPECT_GT(raw_max, 1e5);
    for (const std::size_t i : top) {
      if (surface == FreeSurfacePressure::AirGhost) {
        EXPECT_EQ(b[i], 0.0);
      } else {
        EXPECT_NEAR(b[i], middle, 1e-9 * raw_max);
      }
    }
  }
}

// Property: projection 1's source with `relaxed` is Eq. (25) plus 2/3 of
// Eq. (19), and with `none` Eq. (25) alone.
TEST(DensityErrorSource, RelaxedProjection1AddsTwoThirdsOfEquation19) {
  const Real dt = 1e-3;
  TankState plain(3, testing::kMaxSurfaceJitter), relaxed(3, testing::kMaxSurfaceJitter);
  relaxed.params.density_correction = DensityCorrection::Relaxed;
  StepWorkspace wp(plain.params, plain.s, plain.map), wr(relaxed.params, relaxed.s, relaxed.map);
  for (StepWorkspace* w : {&wp, &wr}) {
    w->search_and_density();
    w->flag_free_surface();
  }
  DivergenceFreeProjection::build_source(wp, dt);
  DivergenceFreeProjection::build_source(wr, dt);
  std::vector<Real> term(plain.s.size(), 0.0);
  add_density_error_source(wp, dt, kRelaxedDensityGain, term);
  Real largest = 0;
  for (std::size_t i = 0; i < plain.s.size(); ++i) {
    EXPECT_NEAR(wr.source()[i], wp.source()[i] + term[i], 1e-9 * (1 + std::abs(wr.source()[i])));
    largest = std::max(largest, std::abs(term[i]));
  }
  EXPECT_GT(largest, 0.0);  // the jittered state has a density error to correct
  EXPECT_EQ(density_correction_from_name("relaxed"), DensityCorrection::Relaxed);
  EXPECT_THROW((void)density_correction_from_name("full"), std::invalid_argument);
}

}  // namespace
}  // namespace isph
