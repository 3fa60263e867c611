/**
# Verification: the hydrostatic tank

**Paper artefact:** none; the sign test of the whole ISPH step, and the
simplest state the gate flow of §6.1 starts from.
**Command:** `ctest -L verification -R hydrostatic` or
`build/verification/hydrostatic_tank [--configuration paper|ghost] [--quick]
[--csv FILE] [--free-surface-pressure NAME] [--surface-gradient-factor F]
[--density-source NAME]` (the options after the configuration override it,
to measure the alternatives of errata E-13; the ctests run the two
configurations, `verification.hydrostatic_tank` and
`verification.hydrostatic_tank_ghost`).
**Runtime:** paper about 3 min, ghost about 5 min on one core (`--quick`:
dx = 3.5 mm only, under a minute).

Water 0.15 m deep at rest in a tank 0.15 m wide (the water block of §6.1),
at dx = 3.5 mm and 1.75 mm, for both projections and both Laplacians, run
to t = 1 s, in two configurations:

- `paper`: §3.5 as printed (P = 0 on the surface particles, their gradient
  doubled), projection 2 with the Ataie-Ashtiani & Shobeyri source
  (Eq. 20), the paper's dt = 1 ms at both spacings;
- `ghost`: P = 0 half a spacing above the surface particles by extrapolated
  air ghosts (`air_ghost_extrapolated`, gradient factor 1,
  src/isph/boundaries/free_surface_pressure.hpp); a density feedback in both
  projections: projection 2 with Shao & Lo's summation-density source
  (Eq. 19), projection 1 with 2/3 of it added to Eq. (25)
  (`method.density_correction = relaxed`, src/isph/projections/density_error_source.hpp),
  the surface particles' density counting the ghosts on the empty lattice
  sites; and dt = 1 ms dx / 3.5 mm (Eq. 19 at 1.75 mm and 1 ms lets the bed
  rows blow up within 0.05 s with either surface condition).

At checkpoints we compare the pressure of the interior fluid particles with
the hydrostatic one,

    P_ref = rho0 g (y_s - y),

y_s the height where the method imposes P = 0: the initial top row for the
paper's (the discrete free surface sits on the surface particles, half a
spacing below the top of the water column); the top of the water, half a
spacing above the top row, for `air_ghost_extrapolated` (and one spacing
above it for `air_ghost`, on its first row of ghosts). The column "zero/dx"
is where the fitted P(y) vanishes, above the top row, and "(col,row)"
where the particle that moved most started. Errors are relative to
rho0 g y_s. We also follow the largest displacement of any fluid particle
(in dx), the largest speed, and E_d of Eq. (24).

## What we found (the reason for the bounds below)
*Paper's configuration.* The pressure is hydrostatic to well under 1 % of
rho0 g H early on, positive and rising with depth. But at the two corners
where the free surface meets the side walls a disturbance grows
exponentially (about 20 /s, independent of dt, viscosity and Laplacian)
until the surface layer overturns, at t = 0.2-0.3 s at dx = 3.5 mm: a
static instability of the top two lattice rows, whose surface particles at
P = 0 have no sideways stiffness of their own (verification/surface_mode.cpp,
errata E-13).

*Ghost configuration.* With P = 0 half a spacing above the surface
particles the top rows are stable and the fitted zero of P(y) sits
0.44-0.46 dx above the top row (it is put at 0.5 dx). With a density feedback
both projections hold the tank for the whole second: RMS 0.45-0.47 % of
rho0 g H, largest displacement 0.03-0.04 dx, at both spacings and with
both Laplacians. The 0.45 % is the floor of the lattice: the symmetric
gradient of a linear pressure on the square lattice at h = 1.2 dx is 0.991
of its value (the cubic spline's normalisation,
tests/boundaries/free_surface_pressure_test.cpp reads -9.72 for -9.81), so the
equilibrium slope is 1.009 rho0 g and the RMS of that slope error over the
column is 0.9 % / sqrt(3) = 0.52 % (a lattice error, not a convergence
error: it does not change with dx at fixed h/dx, E-07). Without the
density term, projection 1 (and projection 2 with Eq. 20, the same source
by §5) compresses its top rows (first order in dt) and after 0.2 s the
column rearranges (2-10 dx by 0.5 s; E-13).

## Declared bounds (the test fails outside them)
Paper's configuration, every combination:
- at t = 0.05 s: no fluid particle has moved more than 0.25 dx (the
  target "a small fraction of dx"), and the RMS pressure error is below 1 %;
- at t = 0.1 s (the paper's gate run lasts 0.14 s):
  - sign: the pressure rises with depth (the regression slope of P on y is
    negative and within 5 % of -rho0 g);
  - the RMS pressure error is below 1 % of rho0 g H, the largest below 2 %;
  - no fluid particle has moved more than 1 dx (the corner disturbance is
    growing by then: 0.04 to 0.47 dx measured);
  - |E_d| (continuity form, interior) has stayed below 1e-3.
Ghost configuration, every combination, at every checkpoint to t = 1 s:
the run is alive; RMS error below 0.6 % of rho0 g H (the 0.52 % lattice
floor above, plus 0.08 %, the offset of a level 0.035 dx off: the margin
catches a surface condition that puts its zero a tenth of a spacing
wrong); slope within 2 % of -rho0 g; the fitted zero within 0.25 dx of the
top of the water (a quarter of the spacing it is put at); no particle moved
more than 0.25 dx (the target "a small fraction of dx"); |E_d| below 1e-3.
At t = 1 s the chapter prints the numbers against the targets set for it
(0.5 % and 0.25 dx) and says "NOT MET" where they fail (the paper's
configuration); those lines report, they do not decide.
*/
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "cli/openmp_wait.hpp"
#include "isph/boundaries/geometry.hpp"
#include "isph/simulation/simulation.hpp"

