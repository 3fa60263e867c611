/**
# Verification: convergence of the SPH operators of §3.1

**Paper artefact:** none directly; this chapter checks the building blocks that
every figure of the paper rests on (Eqs. 3, 4/5, 6 and the pressure gradient).
**Command:** `ctest -L verification -R operator_convergence` or
`build/verification/operator_convergence [--csv FILE]`.
**Runtime:** about a second.

## What is measured

On a square lattice of spacing dx we sample smooth fields of wavelength
lambda = 0.1 m (k = 2 pi / lambda),

    f = (sin kx cos ky, cos kx sin ky),    div f = 2k cos kx cos ky,
    V = (sin kx sin ky, cos kx cos ky),    lap V = -2k^2 V,
    P = sin kx sin ky,                     grad P = k (cos kx sin ky, sin kx cos ky),
                                           lap P = -2k^2 P (Eq. 27; Eq. 28 is identical
                                           where all densities are equal),

apply each operator, and take the largest error over the particles whose
whole support lies inside the block, relative to the largest exact value.

An SPH operator has two errors:
1. the *smoothing* error of replacing f by its kernel average, O(h^2) for a
   symmetric kernel;
2. the *lattice* (quadrature) error of replacing the kernel integral by a sum
   over particles, which depends only on h/dx. At h = 1.2 dx it is about
   0.9 % for the divergence and the gradient (tests/sph/sph_operators_test.cpp
   computes the lattice moment M = 0.991) and does not shrink when dx halves.

So we refine in two ways:
- **A, h = 1.2 dx** (the paper's choice): the error first falls like h^2,
  then levels off at the lattice floor. The observed order tends to 0.
- **B, h = 1.2 dx0 (dx/dx0)^(1/2)**: h shrinks, but h/dx grows, so both
  errors fall. This is the classical condition for SPH convergence
  (h -> 0 and the number of neighbours -> infinity).

## Declared bounds (the test fails outside them)
- A: the error falls by a factor > 2 over the first halving (smoothing
  dominated), and the finest error lies within a factor 3 of the lattice
  floor |M - 1| = 0.009 for div and grad (the floor, not zero, is the truth
  at fixed h/dx; the factor 3 covers the smoothing remainder and the
  different moment that enters the Laplacian).
- B: the error of each operator falls at every halving, and the observed
  order over the last halving is at least 0.5 (smoothing error O(h^2) =
  O(dx) in this schedule, so order 1 is expected asymptotically).
*/
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "cli/openmp_wait.hpp"
#include "isph/sph/kernel.hpp"
#include "isph/sph/lattice.hpp"
#include "isph/sph/neighbour_search.hpp"
#include "isph/pressure/pressure_laplacian.hpp"
#include "isph/sph/sph_operators.hpp"

using namespace isph;

namespace {

constexpr Real kLambda = 0.1;
constexpr Real kRho0 = 1000.0;

struct Errors {
  Real dx, h;
  std::size_t particles;
  Real div3, div4, visc6, gradp, lap27;
};

/// Relative max error of one operator at one resolution.
Errors measure(Real dx, Real h) {
  const Real k = 2.0 * std::numbers::pi / kLambda;
  const Real side = 2.0 * kLambda;
  const auto n = static_cast<std::size_t>(std::lround(side / dx));
  ParticleSet s;
  add_lattice_block(s, 0.0, 0.0, n, n, dx, kRho0, ParticleKind::Fluid);
  const CubicSplineKernel2D kernel(h);
  CellLinkedList cells(kernel.support_radius());
  cells.build(s.x, s.y);
  NeighbourList nl;
  cells.find_neighbours(s.x, s.y, nl);
  std::vector<Real> rho(s.size());
  density_summation(s, nl, kernel, rho);
  s.rho = rho;

  const std::size_t N = s.size();
  std::vector<Real> fx(N), fy(N), vx(N), vy(N), p(N);
  for (std::size_t i = 0; i < N; ++i) {
    const Real x = s.x[i], y = s.y[i];
    fx[i] = std::sin(k * x) * std::cos(k * y);
    fy[i] = std::cos(k * x) * std::sin(k * y);
    vx[i] = std::sin(k * x) * std::sin(k * y);
    vy[i] = std::cos(k * x) * std::cos(k * y);
    p[i] = std::sin(k * x) * std::sin(k * y);
  }
  std::vector<Real> d3(N), d4(N), ax(N), ay(N), gx(N), gy(N);
  divergence_difference(s, nl, kernel, fx, fy, d3);                // Eq. (3)
  divergence_symmetric(s, nl, kernel, fx, fy, d4);                 // Eqs. (4)/(5)
  const Real mu = kRho0;  // mu/rho ~ 1, so Eq. (6) returns ~ lap V
  viscous_acceleration(s, nl, kernel, mu, default_eta(kernel), vx, vy, ax, ay);  // Eq. (6)
  pressure_gradient_over_rho(s, nl, kernel, p, gx, gy);
  std::vector<Real> l27(N);
  apply_pressure_laplacian(PressureLaplacian::ShaoLo2003, s, nl, kernel, default_eta(kernel), p, l27);  // Eq. (27)

  // Evaluate where the support of i and of its neighbours is inside the block.
  const Real margin = 2.0 * kernel.support_radius();
  Real e3 = 0, e4 = 0, e6 = 0, eg = 0, el = 0;
  for (std::size_t i = 0; i < N; ++i) {
    const Real x = s.x[i], y = s.y[i];
    if (x < margin || x > side - margin || y < margin || y > side - margin) continue;
    const Real div_exact = 2.0 * k * std::cos(k * x) * std::cos(k * y);
    e3 = std::max(e3, std::abs(d3[i] - div_exact) / (2.0 * k));
    e4 = std::max(e4, std::abs(d4[i] - div_exact) / (2.0 * k));
    const Real nu_i = mu / s.rho[i];  // (mu/rho_i) lap V, lap V = -2k^2 V
    const Real lx = -2.0 * k * k * nu_i * vx[i], ly = -2.0 * k * k * nu_i * vy[i];
    e6 = std::max(e6, std::hypot(ax[i] - lx, ay[i] - ly) / (2.0 * k * k * nu_i));
    const Real gxe = k * std::cos(k * x) * std::sin(k * y) / s.rho[i];
    const Real gye = k * std::sin(k * x) * std::cos(k * y) / s.rho[i];
    eg = std::max(eg, std::hypot(gx[i] - gxe, gy[i] - gye) / (k / s.rho[i]));
    // Eq. (27) gives (1/rho) lap P = -2 k^2 P / rho (equal densities in the deep interior)
    el = std::max(el, std::abs(l27[i] + 2.0 * k * k * p[i] / s.rho[i]) / (2.0 * k * k / s.rho[i]));
  }
  return {dx, h, N, e3, e4, e6, eg, el};
}

Real order(Real coarse, Real fine) { return std::log2(coarse / fine); }

}  // namespace

