/**
# §4 (backend) The PPE by algebraic multigrid: hypre's BoomerAMG

poisson_solver.hpp solves the PPE with BiCGSTAB and a Jacobi (or ILUT)
preconditioner. Their iteration count grows with the number of unknowns N
(about N^0.5 for Jacobi: the condition number of a 2D Laplacian grows like
N, and a Krylov method needs about its square root), so the cost per
unknown grows too. Multigrid removes the growth: the smoother damps the
oscillatory error on each level and the coarse levels the smooth error, so
the work per digit of residual is independent of N [hypre2.26, BoomerAMG].
Algebraic multigrid builds its levels from the matrix alone (strong
couplings, coarse points, interpolation), which is what a particle method
needs: there is no grid to coarsen.

This file wraps the Krylov solvers of hypre (BiCGSTAB, GMRES, PCG), each
preconditioned by one BoomerAMG V-cycle, behind one call on the matrix the
PPE already builds (-A in Eigen's compressed row storage, positive
diagonal, non-positive off-diagonals; a few fluid-wall entries are not
symmetric). It is compiled only when hypre is found (ISPH_HAVE_HYPRE, see
src/CMakeLists.txt).

MPI. Debian's hypre is built on OpenMPI, so MPI must be initialised before
the first hypre call. No executable of the suite should have to know: the
first solve initialises MPI (a "singleton": one process, no mpirun) if
nobody has, and registers MPI_Finalize with std::atexit. Every hypre object
lives on MPI_COMM_SELF: the matrix is this process's whole PPE.

Settings: the CPU defaults the hypre manual recommends for a 2D Laplacian
used as a preconditioner [hypre2.26, BoomerAMG]: HMIS coarsening (10),
extended+i interpolation (6) truncated to 4 entries per row, hybrid
symmetric Gauss-Seidel smoothing (6), one sweep, strong threshold 0.25,
one V-cycle per application (MaxIter 1, Tol 0).
*/
#pragma once

#include <Eigen/Sparse>
#include <memory>
#include <string_view>

#include "isph/sph/named_choice.hpp"

namespace isph {

/// The Krylov method around the BoomerAMG V-cycle.
enum class HypreKrylov { BiCGSTAB, GMRES, PCG };
inline constexpr NameTable<HypreKrylov, 3> kHypreKrylovs{{{"bicgstab", HypreKrylov::BiCGSTAB},
                                                          {"gmres", HypreKrylov::GMRES},
                                                          {"pcg", HypreKrylov::PCG}}};
[[nodiscard]] inline HypreKrylov hypre_krylov_from_name(std::string_view name) {
  return choose_by_name("hypre Krylov method", name, kHypreKrylovs);
}

class HypreAmgSolver {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

  struct Options {
    double strong_threshold = 0.25;  ///< 0.25 for 2D, 0.5 for 3D [hypre2.26, BoomerAMG]
    int gmres_restart = 30;          ///< Krylov dimension of GMRES
    /// Keep the AMG hierarchy of the previous call when the row count is
    /// unchanged (the Krylov method then iterates with the new matrix and a
    /// V-cycle of the old one). Off by default: the PPE renumbers its rows
    /// every step, so the old hierarchy is a preconditioner of another ordering.
    bool reuse_setup = false;
  };

  struct Result {
    int iterations = 0;
    double residual = 0;     ///< true |b - A x| / |b| (2-norm, computed with Eigen)
    bool converged = false;  ///< residual <= rel_tol
    double copy_seconds = 0;   ///< Eigen -> hypre matrix and vectors
    double setup_seconds = 0;  ///< AMG setup (coarsening, interpolation, Galerkin products)
    double solve_seconds = 0;  ///< Krylov iterations
  };

  HypreAmgSolver();
  explicit HypreAmgSolver(Options options);
  ~HypreAmgSolver();
  HypreAmgSolver(const HypreAmgSolver&) = delete;
  HypreAmgSolver& operator=(const HypreAmgSolver&) = delete;
  HypreAmgSolver(HypreAmgSolver&&) noexcept;
  HypreAmgSolver& operator=(HypreAmgSolver&&) noexcept;

  /// Solve A x = b to |b - A x| <= rel_tol |b| (x: in the initial guess,
  /// out the solution). Throws std::runtime_error on a hypre error; a
  /// solve that stops at max_iterations returns converged = false.
  Result solve(const Matrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x, double rel_tol,
               int max_iterations, HypreKrylov which);

  [[nodiscard]] const Options& options() const { return options_; }

 private:
  struct State;
  Options options_;
  std::unique_ptr<State> state_;
};

/// Initialise MPI once for this process if nobody has (see the file comment).
void ensure_mpi_for_hypre();

}  // namespace isph
