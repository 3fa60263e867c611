/**
# Verification: long runs (soak)

**Paper artefact:** none; how far beyond the paper's 0.14 s (and Fig. 5's
0.53 s) the step holds, with every failure detector of the run on.
**Command:** `ctest -L verification -R soak`, or
`build/verification/soak [--quick] [--csv FILE]` (`--quick`: 2 s of the
tank and 1 s of Fig. 5 instead of 10 s and 2 s; `--tank-end S`, `--jet-end S`
set them; `--set KEY=VALUE`, repeatable, adds a scene key to every run, as
`--set shifting.method=lind_2012` for paper/chapters/shifting.md).
**Runtime:** about 3 min on one core (measured 2.6 min of CPU with the
other core busy: the tank to 10 s 2 min, projection 2 until it stops
0.5 min, Fig. 5 0.6 min).

Two runs, each from a shipped scene through the scene reader (so exactly
what `isph run` would run), each stepped with the run's own detectors on:
a non-finite state, a fluid particle inside a wall or outside the domain,
a PPE that does not converge, and fluid lost or made (the count inside plus
the count through the outflow, and the mass, against the start; see
src/isph/simulation/simulation.hpp). Each of these stops the run with a RunFailure
naming the step. Beside them this chapter measures, at every checkpoint,
what the run's measured detectors (src/isph/diagnostics/failure_detectors.hpp) record
but, by default, do not stop for; here with the stricter bounds below:

- *clustering*: the closest pair of fluid particles, in dx (a value below
  0.3 dx is a cluster: two particles in one lattice cell);
- *interior surface*: fluid particles flagged as free surface 3 rows or
  more below the initial top row (the tank only: its surface stays flat);
- *density drift*: how far the mean density of the interior (non-surface)
  fluid particles has moved from its value at t = 0, relative (summation
  density, Eq. 2, as the step last computed it; the surface particles'
  deficient kernel sums are left out, since their number changes with the
  flow);
- for the tank, the hydrostatic error: the RMS over the interior
  (non-surface) fluid particles of P - rho0 g (y_s - y), y_s the top of the
  water half a spacing above the top row where the configuration puts
  P = 0, in % of rho0 g y_s; and the largest displacement of any fluid
  particle from where it started, in dx.

1. **The tank at rest for 10 s**, in the configuration that holds it
   (hydrostatic_tank.json with P = 0 on extrapolated air ghosts, gradient
   factor 1, and the density feedback: projection 1 with
   `density_correction = relaxed`, projection 2 with Shao & Lo's source,
   Eq. 19; E-13), dx = 3.5 mm, dt = 1 ms, both projections. 10 s is 70
   times the paper's gate run and 81 units of sqrt(H / g).
2. **The jet against the downstream wall (Fig. 5) to 2 s**: gate_wall.json
   as shipped (the paper's configuration), 1.5 s past the paper's last
   frame, when the jet has broken on the wall and the water sloshes in
   the channel.

## What we found (the reason for the bounds below)
*The tank holds for 2-3.5 s, not for 10 s.* In both projections the
largest speed, 1e-3 m/s in the first second (the residual motion of the
start), grows exponentially from about 1 s on: 2.9 /s in projection 1 and
1.1 /s in projection 2 (fits of log Vmax over 1.5-2.8 s, steps.csv of
`isph run`), slower than the 20 /s corner mode of the paper's surface
condition (E-13) but not bounded. Measured (this chapter, 2026-12-16):
projection 1 holds until 2.0 s; at 2.5 s a particle has moved 1.8 dx, by
3.5 s the column has overturned (150 surface flags 3 rows deep, RMS error
11 %), and it then runs on to 10 s with nothing the run detects: the water
sloshes, 430-460 deep surface flags, a closest pair of 0.002 dx at 6 s (a
cluster), 13-22 % hydrostatic error. Projection 2 holds until 3.5 s; at
4 s a particle has moved 3.4 dx, and at t = 4.286 s a fluid particle thrown
up by the sloshing leaves the domain and the run stops. The 1 s of the
chapter hydrostatic_tank is therefore where this configuration holds, not
a sample of a steady state; the clustering and the deep surface flags are
what the run's `clustering` and `interior_surface` detectors now record
(and stop for with `detectors.action = stop`: paper/chapters/stability.md).

*Fig. 5 stops at t = 0.74 s*, 0.21 s after the paper's last frame: the PPE
is singular because a group of 6 fluid particles in the breaking jet
touches no free-surface particle (every one of them is denser than
beta rho0, so none is flagged, and nothing fixes their pressure). The
run names the step and the group and keeps its outputs; a surface
criterion that flags isolated groups (or a detector that removes them)
is what would let it go on. On the way the closest pair of fluid
particles falls from 0.17 dx at 0.1 s to 0.02 dx at 0.7 s (clustered
pairs, in the jet), and the mean interior density rises by 3.5 % by
0.7 s: projection 1 as the paper has it (no density term) compresses
the water while the gate drains.

## Declared bounds (the test fails outside them)
A checkpoint *holds* if the RMS hydrostatic error is below 0.6 % (the
chapter hydrostatic_tank's bound to 1 s: the 0.52 % lattice floor of the
symmetric gradient plus a margin), no particle has moved more than
0.25 dx (a small fraction of the spacing: the column has not rearranged),
the closest pair is above 0.5 dx (the lattice is intact), no surface flag
lies 3 rows deep, and the density drift is below 0.5 % (inside the 1 %
of a density-drift detector). The tank is *held until* the last checkpoint
(every 0.5 s) before the first that does not hold.
- Tank, both projections: held until at least 1.0 s (what hydrostatic_tank
  asserts at 1 s, here through the scene reader and with the run's
  detectors on). The 10 s the long run was meant to show is not met; the
  chapter prints how long each projection holds.
- Every run (tank and Fig. 5): it completes or stops with a RunFailure that
  names the step ("step N (t = T s): cause"), never a crash or an exception
  of another kind; fluid count and mass are checked every step by the run
  itself (a break would be such a RunFailure, and is reported as one).
  How far each run gets and why it stops are reported, not bounded.
*/
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "cli/openmp_wait.hpp"
#include "isph/boundaries/free_surface_pressure.hpp"
#include "isph/sph/neighbour_search.hpp"
#include "isph/simulation/simulation.hpp"
#include "scene/run_scene.hpp"

