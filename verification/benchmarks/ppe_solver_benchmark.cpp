// Benchmark of the PPE solvers (§4): BiCGSTAB + Jacobi (Eigen's, and the
// suite's of ppe_krylov.hpp), BiCGSTAB + the suite's smoothed-aggregation
// multigrid (ppe_multigrid.hpp), and, when built with ISPH_WITH_HYPRE,
// hypre's BoomerAMG-preconditioned BiCGSTAB, GMRES and PCG
// (ppe_solver_hypre.hpp), at 2e3 ... 1e6 unknowns.
//
// The matrix is PPE-like: particles on a square lattice (spacing dx), each
// coupled to the 20 lattice neighbours within 2.4 dx (the support 2h of
// the cubic spline with h = 1.2 dx) with weight a_ij = |dW/dr| / r
// (the r_ij . grad W / r^2 of Eqs. 27-28, one density), stored as -A:
// diagonal sum_j a_ij, off-diagonals -a_ij. Neighbours beyond the side and
// bottom walls are dropped (Neumann); beyond the top row they are the free
// surface, P = 0, so they add to the diagonal only (Dirichlet: the matrix is
// non-singular). The rows of the bottom two lattice rows (the "wall") are
// scaled by 1.3, so their couplings with the fluid are not symmetric, as the
// PPE's fluid-wall pairs are not.
//
// Reported per solver: iterations, setup and solve seconds (min of
// --repeat runs), the true relative residual, and the time per unknown.
// Run with one thread (hypre is built without OpenMP; Eigen's BiCGSTAB
// would use OpenMP for its products otherwise):
//   OMP_NUM_THREADS=1 build/verification/ppe_solver_benchmark [--tol 1e-6] [--min-n 0] [--max-n 1e6] [--repeat 3]
// --tank: instead, the real PPE of the suite (poisson_solver.cpp, Eq. 27)
// of the first projection of a still tank 0.15 m x 0.15 m (V* = g dt), at
// the paper's dx = 3.5 mm (2.3e3 particles) and finer (1e4, 1e5).
// --reuse: instead, measure whether the AMG setup of one matrix still
// preconditions the next (same size, weights perturbed), with the rows in
// the same order and renumbered.
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "cli/openmp_wait.hpp"
#include "isph/boundaries/geometry.hpp"
#include "isph/pressure/ppe_krylov.hpp"
#include "isph/pressure/ppe_multigrid.hpp"
#ifdef ISPH_HAVE_HYPRE
#include "isph/pressure/ppe_solver_hypre.hpp"
#endif
#include "isph/projections/projection_divergence_free.hpp"
#include "isph/projections/step_workspace.hpp"