int main(int argc, char** argv) {
  isph::cli::use_short_openmp_spin(argv);  // threads that do not wait on a busy core
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress shows line by line under ctest
  std::string csv_path;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--csv") == 0 && a + 1 < argc) {
      csv_path = argv[++a];
    } else {
      std::fprintf(stderr, "usage: %s [--csv FILE]\n", argv[0]);
      return 2;
    }
  }

  /** ## The two refinement schedules */
  const Real dx0 = kLambda / 8;
  std::vector<Errors> fixed_ratio, growing_ratio;
  for (int level = 0; level < 4; ++level) {
    const Real dx = dx0 / std::pow(2.0, level);
    fixed_ratio.push_back(measure(dx, 1.2 * dx));                                // A
    growing_ratio.push_back(measure(dx, 1.2 * dx0 * std::sqrt(dx / dx0)));       // B
  }

  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    csv << "schedule,dx_over_lambda,h_over_dx,particles,err_div_eq3,err_div_eq4,"
           "err_visc_eq6,err_gradp,err_lap_eq27\n";
  }
  int failures = 0;
  auto check = [&failures](bool ok, const char* what) {
    if (!ok) {
      std::printf("FAIL: %s\n", what);
      ++failures;
    }
  };
  for (const auto* schedule : {&fixed_ratio, &growing_ratio}) {
    const char* name = schedule == &fixed_ratio ? "A" : "B";
    std::printf("\nSchedule %s (%s)\n", name,
                schedule == &fixed_ratio ? "h = 1.2 dx" : "h = 1.2 dx0 sqrt(dx/dx0)");
    std::printf("%9s %6s %7s | %10s %5s | %10s %5s | %10s %5s | %10s %5s | %10s %5s\n", "dx/lambda",
                "h/dx", "N", "div Eq.3", "ord", "div Eq.4", "ord", "visc Eq.6", "ord",
                "grad P", "ord", "lap Eq.27", "ord");
    for (std::size_t l = 0; l < schedule->size(); ++l) {
      const Errors& e = (*schedule)[l];
      auto ord = [&](Real Errors::*field) {
        return l == 0 ? NAN : order((*schedule)[l - 1].*field, e.*field);
      };
      std::printf("%9.5f %6.3f %7zu | %10.3e %5.2f | %10.3e %5.2f | %10.3e %5.2f | %10.3e %5.2f | %10.3e %5.2f\n",
                  e.dx / kLambda, e.h / e.dx, e.particles, e.div3, ord(&Errors::div3), e.div4,
                  ord(&Errors::div4), e.visc6, ord(&Errors::visc6), e.gradp, ord(&Errors::gradp),
                  e.lap27, ord(&Errors::lap27));
      if (csv.is_open()) {
        csv << name << ',' << e.dx / kLambda << ',' << e.h / e.dx << ',' << e.particles << ','
            << e.div3 << ',' << e.div4 << ',' << e.visc6 << ',' << e.gradp << ',' << e.lap27 << '\n';
      }
    }
  }

  /** ## Checks against the declared bounds */
  const Real lattice_floor = 0.009;  // |M - 1| at h = 1.2 dx, tests/sph/sph_operators_test.cpp
  const auto& A = fixed_ratio;
  for (Real Errors::*f : {&Errors::div3, &Errors::div4, &Errors::visc6, &Errors::gradp, &Errors::lap27}) {
    check(A[0].*f / (A[1].*f) > 2.0, "A: error falls by more than 2 over the first halving");
  }
  for (Real Errors::*f : {&Errors::div3, &Errors::div4, &Errors::gradp}) {
    const Real finest = A.back().*f;
    check(finest > lattice_floor / 3 && finest < 3 * lattice_floor,
          "A: finest error within a factor 3 of the lattice floor 0.009");
  }
  const auto& B = growing_ratio;
  for (Real Errors::*f : {&Errors::div3, &Errors::div4, &Errors::visc6, &Errors::gradp, &Errors::lap27}) {
    for (std::size_t l = 1; l < B.size(); ++l) check(B[l].*f < B[l - 1].*f, "B: error falls");
    check(order(B[B.size() - 2].*f, B.back().*f) >= 0.5, "B: last observed order >= 0.5");
  }
  std::printf("\n%s: %d check(s) failed\n", failures == 0 ? "PASS" : "FAIL", failures);
  return failures == 0 ? 0 : 1;
}