using namespace isph;

namespace {

struct Checkpoint {
  double t = 0;
  double closest_dx = 0, interior_density = 0, density_drift = 0, p_rms_pct = 0, moved_dx = 0;
  double vmax = 0;  ///< largest fluid speed [m/s]
  std::size_t deep_surface = 0, fluid = 0, removed = 0;
};

struct SoakRun {
  std::string name;
  bool tank = false;
  std::vector<Checkpoint> checkpoints;
  bool completed = false;
  double reached = 0, wall_s = 0, held_until = 0;
  std::string failure;
};

// The closest pair of fluid particles (cell search at one spacing: a pair
// closer than dx shares a cell or neighbouring cells).
double closest_fluid_pair(const ParticleSet& s, Real dx) {
  CellLinkedList cells(dx);
  cells.build(s.x, s.y);
  NeighbourList nl;
  cells.find_neighbours(s.x, s.y, nl);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] != ParticleKind::Fluid) continue;
    for (const Index j : nl.of(i)) {
      if (j == i || s.kind[j] != ParticleKind::Fluid) continue;
      best = std::min(best, std::hypot(s.x[i] - s.x[j], s.y[i] - s.y[j]));
    }
  }
  return best / dx;
}

Checkpoint measure(const Simulation& sim, const ParticleSet& initial, bool tank, Real y_top, double density0) {
  const ParticleSet& s = sim.particles();
  const IsphParameters& p = sim.parameters();
  const Real dx = p.dx, rho_g = p.fluid.rho0 * std::abs(p.fluid.g.y);
  const Real y_s = y_top + air_ghost_surface_distance(dx);
  Checkpoint c;
  c.t = sim.time();
  c.closest_dx = closest_fluid_pair(s, dx);
  c.removed = sim.removed_total();
  double rho_sum = 0, sum2 = 0;
  std::size_t interior = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] != ParticleKind::Fluid) continue;
    ++c.fluid;
    c.vmax = std::max(c.vmax, static_cast<double>(std::hypot(s.vx[i], s.vy[i])));
    if (tank) {
      c.moved_dx = std::max(c.moved_dx, std::hypot(s.x[i] - initial.x[i], s.y[i] - initial.y[i]) / dx);
      if (s.free_surface[i] && s.y[i] < y_top - 2.5 * dx) ++c.deep_surface;
    }
    if (s.free_surface[i]) continue;
    ++interior;
    rho_sum += s.rho[i];
    const Real e = s.p[i] - rho_g * (y_s - s.y[i]);
    sum2 += e * e;
  }
  c.interior_density = rho_sum / static_cast<double>(interior);
  c.density_drift = density0 > 0 ? std::abs(c.interior_density / density0 - 1) : 0.0;
  if (tank) c.p_rms_pct = 100 * std::sqrt(sum2 / static_cast<double>(interior)) / (rho_g * y_s);
  return c;
}

