/**
# Diagnostic: the growing mode of the tank at rest (errata E-13)

**Command:** `build/verification/surface_mode [--free-surface-pressure
dirichlet_on_particles|air_ghost|air_ghost_extrapolated] [--surface-gradient-factor F]` (a few
seconds; not a test, it prints measurements and always succeeds).

The tank of `hydrostatic_tank.cpp` (0.15 m x 0.15 m, dx = 3.5 mm), from
rest, one step of the divergence-free projection up to the solved pressure.
We then displace the particles of one row by a zig-zag (every other column
by +eps, the others by -eps, eps = 1e-4 dx, columns 11..31, far from the
walls) and measure how the horizontal acceleration a_x = -f (1/rho) grad_x P
(f = 2 at the surface, §3.5) of the particles in the middle columns
changes, once with the pressure solved again at the displaced positions
("full") and once with the pressure of the undisplaced state ("frozen").
Per unit displacement this gives the stiffness matrix of the zig-zag of the
top row (surface, P = 0) and the second row,

    d/dt^2 (x_top, x_second) = K (x_top, x_second),  K = [[k_tt, k_ts], [k_st, k_ss]],

and the growth rate sqrt(lambda_max(K)) if K has a positive eigenvalue.

## What it shows (measured, see errata E-13)
k_tt is weak (about -46 s^-2) because the surface particles carry P = 0 and
so exert nothing on each other: only the rows below hold a surface particle
in place, and the row directly below, pushing straight up, tips it sideways
when either moves. The coupling through the symmetric pair force,
proportional to the second row's pressure, is strong (k_st about -800,
k_ts = f k_st about -1600 s^-2). k_tt k_ss < k_ts k_st, so K has a positive
eigenvalue, about +330 s^-2: growth at about 18 /s, the rate of E-13. The
full and frozen numbers agree: the PPE's response plays no part; it is the
pressure-gradient force on a square lattice with P = 0 on its top row.

With `--free-surface-pressure air_ghost` (free_surface_pressure.hpp: P = 0
on the air outside, the surface particles unknowns) and factor 1:
k_tt -1973, k_ts -1442, k_st -2478, k_ss -5467 s^-2, both eigenvalues
negative: the top two rows are stable (with factor 2: -3945, -2883, -2478,
-5467, stable as well; the tank run says to drop the doubling, E-13).
With `air_ghost_extrapolated` (P = 0 half a spacing above the top row)
and factor 1: -825, -44, -1613, -4214 s^-2, largest eigenvalue -804: stable.
*/
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cli/openmp_wait.hpp"
#include "isph/boundaries/boundaries.hpp"
#include "isph/boundaries/free_surface_pressure.hpp"
#include "isph/boundaries/geometry.hpp"
#include "isph/projections/isph_parameters.hpp"
#include "isph/pressure/ppe_source.hpp"
#include "isph/projections/step_workspace.hpp"

using namespace isph;

