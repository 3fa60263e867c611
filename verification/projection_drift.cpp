/**
# Verification: the two projections are one equation, but not one scheme

**Paper artefact:** the claim of §5 (Eqs. 25, 26) and its limit.
**Command:** `ctest -L verification -R projection_drift` or
`build/verification/projection_drift [--csv FILE]`.
**Runtime:** about 15 s on 2 cores.

tests/projections/projection_equivalence_test.cpp proves that, for the same particle
state, the two projections solve the same PPE and give the same pressure and
velocity. In time stepping they still differ: projection (1) evaluates the
PPE and the pressure gradient at r* = r_t + V_t dt (Eq. 9), projection (2)
at r* = r_t + V* dt (Eq. 18). The two r* differ by (V* - V_t) dt =
(g + nu lap V) dt^2 per step, so the two schemes are two first-order
splittings of the same equations and their trajectories should separate by
O(dt) over a fixed time.

We run the gate of §6.1 (geometry: src/isph/boundaries/geometry.hpp, errata E-14) with
both projections from the same initial state to t = 0.14 s (the last time of
Fig. 4), at dt = 1 ms (the paper's) and 0.5 ms, and measure the separation
|r1 - r2| of each fluid particle (RMS and max over particles, in dx).

## What we measured (first run, dx = 3.5 mm)
The RMS separation grows from 4e-4 dx at 0.02 s to 0.12 dx at 0.1 s and
0.45 dx at 0.14 s; the largest one reaches 6 dx at 0.14 s: a few particles
of the splashing jet front take different paths, and from about 0.1 s on the
separation grows exponentially (e-folding about 0.02 s) whatever dt, the
mark of a chaotic free-surface flow rather than of a scheme error. Up to
0.1 s halving dt halves the separation (ratio 1.5 to 2.8).

## Declared bounds (set after that first measurement, for the reasons given)
- The schemes are not identical: the RMS separation at 0.14 s is above
  1e-4 dx (round-off would give 1e-12).
- They resolve the same flow: the RMS separation at 0.14 s is below one
  particle spacing.
- The difference is first order in dt while it is not yet dominated by the
  chaotic growth: at t = 0.1 s halving dt divides the RMS separation by a
  factor between 1.5 and 3 (2 for first order, 4 for second).
*/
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

struct Separation {
  Real t, rms_dx, max_dx;
};

std::vector<Separation> separations(Real dt, const std::vector<Real>& times) {
  IsphParameters p;
  p.time.dt_fixed = dt;
  const LatticeGeometry g = gate_geometry(GateDimensions{}, p.dx);
  ParticleSet s;
  const BoundaryMap map = lay_particles(g, p.fluid, s);
  IsphParameters p1 = p, p2 = p;
  p1.projection = "divergence_free";
  p2.projection = "density_invariant";
  Simulation a(s, map, p1, flow_box_m(g)), b(s, map, p2, flow_box_m(g));
  std::vector<Separation> out;
  for (const Real t : times) {
    while (a.time() < t - 0.5 * dt) {
      (void)a.step();
      (void)b.step();
    }
    Real sum2 = 0, mx = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.kind[i] != ParticleKind::Fluid) continue;
      const Real d = std::hypot(a.particles().x[i] - b.particles().x[i],
                                a.particles().y[i] - b.particles().y[i]);
      sum2 += d * d;
      mx = std::max(mx, d);
      ++n;
    }
    out.push_back({t, std::sqrt(sum2 / static_cast<Real>(n)) / p.dx, mx / p.dx});
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  isph::cli::use_short_openmp_spin(argv);  // threads that do not wait on a busy core
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress shows line by line under ctest
  std::string csv_path;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "--csv") == 0 && k + 1 < argc) {
      csv_path = argv[++k];
    } else {
      std::fprintf(stderr, "usage: %s [--csv FILE]\n", argv[0]);
      return 2;
    }
  }
  const std::vector<Real> times{0.02, 0.04, 0.06, 0.08, 0.10, 0.12, 0.14};
  const auto coarse = separations(1e-3, times);
  const auto fine = separations(5e-4, times);
  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    csv << "t,rms_dx_dt1ms,max_dx_dt1ms,rms_dx_dt0.5ms,max_dx_dt0.5ms\n";
  }
  std::printf("%6s | %12s %12s | %12s %12s | %6s\n", "t[s]", "RMS dt=1ms", "max dt=1ms", "RMS dt=.5ms",
              "max dt=.5ms", "ratio");
  for (std::size_t k = 0; k < times.size(); ++k) {
    std::printf("%6.2f | %12.3e %12.3e | %12.3e %12.3e | %6.2f\n", times[k], coarse[k].rms_dx,
                coarse[k].max_dx, fine[k].rms_dx, fine[k].max_dx, coarse[k].rms_dx / fine[k].rms_dx);
    if (csv.is_open()) {
      csv << times[k] << ',' << coarse[k].rms_dx << ',' << coarse[k].max_dx << ',' << fine[k].rms_dx
          << ',' << fine[k].max_dx << '\n';
    }
  }
  int failures = 0;
  auto check = [&](bool ok, const char* what) {
    if (!ok) {
      std::printf("FAIL: %s\n", what);
      ++failures;
    }
  };
  const Real rms = coarse.back().rms_dx;
  const Real ratio = coarse[4].rms_dx / fine[4].rms_dx;  // t = 0.10 s
  check(rms > 1e-4, "the projections differ in time stepping (RMS separation > 1e-4 dx)");
  check(rms < 1.0, "they resolve the same flow (RMS separation < 1 dx at 0.14 s)");
  check(ratio > 1.5 && ratio < 3.0, "the separation is first order in dt at 0.1 s (ratio in [1.5, 3])");
  std::printf("\n%s: %d check(s) failed\n", failures == 0 ? "PASS" : "FAIL", failures);
  return failures == 0 ? 0 : 1;
}