// Why a tank checkpoint does not hold ("" if it holds; bounds above).
std::string not_holding(const Checkpoint& c) {
  if (!(c.p_rms_pct < 0.6)) return "hydrostatic RMS " + std::to_string(c.p_rms_pct) + " % >= 0.6 %";
  if (!(c.moved_dx <= 0.25)) return "a particle moved " + std::to_string(c.moved_dx) + " dx > 0.25 dx";
  if (!(c.closest_dx > 0.5)) return "closest pair " + std::to_string(c.closest_dx) + " dx <= 0.5 dx";
  if (c.deep_surface != 0) return std::to_string(c.deep_surface) + " surface flags 3 rows deep";
  if (!(c.density_drift < 0.005)) return "density drift " + std::to_string(100 * c.density_drift) + " % >= 0.5 %";
  return "";
}

SoakRun soak(const std::string& name, const std::string& scene, std::vector<std::string> sets, bool tank,
             double end, double every) {
  sets.push_back("numerics.end_time=" + std::to_string(end));
  sets.push_back("numerics.output_times=[0]");
  PreparedScene prepared = prepare_scene(scene, sets);
  const ParticleSet initial = prepared.particles;
  Real y_top = -1e30;
  for (std::size_t i = 0; i < initial.size(); ++i) {
    if (initial.kind[i] == ParticleKind::Fluid) y_top = std::max(y_top, initial.y[i]);
  }
  const SceneSetup& setup = prepared.setup;
  Simulation sim(std::move(prepared.particles), std::move(prepared.map), setup.params, flow_box_m(setup.geometry));
  SoakRun out{name, tank, {}, false, 0, 0, 0, ""};
  const Real dt = setup.params.time.dt_fixed;
  const double density0 = measure(sim, initial, tank, y_top, 0.0).interior_density;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    for (double next = every; next <= end + 0.5 * dt; next += every) {
      while (sim.time() < next - 0.5 * dt) (void)sim.step();
      out.checkpoints.push_back(measure(sim, initial, tank, y_top, density0));
      const bool holding = out.held_until >= next - every - 0.5 * dt;  // every checkpoint so far held
      if (tank && holding && not_holding(out.checkpoints.back()).empty()) out.held_until = sim.time();
      std::fprintf(stderr, "soak %s: t = %.2f s\n", name.c_str(), sim.time());
    }
    out.completed = true;
  } catch (const RunFailure& e) {
    out.failure = e.what();
  }
  out.reached = sim.time();
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  isph::cli::use_short_openmp_spin(argv);  // threads that do not wait on a busy core
  bool quick = false;
  std::string csv_path;
  std::vector<std::string> extra;  // --set: applied to every run (e.g. shifting.method=lind_2012)
  double tank_end_set = 0, jet_end_set = 0;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[a], "--csv") == 0 && a + 1 < argc) {
      csv_path = argv[++a];
    } else if (std::strcmp(argv[a], "--set") == 0 && a + 1 < argc) {
      extra.emplace_back(argv[++a]);
    } else if (std::strcmp(argv[a], "--tank-end") == 0 && a + 1 < argc) {
      tank_end_set = std::atof(argv[++a]);
    } else if (std::strcmp(argv[a], "--jet-end") == 0 && a + 1 < argc) {
      jet_end_set = std::atof(argv[++a]);
    } else {
      std::fprintf(stderr, "usage: %s [--quick] [--csv FILE] [--set KEY=VALUE]... [--tank-end S] [--jet-end S]\n",
                   argv[0]);
      return 1;
    }
  }
  const std::string scenes = ISPH_SOURCE_DIR "/reproduce/scenes/";
  const std::vector<std::string> ghost = {"method.free_surface_pressure=air_ghost_extrapolated",
                                          "method.surface_gradient_factor=1"};
  auto with = [&extra](std::vector<std::string> v, std::initializer_list<std::string> more) {
    v.insert(v.end(), more);
    v.insert(v.end(), extra.begin(), extra.end());
    return v;
  };
  const double tank_end = tank_end_set > 0 ? tank_end_set : quick ? 2.0 : 10.0;
  const double jet_end = jet_end_set > 0 ? jet_end_set : quick ? 1.0 : 2.0;
  std::vector<SoakRun> runs;
  runs.push_back(soak("tank, projection 1", scenes + "hydrostatic_tank.json",
                      with(ghost, {"method.density_correction=relaxed"}), true, tank_end, 0.5));
  runs.push_back(soak("tank, projection 2", scenes + "hydrostatic_tank.json",
                      with(ghost, {"method.projection=density_invariant", "method.density_source=shao_lo_2003"}),
                      true, tank_end, 0.5));
  runs.push_back(soak("Fig. 5 jet on the wall", scenes + "gate_wall.json", with({}, {}), false, jet_end, 0.1));

  std::printf("# Soak: long runs with the failure detectors on\n\n");
  std::printf("| run | t [s] | fluid | closest pair [dx] | surface 3 rows deep | density drift [%%] | "
              "hydrostatic RMS [%%] | moved [dx] | Vmax [m/s] |\n|---|---|---|---|---|---|---|---|---|\n");
  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    csv << "# verification/soak.cpp: checkpoints of the long runs\n"
           "run,t,fluid,removed,closest_pair_dx,deep_surface,density_drift,p_rms_pct,moved_dx,vmax\n";
  }
  bool ok = true;
  auto check = [&](bool good, const std::string& what) {
    if (!good) std::printf("FAIL: %s\n", what.c_str());
    ok = ok && good;
  };
  for (const SoakRun& r : runs) {
    for (const Checkpoint& c : r.checkpoints) {
      std::printf("| %s | %.2f | %zu | %.3f | %zu | %.4f | %s | %s | %.3g |\n", r.name.c_str(), c.t, c.fluid,
                  c.closest_dx, c.deep_surface, 100 * c.density_drift,
                  r.tank ? std::to_string(c.p_rms_pct).c_str() : "-", r.tank ? std::to_string(c.moved_dx).c_str() : "-",
                  c.vmax);
      if (csv) {
        csv << '"' << r.name << "\"," << c.t << ',' << c.fluid << ',' << c.removed << ',' << c.closest_dx << ','
            << c.deep_surface << ',' << c.density_drift << ',' << c.p_rms_pct << ',' << c.moved_dx << ',' << c.vmax
            << '\n';
      }
      if (r.tank && c.t > r.held_until + 1e-9 && c.t < r.held_until + 0.5 + 1e-9) {
        std::printf("| (does not hold: %s) |||||||\n", not_holding(c).c_str());
      }
    }
    std::printf("\n%s: %s at t = %.3f s after %.0f s of wall time%s%s\n\n", r.name.c_str(),
                r.completed ? "completed" : "stopped", r.reached, r.wall_s, r.completed ? "" : ": ",
                r.failure.c_str());
    if (r.tank) {
      std::printf("%s: held until t = %.1f s of %.0f s\n\n", r.name.c_str(), r.held_until, tank_end);
      check(r.held_until >= 1.0, r.name + ": held only until " + std::to_string(r.held_until) + " s < 1 s");
    }
    // Any stop must be a named RunFailure: "step N (t = T s): cause".
    if (!r.completed) check(r.failure.rfind("step ", 0) == 0, r.name + ": a stop that names no step: " + r.failure);
  }
  std::printf("%s\n", ok ? "soak: every declared bound holds" : "soak: FAILED");
  return ok ? 0 : 1;
}
