// Tests of src/isph/pressure/ppe_solver_hypre.hpp: the BoomerAMG-preconditioned
// Krylov solvers on model matrices of the PPE's kind (M-matrices: positive
// diagonal, non-positive off-diagonals). Built only with ISPH_WITH_HYPRE.
#include "isph/pressure/ppe_solver_hypre.hpp"

#include <gtest/gtest.h>

#include <Eigen/SparseLU>
#include <cmath>
#include <vector>

namespace isph {
namespace {

using Matrix = HypreAmgSolver::Matrix;

// The 5-point Laplacian -lap u on the interior of an (m+2) x (m+2) grid,
// u = 0 on the boundary (Dirichlet, eliminated): 4 on the diagonal, -1 to
// each interior neighbour. With `drift` c > 0 the west coupling becomes
// -(1 + c) and the diagonal 4 + c: first-order upwind convection, a
// non-symmetric M-matrix (like the PPE's fluid-wall rows, much more so).
Matrix grid_matrix(int m, double drift = 0.0) {
  std::vector<Eigen::Triplet<double, int>> t;
  auto id = [m](int i, int j) { return i * m + j; };
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      t.emplace_back(id(i, j), id(i, j), 4.0 + drift);
      if (j > 0) t.emplace_back(id(i, j), id(i, j - 1), -1.0 - drift);
      if (j + 1 < m) t.emplace_back(id(i, j), id(i, j + 1), -1.0);
      if (i > 0) t.emplace_back(id(i, j), id(i - 1, j), -1.0);
      if (i + 1 < m) t.emplace_back(id(i, j), id(i + 1, j), -1.0);
    }
  }
  Matrix A(m * m, m * m);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

// A smooth right-hand side plus a little of every mode (a pure sine would
// be one eigenvector, which any Krylov method solves in a few steps).
Eigen::VectorXd rhs(int n) {
  Eigen::VectorXd b(n);
  for (int k = 0; k < n; ++k) b[k] = 1.0 + std::sin(0.37 * k) + 0.1 * std::cos(1.3 * k * k);
  return b;
}

Eigen::VectorXd direct_solution(const Matrix& A, const Eigen::VectorXd& b) {
  Eigen::SparseMatrix<double> Ac = A;  // SparseLU wants column-major storage
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(Ac);
  return lu.solve(b);
}

// Property [hypre2.26, BoomerAMG]: one V-cycle per Krylov step reduces the
// residual by a fixed factor independent of the grid, 0.1 or better for a
// Poisson matrix, so 1e-8 takes a handful of steps (measured at 100 x 100:
// BiCGSTAB 3 (two V-cycles each), GMRES 5, PCG 5); the bound 30 leaves
// room for another hypre version's defaults and fails if the preconditioner
// were lost (Eigen's BiCGSTAB + Jacobi needs 209 here).
TEST(HypreAmg, PoissonConvergesInFewIterations) {
  const Matrix A = grid_matrix(100);
  const Eigen::VectorXd b = rhs(static_cast<int>(A.rows()));
  HypreAmgSolver solver;
  for (HypreKrylov k : {HypreKrylov::BiCGSTAB, HypreKrylov::GMRES, HypreKrylov::PCG}) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
    const auto r = solver.solve(A, b, x, 1e-8, 200, k);
    EXPECT_TRUE(r.converged) << name_of(k, kHypreKrylovs);
    EXPECT_LE(r.residual, 1e-8) << name_of(k, kHypreKrylovs);
    EXPECT_LT(r.iterations, 30) << name_of(k, kHypreKrylovs);
  }
}

// Property: the solution is the solution. Error <= cond(A) * residual; the
// 100 x 100 Laplacian has cond ~ 4 (m+1)^2 / pi^2 = 4.1e3, so solving to
// 1e-10 guarantees agreement with SparseLU to 4.1e-7 < 1e-6 relative.
TEST(HypreAmg, PoissonSolutionAgreesWithSparseLU) {
  const Matrix A = grid_matrix(100);
  const Eigen::VectorXd b = rhs(static_cast<int>(A.rows()));
  const Eigen::VectorXd exact = direct_solution(A, b);
  HypreAmgSolver solver;
  for (HypreKrylov k : {HypreKrylov::BiCGSTAB, HypreKrylov::GMRES}) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
    const auto r = solver.solve(A, b, x, 1e-10, 200, k);
    ASSERT_TRUE(r.converged) << name_of(k, kHypreKrylovs);
    EXPECT_LE((x - exact).norm() / exact.norm(), 1e-6) << name_of(k, kHypreKrylovs);
  }
}