namespace {

struct Accel {
  std::vector<Real> ax, p;
};

// One step of projection 1 from the state s up to the solved pressure; then
// a_x from that pressure, or from `frozen` if given.
Accel solve(const IsphParameters& p, const BoundaryMap& map, ParticleSet& s, Real dt,
            const std::vector<Real>* frozen) {
  StepWorkspace ws(p, s, map);
  ws.search_and_density();
  ws.flag_free_surface();
  ws.body_and_viscous_acceleration(dt);
  ws.save_start_of_step();
  ws.predict_positions(StepWorkspace::PredictWith::StartVelocity, dt);
  ws.predict_velocity(dt);
  ws.search_and_density();
  ws.flag_free_surface();
  ws.source().resize(s.size());
  ppe_source_velocity_divergence(s, ws.neighbours(), ws.kernel(), s.vx, s.vy, dt, ws.source());
  ws.solve_pressure();
  if (frozen) s.p = *frozen;
  std::vector<Real> gx(s.size()), gy(s.size());
  pressure_gradient_with_walls(s, ws.neighbours(), ws.kernel(), map, gx, gy);
  if (has_air_ghosts(p.ppe.free_surface_pressure)) {
    add_air_ghost_gradient(s, ws.neighbours(), ws.kernel(), gx, gy, p.ppe.free_surface_pressure, p.dx);
  }
  Accel a{std::vector<Real>(s.size()), s.p};
  for (std::size_t i = 0; i < s.size(); ++i) {
    a.ax[i] = -(s.free_surface[i] ? p.surface_gradient_factor : 1.0) * gx[i];
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  isph::cli::use_short_openmp_spin(argv);  // threads that do not wait on a busy core
  IsphParameters p;
  for (int a = 1; a + 1 < argc; a += 2) {  // --free-surface-pressure NAME, --surface-gradient-factor F
    const std::string key = argv[a];
    if (key == "--free-surface-pressure") {
      p.ppe.free_surface_pressure = free_surface_pressure_from_name(argv[a + 1]);
    } else if (key == "--surface-gradient-factor") {
      p.surface_gradient_factor = std::stod(argv[a + 1]);
    } else {
      std::fprintf(stderr, "usage: %s [--free-surface-pressure NAME] [--surface-gradient-factor F]\n", argv[0]);
      return 2;
    }
  }
  const Real dx = p.dx, dt = p.time.dt_fixed;
  const LatticeGeometry g = tank_geometry(0.15, 0.15, 0.2, dx);
  ParticleSet s0;
  const BoundaryMap map = lay_particles(g, p.fluid, s0);
  const int top = g.water[0].b1, mid = (g.water[0].a0 + g.water[0].a1) / 2;
  const Real eps = 1e-4 * dx;
  const auto node = [&](std::size_t i, int& a, int& b) {
    a = static_cast<int>(std::lround(s0.x[i] / dx));
    b = static_cast<int>(std::lround(s0.y[i] / dx));
  };
  const auto zig = [](int a) { return (a % 2 != 0) ? 1.0 : -1.0; };
  ParticleSet base = s0;
  const Accel A = solve(p, map, base, dt, nullptr);
  Real K[2][2][2] = {};  // [full/frozen][responding row][displaced row]
  for (int moved = 0; moved < 2; ++moved) {
    ParticleSet sB = s0;
    for (std::size_t i = 0; i < sB.size(); ++i) {
      int a = 0, b = 0;
      node(i, a, b);
      if (sB.kind[i] == ParticleKind::Fluid && b == top - moved && a >= mid - 10 && a <= mid + 10) {
        sB.x[i] += eps * zig(a);
      }
    }
    ParticleSet sC = sB;
    const Accel B = solve(p, map, sB, dt, nullptr);
    const Accel C = solve(p, map, sC, dt, &A.p);
    for (std::size_t i = 0; i < s0.size(); ++i) {
      int a = 0, b = 0;
      node(i, a, b);
      if (s0.kind[i] != ParticleKind::Fluid || a != mid || (b != top && b != top - 1)) continue;
      const int row = top - b;
      K[0][row][moved] = (B.ax[i] - A.ax[i]) / (eps * zig(a));
      K[1][row][moved] = (C.ax[i] - A.ax[i]) / (eps * zig(a));
    }
  }
  std::printf("zig-zag stiffness of the top two rows, tank at rest, dx = %.2f mm [1/s^2], P = 0 %s, surface gradient x %g\n",
              dx * 1e3, to_string(p.ppe.free_surface_pressure), p.surface_gradient_factor);
  {  // pressure of the top two rows in the middle column, against rho0 g (depth below the top row)
    const Real rg = p.fluid.rho0 * std::abs(p.fluid.g.y);
    for (std::size_t i = 0; i < s0.size(); ++i) {
      int a = 0, b = 0;
      node(i, a, b);
      if (s0.kind[i] == ParticleKind::Fluid && a == mid && b >= top - 2) {
        std::printf("  row %d (surface %d): P = %7.2f Pa = rho0 g x %.3f dx\n", top - b, base.free_surface[i],
                    A.p[i], A.p[i] / (rg * dx));
      }
    }
  }
  for (int f = 0; f < 2; ++f) {
    const Real a = K[f][0][0], b = K[f][0][1], c = K[f][1][0], d = K[f][1][1];
    const Real tr = a + d, det = a * d - b * c, disc = tr * tr - 4 * det;
    const Real lmax = disc >= 0 ? 0.5 * (tr + std::sqrt(disc)) : 0.5 * tr;
    std::printf("%-6s k_tt %+8.1f  k_ts %+8.1f  k_st %+8.1f  k_ss %+8.1f | det %+.3e  lambda_max %+8.1f",
                f == 0 ? "full" : "frozen", a, b, c, d, det, lmax);
    if (disc >= 0 && lmax > 0) std::printf("  -> grows at %.1f /s\n", std::sqrt(lmax));
    else std::printf("\n");
  }
  return 0;
}
