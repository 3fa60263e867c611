// Tests of src/isph/simulation/simulation.hpp and time_step.hpp: the time loop, its
// reports and its refusal to go on from a broken state.
#include "isph/simulation/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "isph/boundaries/geometry.hpp"
#include "isph/projections/time_step.hpp"

namespace isph {
namespace {

Simulation small_tank(IsphParameters p) {
  const LatticeGeometry g = tank_geometry(0.035, 0.028, 0.04, p.dx);
  ParticleSet s;
  BoundaryMap map = lay_particles(g, p.fluid, s);
  return Simulation(std::move(s), std::move(map), p, flow_box_m(g));
}

// Property: Eq. (§3.6a): the adaptive step is alpha l0 / Vmax capped by
// dt_max, the fixed step is fixed, and C = Vmax dt / l0.
TEST(TimeStep, CflBoundAndCourantNumberSec36a) {
  TimeStepParameters p;
  p.adaptive = true;
  p.alpha = 0.25;
  p.dt_max = 1e-3;
  EXPECT_DOUBLE_EQ(choose_time_step(p, 0.0035, 2.0), 0.25 * 0.0035 / 2.0);
  EXPECT_DOUBLE_EQ(choose_time_step(p, 0.0035, 0.1), 1e-3);
  EXPECT_DOUBLE_EQ(choose_time_step(p, 0.0035, 0.0), 1e-3);
  p.adaptive = false;
  EXPECT_DOUBLE_EQ(choose_time_step(p, 0.0035, 2.0), p.dt_fixed);
  EXPECT_DOUBLE_EQ(courant_number(1e-3, 0.0035, 1.75), 0.5);
}

// Property: each step reports its time, step size, Courant number, PPE
// iterations and residual, surface count and phase timings, for both
// projections; the first step from rest has C = 0.
TEST(Simulation, StepReportsWhatItDidSec36) {
  for (const char* name : {"divergence_free", "density_invariant"}) {
    IsphParameters p;
    p.projection = name;
    Simulation sim = small_tank(p);
    const StepReport r1 = sim.step();
    EXPECT_EQ(r1.step, 1U);
    EXPECT_DOUBLE_EQ(r1.t, p.time.dt_fixed);
    EXPECT_EQ(r1.courant, 0.0);
    const StepReport r2 = sim.step();
    EXPECT_GT(r2.courant, 0.0);
    EXPECT_DOUBLE_EQ(r2.courant, r2.vmax * r2.dt / p.dx);
    EXPECT_GT(r2.ppe.iterations, 0);
    EXPECT_LE(r2.ppe.residual, p.ppe.tolerance);
    EXPECT_EQ(r2.surface_count, 10U);  // the top row of a 10-particle-wide tank
    EXPECT_GT(r2.timings.ppe_solve, 0.0);
    EXPECT_EQ(sim.projection_name(), name);
  }
}

// The RunFailure message of the next step, or "" (and a test failure) if
// the step went through.
std::string failure_of_next_step(Simulation& sim) {
  try {
    (void)sim.step();
  } catch (const RunFailure& e) {
    return e.what();
  }
  ADD_FAILURE() << "a NaN was carried on";
  return "";
}

// Property: a non-finite value stops the run wherever it is, also where no
// phase of the step reads it: here the velocity of the top particle of a
// tank wall, 3 rows above the water and beyond every fluid particle's
// support (2.4 dx). Only the check after the step (check_state) looks at
// every particle; its message names the step, the particle and its kind.
// (code-review.md T4: the NaN of NaNInTheFlowStopsTheStep is stopped
// earlier, by the neighbour search, so it did not test this check.)
TEST(Simulation, NonFiniteStateStopsTheRun) {
  Simulation sim = small_tank(IsphParameters{});
  (void)sim.step();
  auto& s = sim.particles();
  std::size_t top_wall = s.size();
  Real fluid_top = -1.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] == ParticleKind::Fluid) fluid_top = std::max(fluid_top, s.y[i]);
    if (s.kind[i] == ParticleKind::Wall && (top_wall == s.size() || s.y[i] > s.y[top_wall])) top_wall = i;
  }
  ASSERT_LT(top_wall, s.size());
  ASSERT_GT(s.y[top_wall] - fluid_top, sim.workspace().kernel().support_radius());
  s.vx[top_wall] = std::numeric_limits<Real>::quiet_NaN();
  const std::string what = failure_of_next_step(sim);
  EXPECT_NE(what.find("step 2"), std::string::npos) << what;
  EXPECT_NE(what.find(std::string(to_string(ParticleKind::Wall)) + " particle " + std::to_string(top_wall) +
                      " has a non-finite position, velocity or pressure"),
            std::string::npos)
      << what;
}

