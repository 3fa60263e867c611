// Tests of src/isph/projections/weakly_compressible_model.hpp and
// src/isph/projections/scheme_weakly_compressible.hpp: the equation of state, the
// time-step limits, and a tank at rest whose pressure grows with depth.
#include "isph/projections/scheme_weakly_compressible.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "isph/boundaries/geometry.hpp"
#include "isph/simulation/simulation.hpp"

namespace isph {
namespace {

// Property: [Monaghan1994] Tait: p(rho0) = 0, dp/drho = c0^2 at rho0, p has
// the sign of rho - rho0, and tait_density inverts tait_pressure.
TEST(WeaklyCompressible, TaitEquationOfState) {
  const Real rho0 = 1000, c0 = 17.2, gamma = 7;
  const Real B = tait_stiffness(rho0, c0, gamma);
  EXPECT_DOUBLE_EQ(B, rho0 * c0 * c0 / gamma);
  EXPECT_EQ(tait_pressure(rho0, rho0, B, gamma), 0.0);
  const Real d = 1e-4 * rho0;  // central difference: error O(d^2 p''') ~ 1e-8 relative
  const Real slope = (tait_pressure(rho0 + d, rho0, B, gamma) - tait_pressure(rho0 - d, rho0, B, gamma)) / (2 * d);
  EXPECT_NEAR(slope, c0 * c0, 1e-6 * c0 * c0);
  EXPECT_GT(tait_pressure(1.01 * rho0, rho0, B, gamma), 0.0);
  EXPECT_LT(tait_pressure(0.99 * rho0, rho0, B, gamma), 0.0);
  for (const Real p : {-1000.0, 0.0, 1471.5, 1e5}) {
    EXPECT_NEAR(tait_pressure(tait_density(p, rho0, B, gamma), rho0, B, gamma), p, 1e-9 * (B + std::abs(p)));
  }
  EXPECT_NEAR(default_sound_speed(-9.81, 0.15), 10 * std::sqrt(2 * 9.81 * 0.15), 1e-12);
}

// Property: [Monaghan1992; Morris1997] dt is the least of the acoustic,
// viscous and force limits and the cap, and the limit that bound it is named.
TEST(WeaklyCompressible, TimeStepLimitsPickTheSmallest) {
  WcsphStepInputs in;
  in.h = 0.0042;
  in.c0 = 17.0;
  in.nu = 1e-6;
  in.vmax = 1.0;
  in.amax = 10.0;
  in.acoustic_courant = 0.25;
  in.cap = 1e-3;
  WcsphStep s = wcsph_time_step(in);
  EXPECT_DOUBLE_EQ(s.acoustic, 0.25 * 0.0042 / 18.0);
  EXPECT_DOUBLE_EQ(s.viscous, 0.125 * 0.0042 * 0.0042 / 1e-6);
  EXPECT_DOUBLE_EQ(s.force, 0.25 * std::sqrt(0.0042 / 10.0));
  EXPECT_EQ(s.limit, StepLimit::Acoustic);
  EXPECT_DOUBLE_EQ(s.dt, s.acoustic);
  in.amax = 1e6;  // a violent acceleration: the force limit 1.6e-5 s binds
  s = wcsph_time_step(in);
  EXPECT_EQ(s.limit, StepLimit::Force);
  EXPECT_DOUBLE_EQ(s.dt, 0.25 * std::sqrt(0.0042 / 1e6));
  in.amax = 10.0;
  in.nu = 1.0;  // a syrup: the viscous limit 2.2e-6 s binds
  s = wcsph_time_step(in);
  EXPECT_EQ(s.limit, StepLimit::Viscous);
  in.nu = 1e-6;
  in.cap = 1e-5;  // the scene's cap below them all
  s = wcsph_time_step(in);
  EXPECT_EQ(s.limit, StepLimit::Cap);
  EXPECT_DOUBLE_EQ(s.dt, 1e-5);
  in.cap_is_advective = true;
  EXPECT_EQ(wcsph_time_step(in).limit, StepLimit::Advective);
  in.nu = 0;
  in.amax = 0;  // no viscosity, no acceleration: those limits do not apply
  in.cap = 1.0;
  s = wcsph_time_step(in);
  EXPECT_TRUE(std::isinf(s.viscous) && std::isinf(s.force));
  EXPECT_EQ(s.limit, StepLimit::Acoustic);
}

IsphParameters wcsph_parameters(Real dx) {
  IsphParameters p;
  p.scheme = Scheme::WeaklyCompressible;
  p.dx = dx;
  p.time.dt_fixed = p.time.dt_max = 1e-3;
  return p;
}

Simulation wcsph_tank(const IsphParameters& p, Real width, Real depth) {
  const LatticeGeometry g = tank_geometry(width, depth, depth + 0.02, p.dx);
  ParticleSet s;
  BoundaryMap map = lay_particles(g, p.fluid, s);
  return Simulation(std::move(s), std::move(map), p, flow_box_m(g));
}

// Property: c0 = 10 sqrt(2 g H) with H the highest fluid particle above the
// lowest; a stated c0 is taken as it is; the start is hydrostatic.
TEST(WeaklyCompressible, SoundSpeedAndHydrostaticStart) {
  IsphParameters p = wcsph_parameters(0.005);
  const Simulation sim = wcsph_tank(p, 0.05, 0.06);  // 12 rows: H = 11 dx
  EXPECT_NEAR(sim.parameters().wcsph.resolved_sound_speed, 10 * std::sqrt(2 * 9.81 * 11 * 0.005), 1e-12);
  const ParticleSet& s = sim.particles();
  Real top = -1;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] == ParticleKind::Fluid) top = std::max(top, s.y[i]);
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] != ParticleKind::Fluid) continue;
    EXPECT_NEAR(s.p[i], 1000 * 9.81 * (top + 0.5 * p.dx - s.y[i]), 1e-9 * 1000 * 9.81);
    EXPECT_GT(s.rho[i], 1000.0);
  }
  p.wcsph.sound_speed = 30.0;
  EXPECT_EQ(wcsph_tank(p, 0.05, 0.06).parameters().wcsph.resolved_sound_speed, 30.0);
  // A c0 that is given must be a speed: 0 is not "the default" (an absent c0 is).
  for (const Real c0 : {0.0, -30.0}) {
    p.wcsph.sound_speed = c0;
    EXPECT_THROW((void)wcsph_tank(p, 0.05, 0.06), std::invalid_argument) << c0;
  }
}