namespace {

using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

// |dW/dr| of the 2D cubic spline at q = r/h (without its normalisation:
// a common factor of every weight changes neither the iterations nor the
// conditioning).
double spline_slope(double q) {
  if (q < 1.0) return 3.0 * q - 2.25 * q * q;
  if (q < 2.0) return 0.75 * (2.0 - q) * (2.0 - q);
  return 0.0;
}

// The PPE-like matrix on a side x side lattice described at the top. With
// jitter > 0 each pair's weight is multiplied by (1 + jitter u), u uniform
// in [-1, 1] and equal for (i, j) and (j, i) (a perturbed particle
// arrangement); `perm` renumbers the rows and columns (row perm[k] holds
// particle k), as a particle code's reordering does.
Matrix ppe_like_matrix(int side, double jitter, unsigned seed, const std::vector<int>* perm) {
  const double h = 1.2;  // in units of dx
  std::vector<Eigen::Triplet<double, int>> t;
  t.reserve(static_cast<std::size_t>(side) * static_cast<std::size_t>(side) * 21);
  auto at = [&](int i, int j) {
    const int k = j * side + i;
    return perm ? (*perm)[static_cast<std::size_t>(k)] : k;
  };
  auto pair_noise = [&](int a, int b) {  // symmetric in (a, b), reproducible
    if (jitter == 0.0) return 1.0;
    const unsigned lo = static_cast<unsigned>(std::min(a, b)), hi = static_cast<unsigned>(std::max(a, b));
    std::mt19937 g(seed ^ (lo * 2654435761u) ^ (hi * 40503u + 17u));
    return 1.0 + jitter * std::uniform_real_distribution<double>(-1.0, 1.0)(g);
  };
  for (int j = 0; j < side; ++j) {
    for (int i = 0; i < side; ++i) {
      const int row = at(i, j);
      const double scale = j < 2 ? 1.3 : 1.0;
      double diag = 0.0;
      for (int dj = -2; dj <= 2; ++dj) {
        for (int di = -2; di <= 2; ++di) {
          if (di == 0 && dj == 0) continue;
          const double r = std::sqrt(static_cast<double>(di * di + dj * dj));
          if (r >= 2.0 * h) continue;
          const int ni = i + di, nj = j + dj;
          if (ni < 0 || ni >= side || nj < 0) continue;  // beyond a wall: Neumann
          const double a = spline_slope(r / h) / r;
          if (nj >= side) {  // beyond the top row: the free surface, P = 0
            diag += a;
            continue;
          }
          const double w = a * pair_noise(j * side + i, nj * side + ni);
          diag += w;
          t.emplace_back(row, at(ni, nj), -scale * w);
        }
      }
      t.emplace_back(row, row, scale * diag);
    }
  }
  const int n = side * side;
  Matrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

Eigen::VectorXd source(int n) {  // a smooth field plus a little of every mode
  Eigen::VectorXd b(n);
  for (int k = 0; k < n; ++k) b[k] = 1.0 + std::sin(0.001 * k) + 0.1 * std::cos(1.3 * k);
  return b;
}

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Timing {
  int iterations = 0;
  double copy = 0, setup = std::numeric_limits<double>::infinity(), solve = setup, residual = 0;
  bool converged = false;
};

Timing eigen_jacobi(const Matrix& A, const Eigen::VectorXd& b, double tol, int repeat) {
  Timing best;
  for (int k = 0; k < repeat; ++k) {
    Eigen::BiCGSTAB<Matrix, Eigen::DiagonalPreconditioner<double>> s;
    s.setTolerance(tol);
    s.setMaxIterations(20000);
    double t0 = now();
    s.compute(A);
    const double setup = now() - t0;
    t0 = now();
    Eigen::VectorXd x = s.solveWithGuess(b, Eigen::VectorXd::Zero(A.rows()));
    const double solve = now() - t0;
    best.setup = std::min(best.setup, setup);
    best.solve = std::min(best.solve, solve);
    best.iterations = static_cast<int>(s.iterations());
    best.residual = (b - A * x).norm() / b.norm();
    best.converged = s.info() == Eigen::Success;
  }
  return best;
}

// The suite's BiCGSTAB (ppe_krylov.hpp) with one of its preconditioners:
// isph::JacobiPreconditioner or isph::SmoothedAggregationAmg (ppe_multigrid.hpp).
template <class Preconditioner>
Timing own_solve(const Matrix& A, const Eigen::VectorXd& b, double tol, int repeat, int max_iterations) {
  Timing best;
  for (int k = 0; k < repeat; ++k) {
    Preconditioner pre;
    double t0 = now();
    pre.setup(A);
    const double setup = now() - t0;
    t0 = now();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
    const isph::KrylovReport r = isph::bicgstab(A, b, x, pre, tol, max_iterations);
    const double solve = now() - t0;
    best.setup = std::min(best.setup, setup);
    best.solve = std::min(best.solve, solve);
    best.iterations = r.iterations;
    best.residual = (b - A * x).norm() / b.norm();
    best.converged = r.converged;
    if constexpr (std::is_same_v<Preconditioner, isph::SmoothedAggregationAmg>) {
      if (k == 0) {
        const auto& st = pre.setup_times();
        std::printf("  (sa-amg: %d levels, operator complexity %.2f; set-up: aggregation %.4f, prolongation %.4f, "
                    "Galerkin %.4f, coarse LU %.4f s)\n", pre.levels(), pre.operator_complexity(), st.aggregation,
                    st.prolongation, st.galerkin, st.coarse);
      }
    }
  }
  return best;
}
Timing own_amg(const Matrix& A, const Eigen::VectorXd& b, double tol, int repeat) {
  return own_solve<isph::SmoothedAggregationAmg>(A, b, tol, repeat, 2000);
}
Timing own_jacobi(const Matrix& A, const Eigen::VectorXd& b, double tol, int repeat) {
  return own_solve<isph::JacobiPreconditioner>(A, b, tol, repeat, 20000);
}

void print(const char* name, int n, const Timing& t) {
  const double total = t.copy + t.setup + t.solve;
  std::printf("%-16s %8d %6d %8.4f %8.4f %8.4f %8.4f %10.3g %9.2e %s\n", name, n, t.iterations, t.copy, t.setup,
              t.solve, total, 1e6 * total / n, t.residual, t.converged ? "" : "NOT CONVERGED");
  std::fflush(stdout);
}

#ifdef ISPH_HAVE_HYPRE
using isph::HypreAmgSolver;
using isph::HypreKrylov;

Timing hypre(const Matrix& A, const Eigen::VectorXd& b, double tol, int repeat, HypreKrylov k) {
  Timing best;
  HypreAmgSolver s;
  for (int r = 0; r < repeat; ++r) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
    const auto res = s.solve(A, b, x, tol, 2000, k);
    best.copy = r == 0 ? res.copy_seconds : std::min(best.copy, res.copy_seconds);
    best.setup = std::min(best.setup, res.setup_seconds);
    best.solve = std::min(best.solve, res.solve_seconds);
    best.iterations = res.iterations;
    best.residual = res.residual;
    best.converged = res.converged;
  }
  return best;
}

void print_hypre(int n, const Matrix& A, const Eigen::VectorXd& b, double tol, int repeat) {
  print("amg-bicgstab", n, hypre(A, b, tol, repeat, HypreKrylov::BiCGSTAB));
  print("amg-gmres", n, hypre(A, b, tol, repeat, HypreKrylov::GMRES));
  print("amg-pcg", n, hypre(A, b, tol, repeat, HypreKrylov::PCG));
}

// Does the AMG setup of matrix 1 precondition matrix 2 (same size, pair
// weights perturbed by 10%)? Fresh setup vs reused, rows in the same
// order, and rows renumbered at random between the two.
void reuse_experiment(int side, double tol) {
  const int n = side * side;
  std::vector<int> perm(static_cast<std::size_t>(n));
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(7));
  const Matrix A1 = ppe_like_matrix(side, 0.1, 1, nullptr);
  const Matrix A2 = ppe_like_matrix(side, 0.1, 2, nullptr);
  const Matrix A2p = ppe_like_matrix(side, 0.1, 2, &perm);
  const Eigen::VectorXd b = source(n);
  std::printf("reuse experiment, n = %d, tol %g (BiCGSTAB)\n", n, tol);
  for (bool reuse : {false, true}) {
    for (const Matrix* A2x : {&A2, &A2p}) {
      HypreAmgSolver::Options o;
      o.reuse_setup = reuse;
      HypreAmgSolver s(o);
      Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
      (void)s.solve(A1, b, x, tol, 2000, HypreKrylov::BiCGSTAB);
      x.setZero();
      const auto r = s.solve(*A2x, b, x, tol, 2000, HypreKrylov::BiCGSTAB);
      std::printf("  %-8s %-12s iterations %4d setup %.4f s solve %.4f s residual %.2e%s\n",
                  reuse ? "reused" : "fresh", A2x == &A2 ? "same order" : "renumbered", r.iterations,
                  r.setup_seconds, r.solve_seconds, r.residual, r.converged ? "" : " NOT CONVERGED");
    }
  }
}