// Property: a NaN in the flow (a fluid velocity) stops the step it enters,
// with the step, the time and the cause in the message (the NaN position
// it predicts is refused by the neighbour search).
TEST(Simulation, NaNInTheFlowStopsTheStep) {
  Simulation sim = small_tank(IsphParameters{});
  (void)sim.step();
  sim.particles().vx[3] = std::numeric_limits<Real>::quiet_NaN();
  const std::string what = failure_of_next_step(sim);
  EXPECT_NE(what.find("step 2"), std::string::npos) << what;
  EXPECT_NE(what.find("non-finite"), std::string::npos) << what;
}

// Property: a fluid particle inside a wall beyond the allowed count stops the run.
TEST(Simulation, WallPenetrationBeyondLimitStopsTheRun) {
  // The particle-based repulsion: the wall-line form would push the particle
  // back out within the step, and this test is of the detector.
  IsphParameters p;
  p.repulsion.from = RepulsionFrom::WallParticles;
  Simulation sim = small_tank(p);
  auto& s = sim.particles();
  s.y[2] = -1.2 * sim.parameters().dx;  // among the dummies under the bed
  try {
    (void)sim.step();
    FAIL() << "a penetrated wall was not reported";
  } catch (const RunFailure& e) {
    EXPECT_NE(std::string(e.what()).find("penetrated a wall"), std::string::npos) << e.what();
  }
}

// Property (E-22): with walls.penetrated = push_out the same penetration
// does not stop the run: the step moves the particle back above the bed
// and counts it, and the next step counts nothing. The message of the
// default names the particle and the key.
TEST(Simulation, PushOutReturnsAPenetratedParticleE22) {
  IsphParameters p;
  p.repulsion.from = RepulsionFrom::WallParticles;
  {
    Simulation sim = small_tank(p);
    sim.particles().y[2] = -0.8 * sim.parameters().dx;
    const std::string what = failure_of_next_step(sim);
    EXPECT_NE(what.find("fluid particle 2, at ("), std::string::npos) << what;
    EXPECT_NE(what.find("walls.penetrated = push_out"), std::string::npos) << what;
  }
  p.penetrated = PenetrationResponse::PushOut;
  Simulation sim = small_tank(p);
  sim.particles().y[2] = -0.8 * sim.parameters().dx;
  const StepReport r1 = sim.step();
  EXPECT_EQ(r1.pushed_out, 1U);
  EXPECT_EQ(r1.penetrations, 0U);
  EXPECT_GT(sim.particles().y[2], 0.0);  // above the bed's wall line
  const StepReport r2 = sim.step();
  EXPECT_EQ(r2.pushed_out, 0U);
  EXPECT_EQ(r2.penetrations, 0U);
}

// Property (E-22): without a penetration, push_out changes nothing: ten
// steps of the tank are the same to the bit with either choice.
TEST(Simulation, PushOutLeavesARunWithoutPenetrationsBitIdenticalE22) {
  IsphParameters p;
  Simulation fail = small_tank(p);
  p.penetrated = PenetrationResponse::PushOut;
  Simulation push = small_tank(p);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(fail.step().pushed_out, 0U);
    EXPECT_EQ(push.step().pushed_out, 0U);
  }
  EXPECT_EQ(fail.particles().x, push.particles().x);
  EXPECT_EQ(fail.particles().y, push.particles().y);
  EXPECT_EQ(fail.particles().vx, push.particles().vx);
  EXPECT_EQ(fail.particles().p, push.particles().p);
}