using namespace isph;

namespace {

struct Snapshot {
  Real t = 0, p_rms = 0, p_max = 0, slope = 0, drift = 0, vmax = 0, ed_max = 0;
  Real zero_dx = 0;  ///< height where the fitted P(y) vanishes, above the initial top row [dx]
  int drift_col = 0, drift_row = 0;  ///< where the particle that moved most started: columns from the nearer side, rows from the top
  bool failed = false;
  std::string failure;
};

struct Run {
  std::string projection, laplacian;
  Real dx;
  std::size_t particles = 0;
  double wall_s = 0;
  std::vector<Snapshot> snaps;
};

Snapshot measure(const Simulation& sim, const ParticleSet& initial, Real y_s, Real y_top, Real ed_max) {
  const auto& s = sim.particles();
  const Real rho_g = sim.parameters().fluid.rho0 * std::abs(sim.parameters().fluid.g.y);
  Snapshot r;
  r.t = sim.time();
  r.ed_max = ed_max;
  Real sum2 = 0, sy = 0, sp = 0, syy = 0, syp = 0;
  std::size_t n = 0;
  Real xmin = 1e30, xmax = -1e30;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] == ParticleKind::Fluid) xmin = std::min(xmin, initial.x[i]), xmax = std::max(xmax, initial.x[i]);
  }
  const Real dx = sim.parameters().dx;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] != ParticleKind::Fluid) continue;
    const Real d = std::hypot(s.x[i] - initial.x[i], s.y[i] - initial.y[i]);
    if (d > r.drift) {
      r.drift = d;
      r.drift_col = static_cast<int>(std::lround(std::min(initial.x[i] - xmin, xmax - initial.x[i]) / dx));
      r.drift_row = static_cast<int>(std::lround((y_top - initial.y[i]) / dx));
    }
    r.vmax = std::max(r.vmax, std::hypot(s.vx[i], s.vy[i]));
    if (s.free_surface[i]) continue;
    const Real e = s.p[i] - rho_g * (y_s - s.y[i]);
    sum2 += e * e;
    r.p_max = std::max(r.p_max, std::abs(e));
    sy += s.y[i];
    sp += s.p[i];
    syy += s.y[i] * s.y[i];
    syp += s.y[i] * s.p[i];
    ++n;
  }
  const Real N = static_cast<Real>(n);
  r.p_rms = std::sqrt(sum2 / N) / (rho_g * y_s);
  r.p_max /= rho_g * y_s;
  const Real beta = (N * syp - sy * sp) / (N * syy - sy * sy), alpha = (sp - beta * sy) / N;
  r.slope = beta / (-rho_g);
  r.zero_dx = (-alpha / beta - y_top) / sim.parameters().dx;
  r.drift /= sim.parameters().dx;
  return r;
}