#else
void print_hypre(int, const Matrix&, const Eigen::VectorXd&, double, int) {}
#endif

// The suite's own PPE: a tank at rest, V* = g dt, projection 1's source;
// the matrix and right-hand side exactly as PressurePoissonSolver::solve
// sees them (-A P = -b).
void tank_benchmark(double tol, int repeat) {
  using namespace isph;
  std::printf("real PPE of the still tank (projection 1, first step), tol %g, min of %d runs\n", tol, repeat);
  std::printf("%-16s %8s %6s %8s %8s %8s %8s %10s %9s\n", "solver", "n", "iters", "copy", "setup", "solve",
              "total", "us/unknown", "residual");
  for (const double dx : {0.0035, 0.15 / 95.0, 0.15 / 310.0}) {
    IsphParameters p;
    p.dx = dx;
    p.time.dt_fixed = 1e-3 * dx / 0.0035;
    const LatticeGeometry g = tank_geometry(0.15, 0.15, 0.2, dx);
    ParticleSet s;
    const BoundaryMap map = lay_particles(g, p.fluid, s);
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.kind[i] == ParticleKind::Fluid) s.vy[i] = p.fluid.g.y * p.time.dt_fixed;
    }
    StepWorkspace ws(p, s, map);
    ws.search_and_density();
    ws.flag_free_surface();
    DivergenceFreeProjection::build_source(ws, p.time.dt_fixed);
    (void)ws.solve_pressure();  // assembles the matrix
    const Matrix& A = ws.ppe().matrix();
    const auto n = static_cast<int>(A.rows());
    Eigen::VectorXd b(n);
    for (int r = 0; r < n; ++r) b[r] = -ws.source()[ws.ppe().particle_of()[static_cast<std::size_t>(r)]];
    std::printf("dx %.3f mm: %zu particles, %d unknowns, %.1f non-zeros per row\n", dx * 1e3, s.size(), n,
                static_cast<double>(A.nonZeros()) / n);
    print("eigen-jacobi", n, eigen_jacobi(A, b, tol, repeat));
    print("jacobi-bicgstab", n, own_jacobi(A, b, tol, repeat));
    print("sa-amg-bicgstab", n, own_amg(A, b, tol, repeat));
    print_hypre(n, A, b, tol, repeat);
  }
}

}  // namespace

