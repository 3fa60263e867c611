// Benchmark of one ISPH step, phase by phase (search, density and free
// surface, PPE assembly, PPE solve, everything else), for a hydrostatic
// tank 0.15 m x 0.15 m (about the paper's 2276 particles at dx = 3.5 mm)
// and for tanks of about 1e4 and 1e5 particles, with both projections.
// The time step scales with dx from the paper's (dt = 1 ms at dx = 3.5 mm):
// dt = 1 ms dx / 3.5 mm. At 1e5 particles the paper's fixed 1 ms, and even
// 1 ms sqrt(dx/3.5 mm), let the surface layer of the still tank overturn
// within 25 steps (errata E-13).
// Reported: time per particle-step [us], beside the paper's Table 1
// (568.83 s / (2276 particles x 170 steps) = 1470 us). Run with
// OMP_NUM_THREADS=1 and =2 to compare thread counts (with
// ISPH_THREAD_CHOICE=fixed, so that the two-thread steps are not run on one
// thread where that measures cheaper; isph/sph/thread_choice.hpp):
//   OMP_NUM_THREADS=1 build/verification/step_benchmark [steps] [amg|jacobi|ilut]
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "cli/openmp_wait.hpp"
#include "isph/boundaries/geometry.hpp"
#include "isph/simulation/simulation.hpp"

using namespace isph;

int main(int argc, char** argv) {
  isph::cli::use_short_openmp_spin(argv);  // threads that do not wait on a busy core
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const int steps = argc > 1 ? std::atoi(argv[1]) : 50;
  const PpePreconditioner preconditioner =
      ppe_preconditioner_from_name(argc > 2 ? argv[2] : "amg");
  std::printf("threads %d, %d steps from rest, dt = 1 ms dx/3.5 mm, PPE tolerance %g (BiCGSTAB + %s)\n",
              omp_get_max_threads(), steps, PpeParameters{}.tolerance, argc > 2 ? argv[2] : "amg");
  std::printf("%-17s %8s %8s | %8s %8s %8s %8s %8s | %8s %6s\n", "projection", "dx[mm]", "N",
              "search", "density", "assembly", "solve", "other", "total", "iters");
  for (const Real dx : {0.0035, 0.15 / 95.0, 0.15 / 310.0}) {
    for (const char* proj : {"divergence_free", "density_invariant"}) {
      IsphParameters p;
      p.dx = dx;
      p.projection = proj;
      p.time.dt_fixed = 1e-3 * dx / 0.0035;
      p.ppe.preconditioner = preconditioner;
      const LatticeGeometry g = tank_geometry(0.15, 0.15, 0.2, dx);
      ParticleSet s;
      BoundaryMap map = lay_particles(g, p.fluid, s);
      const std::size_t n = s.size();
      Simulation sim(std::move(s), std::move(map), p, flow_box_m(g));
      PhaseTimings sum;
      long iterations = 0;
      for (int k = 0; k < steps; ++k) {
        const StepReport r = sim.step();
        sum += r.timings;
        iterations += r.ppe.iterations;
      }
      const double per = 1e6 / (static_cast<double>(n) * steps);  // us per particle-step
      std::printf("%-17s %8.3f %8zu | %8.3f %8.3f %8.3f %8.3f %8.3f | %8.3f %6.1f\n", proj, dx * 1e3, n,
                  sum.search * per, sum.density * per, sum.ppe_assembly * per, sum.ppe_solve * per,
                  sum.update * per, sum.total() * per, static_cast<double>(iterations) / steps);
    }
  }
  std::printf("(columns: microseconds per particle-step; the paper's Table 1: 1470 us)\n");
  return 0;
}
