// Exercise program of paper/chapters/ppe.md: where the source of the PPE
// sits in a tank at rest, and the pressure it gives (paper/introduction.md,
// section 5: why the tank comes out hydrostatic although the dummies copy
// their wall's pressure).
//
//   build/paper/wall_source [--laplacian shao_lo_2003|lee_2008] [--column K]
//
// The tank of tests/test_states.hpp (0.07 m x 0.049 m of water, dx = 3.5 mm,
// 20 x 14 fluid particles) at rest: V* = g dt in the water, 0 on walls and
// dummies. One PPE of projection 1 (Eq. 25, Eq. 27 or 28), solved with the
// library's own functions. It prints, down column K (default 10), each
// particle's kind, its source b_i dx/g and its pressure P/(rho0 g dx), then
// the source summed down the column times dx, against -g.
//
// It fails (exit 1, ctest book.wall_source) unless: the source vanishes above
// the second fluid row; the summed source lies within 10 % of -g (for a
// column at least 3 spacings from the side walls); and the solved pressure
// rises with depth down the column.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "isph/boundaries/geometry.hpp"
#include "isph/projections/isph_parameters.hpp"
#include "isph/projections/projection_divergence_free.hpp"
#include "isph/projections/step_workspace.hpp"

using namespace isph;

int main(int argc, char** argv) {
  IsphParameters params;
  params.ppe.preconditioner = PpePreconditioner::Diagonal;  // the unknowns alone as rows
  params.ppe.tolerance = 1e-9;
  int column = 10;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "--laplacian") == 0 && k + 1 < argc) {
      params.ppe.laplacian = pressure_laplacian_from_name(argv[++k]);
    } else if (std::strcmp(argv[k], "--column") == 0 && k + 1 < argc) {
      column = std::stoi(argv[++k]);
    } else {
      std::fprintf(stderr, "usage: wall_source [--laplacian shao_lo_2003|lee_2008] [--column K]\n");
      return 2;
    }
  }
  const Real dx = params.dx, dt = params.time.dt_fixed, g = -params.fluid.g.y, rho0 = params.fluid.rho0;
  ParticleSet s;
  const BoundaryMap map = lay_particles(tank_geometry(0.07, 0.049, 0.06, dx), params.fluid, s);
  for (std::size_t i = 0; i < s.size(); ++i) {  // at rest: V* = g dt in the water
    if (s.kind[i] == ParticleKind::Fluid) s.vy[i] = -g * dt;
  }
  StepWorkspace ws(params, s, map);
  ws.search_and_density();
  ws.flag_free_surface();
  DivergenceFreeProjection::build_source(ws, dt);  // Eq. (25), with V = 0 on walls and dummies
  const std::vector<Real> b = ws.source();
  (void)ws.solve_pressure();

  const char* kind_name[] = {"fluid", "wall", "dummy"};
  std::printf("column x = %.4f m, %s; b dx/g and P/(rho0 g dx), from the top down\n", column * dx,
              to_string(params.ppe.laplacian));
  std::printf("  row  kind   surface   b dx/g    P/(rho0 g dx)\n");
  bool ok = true;
  Real summed = 0, previous_p = -1;
  for (int row = 40; row >= -3; --row) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (std::abs(s.x[i] - column * dx) > 1e-9 || std::abs(s.y[i] - row * dx) > 1e-9) continue;
      std::printf("  %3d  %-5s  %5s   %+8.4f   %8.3f\n", row, kind_name[static_cast<int>(s.kind[i])],
                  s.free_surface[i] ? "yes" : "no", b[i] * dx / g, s.p[i] / (rho0 * g * dx));
      if (s.kind[i] != ParticleKind::Dummy) summed += b[i] * dx;
      if (row > 2 && std::abs(b[i]) > 1e-9 * g / dx) ok = false;  // a source above the wall layer
      if (s.kind[i] == ParticleKind::Fluid && row > 0) {
        if (s.p[i] < previous_p) ok = false;  // pressure must rise with depth
        previous_p = s.p[i];
      }
    }
  }
  std::printf("source summed down the column x dx: %.3f m/s^2 (= %.3f x -g)\n", summed, -summed / g);
  if (column >= 3 && column <= 18) {
    if (std::abs(-summed / g - 1.0) > 0.1) ok = false;
  } else {  // within 2h of a side wall (columns 0 and 21 are its wall particles)
    std::printf("(a column within 2h of a side wall: the corner changes the sum, so no bound on it)\n");
  }
  std::printf("%s\n", ok ? "PASS" : "FAIL: see the bounds at the top of paper/chapters/wall_source.cpp");
  return ok ? 0 : 1;
}
