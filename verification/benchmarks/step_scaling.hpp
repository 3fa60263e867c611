/**
# Time per step against N: the measurement shared by the scaling benchmark
# and the reproduction's `performance` target

How the cost of one ISPH step grows with the number of particles decides
how far the suite can be refined: the neighbour search, density and update
are O(N) (cell lists, §3.4), the PPE solve is O(N) per iteration and needs
O(N^0.5) iterations with the Jacobi preconditioner (the condition number of
a Laplacian grows like N in 2-D, BiCGSTAB's iterations like its root) but
about O(1) with the multigrid (ppe_multigrid.hpp). So the time per step
should grow like N^1 with "amg" and towards N^1.5 with "jacobi".

This header holds the pieces both programs use, so that the report's
small sweep and the benchmark's large one measure the same thing:
- `tank_at_rest`: the still tank of verification/benchmarks/step_benchmark.cpp
  (0.15 m x 0.15 m of water, walls 0.2 m high) at spacing dx, with the time
  step scaled with dx from the paper's (dt = 1 ms dx / 3.5 mm; errata E-13:
  a fixed 1 ms lets the surface of a fine still tank overturn);
- `measure_steps`: run warm-up steps (not timed: the first PPE starts from
  P = 0 and the multigrid builds its first hierarchy), then time `steps`
  steps, phase by phase (PhaseTimings of StepReport) and as wall time around
  Simulation::step, with the PPE iterations per step;
- `fit_power_law`: the least-squares line through (log N, log t), whose
  slope is the exponent p of t ~ N^p.
Nothing here asserts a time: the machine is shared, timings are reported.
*/
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "isph/boundaries/geometry.hpp"
#include "isph/simulation/simulation.hpp"

namespace isph::scaling {

/// The paper's time step at the paper's spacing (§6.1), scaled linearly
/// with dx (a constant Courant number for the same velocities).
inline Real time_step_for(Real dx) { return 1e-3 * dx / 0.0035; }

/// Particles, map and parameters of the tank at rest at spacing dx.
struct LaidScene {
  ParticleSet particles;
  BoundaryMap map;
  IsphParameters params;
  BoundaryMap::Box flow_box{};
};

/// The hydrostatic tank of step_benchmark: 0.15 m x 0.15 m of water in a
/// tank with walls 0.2 m high, at spacing dx, PPE preconditioner by name.
inline LaidScene tank_at_rest(Real dx, PpePreconditioner preconditioner) {
  LaidScene l;
  l.params.dx = dx;
  l.params.time.dt_fixed = time_step_for(dx);
  l.params.ppe.preconditioner = preconditioner;
  const LatticeGeometry g = tank_geometry(0.15, 0.15, 0.2, dx);
  l.map = lay_particles(g, l.params.fluid, l.particles);
  l.flow_box = flow_box_m(g);
  return l;
}

/// What `measure_steps` found: per step means over the timed steps.
struct StepCost {
  std::size_t particles = 0, fluid = 0;
  int warmup_steps = 0, timed_steps = 0;
  PhaseTimings phase_seconds;        ///< per step, phase by phase (StepReport::timings)
  double wall_seconds = 0;           ///< per step, around Simulation::step
  double ppe_iterations = 0;         ///< per step
  [[nodiscard]] double us_per_particle_step() const {
    return 1e6 * wall_seconds / static_cast<double>(particles);
  }
};

inline std::size_t count_fluid(const ParticleSet& s) {
  std::size_t n = 0;
  for (const auto k : s.kind) n += k == ParticleKind::Fluid ? 1 : 0;
  return n;
}

/// Run `warmup` untimed steps, then `steps` timed ones. Throws RunFailure
/// (from Simulation::step) if the state breaks.
inline StepCost measure_steps(Simulation& sim, int warmup, int steps) {
  StepCost c;
  c.particles = sim.particles().size();
  c.fluid = count_fluid(sim.particles());
  c.warmup_steps = warmup;
  c.timed_steps = steps;
  for (int k = 0; k < warmup; ++k) (void)sim.step();
  long iterations = 0;
  double wall = 0;
  for (int k = 0; k < steps; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const StepReport r = sim.step();
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    c.phase_seconds += r.timings;
    iterations += r.ppe.iterations;
  }
  const double per = 1.0 / static_cast<double>(steps);
  c.phase_seconds.search *= per;
  c.phase_seconds.density *= per;
  c.phase_seconds.ppe_assembly *= per;
  c.phase_seconds.ppe_solve *= per;
  c.phase_seconds.update *= per;
  c.wall_seconds = wall * per;
  c.ppe_iterations = static_cast<double>(iterations) * per;
  return c;
}

/// t = a N^p fitted by least squares to (log N, log t).
struct PowerLaw {
  double exponent = NAN, prefactor = NAN;
  double n_min = NAN, n_max = NAN;
  std::size_t points = 0;
};

inline PowerLaw fit_power_law(const std::vector<std::pair<double, double>>& n_and_time) {
  PowerLaw f;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  f.n_min = HUGE_VAL;
  f.n_max = -HUGE_VAL;
  for (const auto& [n, t] : n_and_time) {
    if (!(n > 0) || !(t > 0)) continue;  // a failed point (NaN) is left out
    const double x = std::log(n), y = std::log(t);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++f.points;
    f.n_min = std::min(f.n_min, n);
    f.n_max = std::max(f.n_max, n);
  }
  const double m = static_cast<double>(f.points);
  const double d = m * sxx - sx * sx;
  if (f.points < 2 || !(d > 0)) return PowerLaw{};
  f.exponent = (m * sxy - sx * sy) / d;
  f.prefactor = std::exp((sy - f.exponent * sx) / m);
  return f;
}

}  // namespace isph::scaling
