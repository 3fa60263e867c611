/**
# The claim of §5 as a figure

§5 shows that the PPE of the divergence-free projection (Eqs. 12, 25) and
that of the density-invariant one (Eqs. 19, 26) are one equation when they
are discretised alike; tests/projections/projection_equivalence_test.cpp proves it to
round-off for the same particle state. What a user sees in a run is
different, and this target measures both parts on the gate scene:

1. *The same state, one step each.* At t = 0.02, 0.04, ..., 0.14 s of a run
   with projection (1), the state is copied and each projection takes one
   step from it. Their pressures differ only because projection (1) solves
   at r_t + V_t dt (Eq. 9) and projection (2) at r_t + V* dt (Eq. 18):
   positions a distance (g + nu lap V) dt^2 apart. RMS and largest pressure
   difference over the fluid, relative to rho0 g H0.
2. *Two runs.* Both projections from the same initial state to 0.14 s, at
   the paper's dt and at half of it: the RMS and largest separation of the
   same particle in the two runs, in dx (as verification/projection_drift.cpp,
   here for the scene file).
*/
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "isph/boundaries/geometry.hpp"
#include "isph/simulation/simulation.hpp"
#include "reproduce.hpp"

namespace isph::reproduce {
namespace {

constexpr double kGravity = 9.81;

void sec5(Context& ctx) {
  const fs::path dir = ctx.target_dir("sec5");
  const std::string scene = (ctx.scenes / "gate.json").string();
  const PreparedScene base = prepare_scene(scene, ctx.base_overrides);
  const auto& setup = base.setup;
  const Real dt = setup.params.time.dt_fixed, dx = setup.params.dx;
  const Real rho0 = setup.params.fluid.rho0, H0 = base.scene.number("geometry.depth");
  const auto box = flow_box_m(setup.geometry);
  IsphParameters p1 = setup.params, p2 = setup.params;
  p1.projection = "divergence_free";
  p2.projection = "density_invariant";

  // 1. One step of each projection from the same state.
  std::vector<std::vector<double>> rows;
  {
    Simulation run(base.particles, base.map, p1, box);
    for (int k = 1; k <= 7; ++k) {
      const Real t = 0.02 * k;
      while (run.time() < t - 0.5 * dt) (void)run.step();
      Simulation one(run.particles(), run.boundary(), p1, box), two(run.particles(), run.boundary(), p2, box);
      (void)one.step();
      (void)two.step();
      const auto &a = one.particles(), &b = two.particles();
      if (a.size() != b.size()) continue;  // a particle left through the outflow in one of them
      Real sum2 = 0, mx = 0;
      std::size_t n = 0;
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (a.kind[i] != ParticleKind::Fluid) continue;
        const Real d = a.p[i] - b.p[i];
        sum2 += d * d;
        mx = std::max(mx, std::abs(d));
        ++n;
      }
      const Real scale = rho0 * kGravity * H0;
      rows.push_back({t, std::sqrt(sum2 / static_cast<double>(n)) / scale, mx / scale});
      if (k == 7) {
        ctx.book->record("sec5", "same_state_dp_rms", rows.back()[1]);
        ctx.book->record("sec5", "same_state_dp_max", rows.back()[2]);
      }
    }
  }
  write_csv(dir / "same_state_pressure.csv",
            "one step of each projection from the same state: pressure difference / (rho0 g H0), fluid particles",
            {"t", "rms", "max"}, rows);

  // 2. Two runs from the same initial state, at dt and dt / 2.
  auto separations = [&](Real step) {
    IsphParameters q1 = p1, q2 = p2;
    q1.time.dt_fixed = q2.time.dt_fixed = step;
    Simulation a(base.particles, base.map, q1, box), b(base.particles, base.map, q2, box);
    std::vector<std::vector<double>> out;
    for (int k = 1; k <= 14; ++k) {
      const Real t = 0.01 * k;
      while (a.time() < t - 0.5 * step) {
        (void)a.step();
        (void)b.step();
      }
      const auto &sa = a.particles(), &sb = b.particles();
      if (sa.size() != sb.size()) break;
      Real sum2 = 0, mx = 0;
      std::size_t n = 0;
      for (std::size_t i = 0; i < sa.size(); ++i) {
        if (sa.kind[i] != ParticleKind::Fluid) continue;
        const Real d = std::hypot(sa.x[i] - sb.x[i], sa.y[i] - sb.y[i]);
        sum2 += d * d;
        mx = std::max(mx, d);
        ++n;
      }
      out.push_back({t, std::sqrt(sum2 / static_cast<double>(n)) / dx, mx / dx});
    }
    return out;
  };
  const auto coarse = separations(dt), fine = separations(0.5 * dt);
  rows.clear();
  for (std::size_t k = 0; k < std::min(coarse.size(), fine.size()); ++k) {
    rows.push_back({coarse[k][0], coarse[k][1], coarse[k][2], fine[k][1], fine[k][2]});
  }
  write_csv(dir / "drift.csv", "separation of the two projections' trajectories [dx], at dt and dt/2",
            {"t", "rms_dt", "max_dt", "rms_half_dt", "max_half_dt"}, rows);
  const auto at = [&](double t, int col) -> double {
    for (const auto& r : rows) {
      if (std::abs(r[0] - t) < 1e-9) return r[col];
    }
    return NAN;
  };
  ctx.book->record("sec5", "drift_rms_0.14", at(0.14, 1));
  ctx.book->record("sec5", "drift_dt_ratio_0.10", at(0.10, 1) / at(0.10, 3));
}

}  // namespace

std::vector<Target> equivalence_targets() { return {{"sec5", sec5}}; }

}  // namespace isph::reproduce
