// isph-demo: a short demonstration run of the suite (the main job until the
// reproduction existed; now `cmake --workflow --preset demo`).
//
// 1. The SPH core (§3.1-§3.4) on the water block of the paper's gate scene
//    (§6.1: 0.15 m x 0.15 m at dx = 3.5 mm): neighbours, summation density.
// 2. The gate of §6.1 opened at t = 0, run to t = 0.14 s (the last time of
//    Fig. 4) with both projections: steps, PPE iterations, the front
//    position on the bed, the jet speed against sqrt(2 g h), and the cost
//    per particle-step beside the paper's Table 1.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "cli/openmp_wait.hpp"
#include "isph/boundaries/geometry.hpp"
#include "isph/sph/governing_equations.hpp"
#include "isph/sph/kernel.hpp"
#include "isph/sph/lattice.hpp"
#include "isph/sph/neighbour_search.hpp"
#include "isph/simulation/simulation.hpp"
#include "isph/sph/sph_operators.hpp"

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void core_demo() {
  using namespace isph;
  const FluidProperties fluid;
  const Real dx = 0.0035, side = 0.15;  // §6.1
  const auto n_side = static_cast<std::size_t>(std::lround(side / dx));
  const CubicSplineKernel2D kernel(1.2 * dx);  // §3.3: h = 1.2 dx

  ParticleSet s;
  add_lattice_block(s, 0.0, 0.0, n_side, n_side, dx, fluid.rho0, ParticleKind::Fluid);
  std::printf("1. SPH core: water block %.3f m x %.3f m, dx = %.4f m, h = %.5f m: %zu particles\n",
              side, side, dx, kernel.h(), s.size());
  CellLinkedList cells(kernel.support_radius());
  NeighbourList nl;
  cells.build(s.x, s.y);  // a first, untimed pass starts the OpenMP threads
  cells.find_neighbours(s.x, s.y, nl);
  auto t0 = std::chrono::steady_clock::now();
  cells.build(s.x, s.y);
  cells.find_neighbours(s.x, s.y, nl);
  const double t_search = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  std::vector<Real> rho(s.size());
  density_summation(s, nl, kernel, rho);  // Eq. (2)
  const double t_density = seconds_since(t0);

  Real rho_in_min = 1e300, rho_in_max = 0, rho_min = 1e300;
  std::size_t below_beta = 0;
  const Real beta = 0.99, margin = kernel.support_radius();
  for (std::size_t i = 0; i < s.size(); ++i) {
    rho_min = std::min(rho_min, rho[i]);
    if (rho[i] <= beta * fluid.rho0) ++below_beta;
    const bool interior = s.x[i] > margin && s.x[i] < side - margin && s.y[i] > margin &&
                          s.y[i] < side - margin;
    if (interior) {
      rho_in_min = std::min(rho_in_min, rho[i]);
      rho_in_max = std::max(rho_in_max, rho[i]);
    }
  }
  std::printf("   cell grid %zu x %zu cells of %.5f m; %.2f neighbours per particle\n", cells.cells_x(),
              cells.cells_y(), cells.cell_size(),
              static_cast<double>(nl.pair_count()) / static_cast<double>(s.size()));
  std::printf("   interior rho/rho0 in [%.6f, %.6f] (Eq. 2 on a square lattice, h = 1.2 dx)\n",
              rho_in_min / fluid.rho0, rho_in_max / fluid.rho0);
  std::printf("   lowest rho/rho0 %.4f (a corner); %zu particles have rho <= %.2f rho0 (§3.5)\n",
              rho_min / fluid.rho0, below_beta, beta);
  std::printf("   time: search %.3f ms, density %.3f ms\n", 1e3 * t_search, 1e3 * t_density);
}

void gate_demo(const char* projection) {
  using namespace isph;
  IsphParameters p;
  p.projection = projection;
  const GateDimensions d;
  const LatticeGeometry g = gate_geometry(d, p.dx);
  ParticleSet s;
  BoundaryMap map = lay_particles(g, p.fluid, s);
  std::size_t n_fluid = 0;
  for (const auto k : s.kind) n_fluid += k == ParticleKind::Fluid ? 1 : 0;
  Simulation sim(std::move(s), std::move(map), p, flow_box_m(g));
  const auto t0 = std::chrono::steady_clock::now();
  long iterations = 0;
  Real vmax = 0;
  while (sim.time() < 0.14 - 0.5 * p.time.dt_fixed) {
    const StepReport r = sim.step();
    iterations += r.ppe.iterations;
    vmax = r.vmax;
  }
  const double wall = seconds_since(t0);
  const auto& q = sim.particles();
  Real front = 0, head = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q.kind[i] != ParticleKind::Fluid) continue;
    if (q.y[i] < 3 * p.dx) front = std::max(front, q.x[i]);
    if (q.x[i] < 0.05) head = std::max(head, q.y[i]);  // the water level far upstream
  }
  const double per = 1e6 * wall / (static_cast<double>(q.size()) * static_cast<double>(sim.steps()));
  std::printf("   %-17s %zu steps, %.0f PPE iterations per step, %.2f s wall (%.2f us per particle-step)\n",
              projection, sim.steps(), static_cast<double>(iterations) / static_cast<double>(sim.steps()),
              wall, per);
  std::printf("   %-17s front on the bed at x = %.3f m (%.3f m past the gate), upstream level %.3f m,\n",
              "", front, front - (d.tank_length + d.gate_thickness), head);
  std::printf("   %-17s fastest particle %.2f m/s against sqrt(2 g h) = %.2f m/s for that level\n", "",
              vmax, std::sqrt(2 * 9.81 * head));
}
}  // namespace

int main(int, char** argv) {
  isph::cli::use_short_openmp_spin(argv);  // threads that do not wait on a busy core
  core_demo();
  std::printf("\n2. The gate of §6.1 (geometry: errata E-14), opened at t = 0, to t = 0.14 s\n");
  for (const char* projection : {"divergence_free", "density_invariant"}) gate_demo(projection);
  std::printf("   (the paper's Table 1: 568.83 s for 2276 points and 170 steps, 1470 us per particle-step)\n");
  return 0;
}