int main(int argc, char** argv) {
  isph::cli::use_short_openmp_spin(argv);  // threads that do not wait on a busy core
  double tol = 1e-6, min_n = 0, max_n = 1e6;
  int repeat = 3;
  bool reuse = false, tank = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--tol" && i + 1 < argc) tol = std::atof(argv[++i]);
    else if (a == "--max-n" && i + 1 < argc) max_n = std::atof(argv[++i]);
    else if (a == "--min-n" && i + 1 < argc) min_n = std::atof(argv[++i]);
    else if (a == "--repeat" && i + 1 < argc) repeat = std::atoi(argv[++i]);
    else if (a == "--reuse") reuse = true;
    else if (a == "--tank") tank = true;
    else {
      std::fprintf(stderr, "usage: %s [--tol T] [--min-n N] [--max-n N] [--repeat R] [--reuse | --tank]\n", argv[0]);
      return 2;
    }
  }
  if (tank) {
    tank_benchmark(tol, repeat);
    return 0;
  }
  if (reuse) {
#ifdef ISPH_HAVE_HYPRE
    reuse_experiment(100, tol);
    reuse_experiment(316, tol);
    return 0;
#else
    std::fprintf(stderr, "--reuse needs the hypre backend (-DISPH_WITH_HYPRE=ON)\n");
    return 2;
#endif
  }
  std::printf("tol %g, min of %d runs (1 run at 1e6); times in s (copy: Eigen -> hypre), per unknown in us\n",
              tol, repeat);
  std::printf("%-16s %8s %6s %8s %8s %8s %8s %10s %9s\n", "solver", "n", "iters", "copy", "setup", "solve",
              "total", "us/unknown", "residual");
  for (int side : {45, 100, 316, 1000}) {
    const int n = side * side;
    if (n > max_n) break;
    if (n < min_n) continue;
    const int rep = n >= 1000000 ? 1 : repeat;
    const Matrix A = ppe_like_matrix(side, 0.0, 0, nullptr);
    const Eigen::VectorXd b = source(n);
    print("eigen-jacobi", n, eigen_jacobi(A, b, tol, rep));
    print("jacobi-bicgstab", n, own_jacobi(A, b, tol, rep));
    print("sa-amg-bicgstab", n, own_amg(A, b, tol, rep));
    print_hypre(n, A, b, tol, rep);
  }
  return 0;
}