Run run(const std::string& projection, const std::string& laplacian, Real dx,
        const std::vector<Real>& checkpoints, const IsphParameters& base, bool dt_with_dx) {
  // dt_with_dx: dt = base dt x dx / 3.5 mm (the ghost configuration)
  IsphParameters p = base;
  p.dx = dx;
  if (dt_with_dx) p.time.dt_fixed = base.time.dt_fixed * dx / 0.0035;
  p.projection = projection;
  p.ppe.laplacian = pressure_laplacian_from_name(laplacian);
  const Real H = 0.15;
  const LatticeGeometry g = tank_geometry(0.15, H, 0.2, dx);
  ParticleSet s;
  BoundaryMap map = lay_particles(g, p.fluid, s);
  const ParticleSet initial = s;
  // Where the method imposes P = 0: on the top row (the paper's), or on the
  // first row of air ghosts, one spacing above it (air_ghost, E-13).
  const Real y_top = g.water[0].b1 * dx;
  const Real y_s = y_top + (p.ppe.free_surface_pressure == FreeSurfacePressure::AirGhost ? dx
                            : p.ppe.free_surface_pressure == FreeSurfacePressure::AirGhostExtrapolated
                                ? air_ghost_surface_distance(dx)
                                : 0.0);
  Run out{projection, laplacian, dx, s.size(), 0, {}};
  Simulation sim(std::move(s), std::move(map), p, flow_box_m(g));
  const auto t0 = std::chrono::steady_clock::now();
  Real ed_max = 0;
  for (const Real tc : checkpoints) {
    Snapshot snap;
    try {
      while (sim.time() < tc - 0.5 * p.time.dt_fixed) {
        const StepReport r = sim.step();
        ed_max = std::max(ed_max, std::abs(r.error.interior_continuity));
      }
      snap = measure(sim, initial, y_s, y_top, ed_max);
    } catch (const RunFailure& e) {
      snap.t = tc;
      snap.failed = true;
      snap.failure = e.what();
    }
    out.snaps.push_back(snap);
    if (snap.failed) break;
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  isph::cli::use_short_openmp_spin(argv);  // threads that do not wait on a busy core
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress shows line by line under ctest
  bool quick = false, ghost = false;
  std::string csv_path;
  IsphParameters base;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[a], "--configuration") == 0 && a + 1 < argc) {
      const std::string c = argv[++a];
      if (c == "ghost") {
        base.ppe.free_surface_pressure = FreeSurfacePressure::AirGhostExtrapolated;
        base.surface_gradient_factor = 1.0;
        base.density_source = DensitySource::ShaoLo2003;
        base.density_correction = DensityCorrection::Relaxed;
        ghost = true;
      } else if (c != "paper") {
        std::fprintf(stderr, "%s: --configuration must be paper or ghost, not '%s'\n", argv[0], c.c_str());
        return 2;
      }
    } else if (std::strcmp(argv[a], "--free-surface-pressure") == 0 && a + 1 < argc) {
      base.ppe.free_surface_pressure = free_surface_pressure_from_name(argv[++a]);
    } else if (std::strcmp(argv[a], "--density-source") == 0 && a + 1 < argc) {
      base.density_source = density_source_from_name(argv[++a]);
    } else if (std::strcmp(argv[a], "--surface-gradient-factor") == 0 && a + 1 < argc) {
      base.surface_gradient_factor = std::stod(argv[++a]);
    } else if (std::strcmp(argv[a], "--csv") == 0 && a + 1 < argc) {
      csv_path = argv[++a];
    } else {
      std::fprintf(stderr,
                   "usage: %s [--quick] [--csv FILE] [--free-surface-pressure NAME] "
                   "[--surface-gradient-factor F] [--density-source NAME]\n",
                   argv[0]);
      return 2;
    }
  }
  const std::vector<Real> checkpoints{0.05, 0.1, 0.2, 0.5, 1.0};
  std::vector<Real> spacings{0.0035};
  if (!quick) spacings.push_back(0.00175);

  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    csv << "projection,laplacian,dx,t,p_rms,p_max,slope,drift_dx,vmax,ed_max,failed\n";
  }
  int failures = 0;
  std::printf("free-surface pressure %s, surface gradient x %g, density source (projection 2) %s, "
              "density correction (projection 1) %s\n",
              to_string(base.ppe.free_surface_pressure), base.surface_gradient_factor,
              to_string(base.density_source), to_string(base.density_correction));
  std::printf("%-17s %-12s %6s %5s | %7s %7s %6s %8s %8s %8s %7s  %s\n", "projection", "laplacian", "dx[mm]",
              "t[s]", "Prms[%]", "Pmax[%]", "slope", "drift/dx", "vmax", "|Ed|max", "zero/dx", "(col,row)");
  for (const Real dx : spacings) {
    for (const char* proj : {"divergence_free", "density_invariant"}) {
      for (const char* lap : {"shao_lo_2003", "lee_2008"}) {
        const Run r = run(proj, lap, dx, checkpoints, base, /*dt_with_dx=*/ghost);
        for (const auto& s : r.snaps) {
          if (s.failed) {
            std::printf("%-17s %-12s %6.2f %5.2f | run failed: %s\n", proj, lap, dx * 1e3, s.t,
                        s.failure.c_str());
          } else {
            std::printf("%-17s %-12s %6.2f %5.2f | %7.3f %7.3f %6.3f %8.3f %8.2e %8.1e %7.2f  (%d,%d)\n", proj, lap,
                        dx * 1e3, s.t, 100 * s.p_rms, 100 * s.p_max, s.slope, s.drift, s.vmax,
                        s.ed_max, s.zero_dx, s.drift_col, s.drift_row);
          }
          if (csv.is_open()) {
            csv << proj << ',' << lap << ',' << dx << ',' << s.t << ',' << s.p_rms << ',' << s.p_max
                << ',' << s.slope << ',' << s.drift << ',' << s.vmax << ',' << s.ed_max << ','
                << (s.failed ? 1 : 0) << '\n';
          }
          auto check = [&](bool ok, const char* what) {
            if (!ok) {
              std::printf("FAIL (%s, %s, dx %.2f mm, t = %.2f s): %s\n", proj, lap, dx * 1e3, s.t, what);
              ++failures;
            }
          };
          if (!ghost && std::abs(s.t - 0.05) < 1e-9) {  // the paper's: declared bounds at t = 0.05 s
            check(!s.failed, "the run failed before 0.05 s");
            check(s.failed || s.drift < 0.25, "no particle moved more than 0.25 dx");
            check(s.failed || s.p_rms < 0.01, "RMS pressure error below 1 % of rho0 g H");
          }
          if (!ghost && std::abs(s.t - 0.1) < 1e-9) {  // the paper's: declared bounds at t = 0.1 s
            check(!s.failed, "the run failed before 0.1 s");
            if (!s.failed) {
              check(s.slope > 0.95 && s.slope < 1.05, "pressure slope within 5 % of -rho0 g");
              check(s.p_rms < 0.01, "RMS pressure error below 1 % of rho0 g H");
              check(s.p_max < 0.02, "largest pressure error below 2 % of rho0 g H");
              check(s.drift < 1.0, "no particle moved more than 1 dx");
              check(s.ed_max < 1e-3, "|E_d| below 1e-3");
            }
          }
          if (ghost) {  // the ghost configuration: declared bounds at every checkpoint to 1 s
            check(!s.failed, "the run failed before 1 s");
            if (!s.failed) {
              check(s.p_rms < 0.006, "RMS pressure error below 0.6 % of rho0 g H (the lattice floor 0.52 % + 0.08 %)");
              check(std::abs(s.slope - 1) < 0.02, "pressure slope within 2 % of -rho0 g");
              check(std::abs(s.zero_dx - 0.5) < 0.25, "fitted P(y) = 0 within 0.25 dx of the top of the water");
              check(s.drift < 0.25, "no particle moved more than 0.25 dx");
              check(s.ed_max < 1e-3, "|E_d| below 1e-3");
            }
          }
          if (std::abs(s.t - 1.0) < 1e-9 && !s.failed) {
            std::printf("  at 1 s: RMS %.3f %% (target 0.5 %%: %s), drift %.2f dx (target 0.25 dx: %s)\n",
                        100 * s.p_rms, s.p_rms < 0.005 ? "met" : "NOT MET", s.drift,
                        s.drift < 0.25 ? "met" : "NOT MET");
          }
        }
        std::printf("  (%zu particles, %.1f s wall)\n", r.particles, r.wall_s);
      }
    }
  }
  std::printf("\n%s: %d check(s) failed\n", failures == 0 ? "PASS" : "FAIL", failures);
  return failures == 0 ? 0 : 1;
}