// Property (mesh independence): multigrid's convergence factor is bounded
// independently of the grid size (smoothing removes the oscillatory error
// on every level, the coarse levels the smooth error), so 4x the unknowns
// (100^2 -> 200^2) may cost at most 1.5x the iterations (measured:
// BiCGSTAB 3 -> 3, GMRES 5 -> 6); Jacobi-BiCGSTAB's count would double (it
// grows like sqrt(cond) ~ m).
TEST(HypreAmg, IterationsAreMeshIndependent) {
  HypreAmgSolver solver;
  for (HypreKrylov k : {HypreKrylov::BiCGSTAB, HypreKrylov::GMRES}) {
    int its[2] = {0, 0};
    for (int level = 0; level < 2; ++level) {
      const Matrix A = grid_matrix(level == 0 ? 100 : 200);
      const Eigen::VectorXd b = rhs(static_cast<int>(A.rows()));
      Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
      const auto r = solver.solve(A, b, x, 1e-8, 200, k);
      ASSERT_TRUE(r.converged);
      its[level] = r.iterations;
    }
    EXPECT_LE(its[1], 1.5 * its[0]) << name_of(k, kHypreKrylovs) << ": " << its[0] << " -> " << its[1];
  }
}

// Property: a non-symmetric M-matrix (upwind drift c = 0.5, so the west
// and east couplings differ by 50%, far more than the PPE's fluid-wall
// rows) converges with the non-symmetric methods and agrees with SparseLU.
// (measured: BiCGSTAB 5, GMRES 8 iterations). Agreement bound as above:
// the 2-norm condition number of this 1600-unknown matrix is 342
// (measured by a dense SVD), so tol 1e-10 guarantees 3.4e-8 < 1e-6.
TEST(HypreAmg, NonSymmetricMMatrixConverges) {
  const Matrix A = grid_matrix(40, 0.5);
  const Eigen::VectorXd b = rhs(static_cast<int>(A.rows()));
  const Eigen::VectorXd exact = direct_solution(A, b);
  HypreAmgSolver solver;
  for (HypreKrylov k : {HypreKrylov::BiCGSTAB, HypreKrylov::GMRES}) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
    const auto r = solver.solve(A, b, x, 1e-10, 200, k);
    ASSERT_TRUE(r.converged) << name_of(k, kHypreKrylovs);
    EXPECT_LT(r.iterations, 30) << name_of(k, kHypreKrylovs);
    EXPECT_LE((x - exact).norm() / exact.norm(), 1e-6) << name_of(k, kHypreKrylovs);
  }
}

// Property (object lifetime): one solver serves changing sizes and
// methods, as the PPE's row count changes from step to step; a warm start
// at the solution converges at once (the PPE warm-starts from the last
// pressure; measured 0 iterations: hypre checks the initial residual), and
// b = 0 gives x = 0 without a solve.
TEST(HypreAmg, OneSolverServesChangingSizesAndWarmStarts) {
  HypreAmgSolver solver;
  for (int m : {30, 60, 30}) {
    const Matrix A = grid_matrix(m);
    const Eigen::VectorXd b = rhs(m * m);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(m * m);
    const auto r = solver.solve(A, b, x, 1e-9, 200, m == 60 ? HypreKrylov::GMRES : HypreKrylov::BiCGSTAB);
    ASSERT_TRUE(r.converged) << m;
    const auto again = solver.solve(A, b, x, 1e-6, 200, HypreKrylov::BiCGSTAB);
    EXPECT_TRUE(again.converged) << m;
    EXPECT_EQ(again.iterations, 0) << m;
  }
  const Matrix A = grid_matrix(10);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(100);
  const auto r = solver.solve(A, Eigen::VectorXd::Zero(100), x, 1e-9, 10, HypreKrylov::PCG);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(x.norm(), 0.0);
}

// Property: an iteration limit too small is reported, not thrown.
TEST(HypreAmg, IterationLimitIsReportedNotThrown) {
  const Matrix A = grid_matrix(50);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
  const auto r = HypreAmgSolver{}.solve(A, rhs(2500), x, 1e-12, 1, HypreKrylov::BiCGSTAB);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.residual, 1e-12);
}

}  // namespace
}  // namespace isph