// Property: the step's dt on a crafted state is the acoustic limit
// C_a h / (c0 + |V|max) (the cap 1 ms is far above it) and is reported so.
TEST(WeaklyCompressible, StepTakesTheAcousticLimitOfTheState) {
  const IsphParameters p = wcsph_parameters(0.005);
  Simulation sim = wcsph_tank(p, 0.05, 0.06);
  ParticleSet& s = sim.particles();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] == ParticleKind::Fluid) {
      s.vx[i] = 0.5;  // one particle moving at 0.5 m/s
      break;
    }
  }
  const StepReport r = sim.step();
  const Real c0 = sim.parameters().wcsph.resolved_sound_speed;
  EXPECT_DOUBLE_EQ(r.vmax, 0.5);
  EXPECT_DOUBLE_EQ(r.dt, 0.25 * p.h() / (c0 + 0.5));
  EXPECT_EQ(r.dt_limit, StepLimit::Acoustic);
  EXPECT_EQ(sim.projection_name(), "weakly_compressible");
  EXPECT_EQ(r.ppe.unknowns, 0U);  // no PPE
}

// Property: a WCSPH tank at rest stays at rest and its pressure grows with
// depth as rho0 g: over 0.2 s (about 1400 steps, 10 acoustic crossings of
// the depth), the least-squares slope of p against depth among the fluid
// particles two spacings or more from the side walls is rho0 g to within
// 5 %, and no particle moves faster than 2 % of sqrt(g H) (measured: 2.4 %
// low, and 0.5 % of sqrt(g H)). The tolerance:
// the start is hydrostatic, but the particles sit on the lattice with mass
// rho0 dx^2 while their density is 0.5 % above rho0 at the bottom, so the
// column settles by a fraction of a spacing and rings acoustically (damped
// by alpha); the residual pressure waves are a few per cent of rho0 g H.
TEST(WeaklyCompressible, TankAtRestPressureGrowsWithDepth) {
  const IsphParameters p = wcsph_parameters(0.005);
  const Real width = 0.05, depth = 0.06;
  Simulation sim = wcsph_tank(p, width, depth);
  while (sim.time() < 0.2) (void)sim.step();
  const ParticleSet& s = sim.particles();
  Real top = -1, xmin = 1e9, xmax = -1e9;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] != ParticleKind::Fluid) continue;
    top = std::max(top, s.y[i]);
    xmin = std::min(xmin, s.x[i]);
    xmax = std::max(xmax, s.x[i]);
  }
  Real n = 0, sd = 0, sp = 0, sdd = 0, sdp = 0, vmax = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] != ParticleKind::Fluid) continue;
    vmax = std::max(vmax, std::hypot(s.vx[i], s.vy[i]));
    if (s.x[i] < xmin + 2 * p.dx || s.x[i] > xmax - 2 * p.dx) continue;
    const Real d = top - s.y[i];
    n += 1, sd += d, sp += s.p[i], sdd += d * d, sdp += d * s.p[i];
  }
  const Real slope = (n * sdp - sd * sp) / (n * sdd - sd * sd);
  const Real rho_g = 1000 * 9.81;
  EXPECT_NEAR(slope, rho_g, 0.05 * rho_g) << "dp/d(depth) = " << slope << " Pa/m";
  EXPECT_LT(vmax, 0.02 * std::sqrt(9.81 * depth)) << "max |V| = " << vmax << " m/s";
}

}  // namespace
}  // namespace isph