// Property: a fluid particle past a side of the domain fails the run, and
// the message names it and where it is; one above the walls is spray in
// the open air over the tank, not outside (it falls back).
TEST(Simulation, LeavingTheDomainIsThroughTheSidesNotTheOpenTop) {
  Simulation above = small_tank(IsphParameters{});
  (void)above.step();
  above.particles().y[5] = 1.0;  // 1 m above a tank 0.04 m high
  above.particles().vy[5] = 0.0;
  EXPECT_EQ(above.step().outside_domain, 0U);
  Simulation beside = small_tank(IsphParameters{});
  (void)beside.step();
  beside.particles().x[5] = 1.0;  // 1 m past the right wall of a 0.035 m tank
  const std::string what = failure_of_next_step(beside);
  EXPECT_NE(what.find("left the domain"), std::string::npos) << what;
  EXPECT_NE(what.find("fluid particle 5, at (1"), std::string::npos) << what;
}

// Property: a deliberately unstable run (dt = 0.05 s, 50 times the paper's,
// Courant number far above 1 once the water moves) ends in a RunFailure
// naming a step, within 40 steps, instead of running on with garbage.
TEST(Simulation, UnstableTimeStepEndsInRunFailure) {
  IsphParameters p;
  p.time.dt_fixed = 0.05;
  Simulation sim = small_tank(p);
  bool failed = false;
  for (int n = 0; n < 40 && !failed; ++n) {
    try {
      (void)sim.step();
    } catch (const RunFailure& e) {
      failed = true;
      EXPECT_NE(std::string(e.what()).find("step "), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(failed);
}

// Property: a step shorter than min_step ends the run as a blow-up, naming
// the bound and the fastest particle; a step at the bound or above does
// not. A CFL step (alpha 0.25) in a tank at rest is the cap until a
// particle moves: one particle kicked to 10 m/s makes the next step
// 0.25 dx / 10 m/s = 87.5 us, below a bound of 0.1 ms and above 0.01 ms.
TEST(Simulation, AStepBelowTheBoundEndsTheRunAsABlowUp) {
  for (const Real bound : {1.0e-4, 1.0e-5}) {
    IsphParameters p;
    p.time.adaptive = true;
    p.time.alpha = 0.25;
    p.min_step = bound;
    Simulation sim = small_tank(p);
    auto& s = sim.particles();
    std::size_t kicked = 0;
    while (s.kind[kicked] != ParticleKind::Fluid) ++kicked;
    s.vx[kicked] = 10.0;
    try {
      const StepReport r = sim.step();
      EXPECT_LT(bound, r.dt);  // above the bound: the run goes on
      EXPECT_LT(r.dt, 1.0e-4);
    } catch (const RunFailure& e) {
      EXPECT_EQ(bound, 1.0e-4) << e.what();  // only the higher bound stops it
      EXPECT_EQ(e.kind(), FailureKind::BlowUp);
      EXPECT_NE(std::string(e.what()).find("run.min_step_fraction"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("fastest, fluid particle"), std::string::npos) << e.what();
    }
  }
}

// Property: the projection is chosen by name; a wrong name is refused.
TEST(Simulation, ProjectionIsChosenByName) {
  IsphParameters p;
  p.projection = "pressure_correction";
  EXPECT_THROW((void)small_tank(p), std::invalid_argument);
}


// Property: fluid is neither lost nor made. A state whose fluid mass or
// count no longer adds up to the initial one (inside + through the
// outflow) stops the run, naming the step; the intact run reports the
// inventory in every step.
TEST(Simulation, FluidLostOrMadeStopsTheRun) {
  Simulation sim = small_tank(IsphParameters{});
  const StepReport r1 = sim.step();
  EXPECT_EQ(r1.fluid_particles, sim.initial_fluid());
  EXPECT_NEAR(r1.fluid_mass, sim.initial_fluid_mass(), 1e-12 * sim.initial_fluid_mass());
  sim.particles().m[0] *= 1.0 + 1e-9;  // far above rounding, far below anything a plot shows
  try {
    (void)sim.step();
    FAIL() << "a mass made from nothing was carried on";
  } catch (const RunFailure& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("step 2"), std::string::npos) << what;
    EXPECT_NE(what.find("fluid mass not kept"), std::string::npos) << what;
  }
  Simulation lost = small_tank(IsphParameters{});
  (void)lost.step();
  lost.particles().kind[0] = ParticleKind::Wall;  // a fluid particle gone without the outflow
  try {
    (void)lost.step();
    FAIL() << "a lost particle was carried on";
  } catch (const RunFailure& e) {
    EXPECT_NE(std::string(e.what()).find("fluid particles not kept"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace isph
