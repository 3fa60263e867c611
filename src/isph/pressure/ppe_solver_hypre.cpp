// hypre BoomerAMG backend of the PPE: see ppe_solver_hypre.hpp.
#include "isph/pressure/ppe_solver_hypre.hpp"

#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace isph {
namespace {

// Set by the exit handler: from then on hypre and MPI are gone, and a
// solver destroyed later (a static one) must not call into them.
bool g_hypre_finalized = false;
bool g_we_initialised_mpi = false;

// The exit handler of ensure_mpi_for_hypre: finalise hypre, then MPI if we
// started it (a program that called MPI_Init itself finalises it itself).
void finalize_hypre_and_mpi() {
  g_hypre_finalized = true;
  HYPRE_Finalize();
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (g_we_initialised_mpi && !finalized) MPI_Finalize();
}

// OpenMPI defaults for a singleton (a process not started by mpirun), set
// only where the user has not set them (setenv with overwrite = 0):
// - ess_singleton_isolated=1: do not fork an `orted` daemon (it is only
//   needed for MPI_Comm_spawn; it cost 0.15 s, and in a container whose
//   PID 1 does not reap it stays behind as a zombie);
// - pml=ob1: take the point-to-point layer that needs no network probe.
// Measured on Debian 12 / OpenMPI 4.1.4: MPI_Init 0.46 s -> 0.05 s.
void set_singleton_defaults() {
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr ||
                        std::getenv("PMIX_RANK") != nullptr || std::getenv("PMI_RANK") != nullptr;
  if (launched) return;
  setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
  setenv("OMPI_MCA_pml", "ob1", 0);
}

// hypre reports errors as a sticky bit field [hypre2.26, Error handling].
// A Krylov method that stops at its iteration limit sets HYPRE_ERROR_CONV,
// which is an outcome, not an error: we clear it and report converged =
// false. Anything else is a failure of the call and becomes an exception.
void check_hypre(const char* what) {
  const HYPRE_Int err = HYPRE_GetError();
  if (err == 0) return;
  HYPRE_ClearAllErrors();
  if ((err & ~HYPRE_ERROR_CONV) == 0) return;
  char description[256] = {};
  HYPRE_DescribeError(err, description);
  throw std::runtime_error(std::string("hypre: ") + what + " failed: " + description);
}

// The no-op setup given to the Krylov method when the previous AMG
// hierarchy is reused (Options::reuse_setup).
HYPRE_Int no_setup(HYPRE_Solver, HYPRE_ParCSRMatrix, HYPRE_ParVector, HYPRE_ParVector) { return 0; }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// MPI before hypre, once per process, without the executable's help: a
// singleton MPI_Init_thread (FUNNELED: only the thread that solves calls
// MPI; hypre itself is built without OpenMP) if nobody initialised MPI,
// then HYPRE_Init, and one exit handler that undoes both.
void ensure_mpi_for_hypre() {
  static std::once_flag once;
  std::call_once(once, [] {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) {
      set_singleton_defaults();
      int provided = 0;
      if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
        throw std::runtime_error("hypre backend: MPI_Init_thread failed");
      }
      g_we_initialised_mpi = true;
    }
    HYPRE_Init();
    std::atexit(finalize_hypre_and_mpi);
  });
}

// The hypre objects of one solver. The Krylov solver and its BoomerAMG
// preconditioner are kept between calls (same method, same row count);
// the matrix and vectors are rebuilt every call since the PPE's sparsity
// changes every step. `amg_matrix` is the matrix the AMG hierarchy was
// built on: BoomerAMG keeps a pointer to it as its finest level, so it
// must outlive the hierarchy (it differs from the current matrix only
// when the setup is reused).
struct HypreAmgSolver::State {
  HYPRE_Solver krylov = nullptr;
  HYPRE_Solver amg = nullptr;
  HypreKrylov kind = HypreKrylov::BiCGSTAB;
  int rows = -1;
  HYPRE_IJMatrix amg_matrix = nullptr;
  std::vector<HYPRE_Int> ncols;
  std::vector<HYPRE_BigInt> row_ids, cols;

  ~State() { destroy_solvers(); }

  // Release the Krylov solver, the AMG hierarchy and the matrix under it.
  void destroy_solvers() {
    if (g_hypre_finalized) return;  // process exit: hypre is gone already
    if (krylov != nullptr) {
      switch (kind) {
        case HypreKrylov::BiCGSTAB: HYPRE_ParCSRBiCGSTABDestroy(krylov); break;
        case HypreKrylov::GMRES: HYPRE_ParCSRGMRESDestroy(krylov); break;
        case HypreKrylov::PCG: HYPRE_ParCSRPCGDestroy(krylov); break;
      }
    }
    if (amg != nullptr) HYPRE_BoomerAMGDestroy(amg);
    if (amg_matrix != nullptr) HYPRE_IJMatrixDestroy(amg_matrix);
    krylov = amg = nullptr;
    amg_matrix = nullptr;
    rows = -1;
  }

  // One BoomerAMG V-cycle as a preconditioner, with the manual's CPU
  // settings for a 2D scalar elliptic problem [hypre2.26, BoomerAMG]:
  // HMIS coarsening (10) and extended+i interpolation (6) truncated to
  // PMaxElmts = 4 keep the coarse operators sparse (the classical
  // Ruge-Stueben choice grows their stencils level by level); hybrid
  // symmetric Gauss-Seidel (6), which is plain symmetric Gauss-Seidel on one
  // process, keeps the preconditioner symmetric for PCG; MaxIter 1 and
  // Tol 0 make it one fixed linear operator, as a Krylov method requires.
  void create_amg(const Options& o) {
    HYPRE_BoomerAMGCreate(&amg);
    HYPRE_BoomerAMGSetPrintLevel(amg, 0);
    HYPRE_BoomerAMGSetCoarsenType(amg, 10);
    HYPRE_BoomerAMGSetInterpType(amg, 6);
    HYPRE_BoomerAMGSetPMaxElmts(amg, 4);
    HYPRE_BoomerAMGSetRelaxType(amg, 6);
    HYPRE_BoomerAMGSetNumSweeps(amg, 1);
    HYPRE_BoomerAMGSetStrongThreshold(amg, o.strong_threshold);
    HYPRE_BoomerAMGSetMaxIter(amg, 1);
    HYPRE_BoomerAMGSetTol(amg, 0.0);
    check_hypre("BoomerAMG create");
  }

  // The Krylov method, measuring the 2-norm of the unpreconditioned
  // residual against |b| (hypre's BiCGSTAB and right-preconditioned GMRES
  // do so by default; PCG needs TwoNorm = 1, its default being the
  // C-norm of the preconditioned residual) [hypre2.26, ParCSR solvers].
  void create_krylov(HypreKrylov which, const Options& o) {
    kind = which;
    switch (which) {
      case HypreKrylov::BiCGSTAB:
        HYPRE_ParCSRBiCGSTABCreate(MPI_COMM_SELF, &krylov);
        break;
      case HypreKrylov::GMRES:
        HYPRE_ParCSRGMRESCreate(MPI_COMM_SELF, &krylov);
        HYPRE_ParCSRGMRESSetKDim(krylov, o.gmres_restart);
        break;
      case HypreKrylov::PCG:
        HYPRE_ParCSRPCGCreate(MPI_COMM_SELF, &krylov);
        HYPRE_ParCSRPCGSetTwoNorm(krylov, 1);
        break;
    }
    check_hypre("Krylov create");
  }

  // Give the Krylov method the V-cycle, with the real setup or, to reuse
  // the previous hierarchy, the no-op one.
  void set_preconditioner(bool reuse) {
    HYPRE_PtrToParSolverFcn amg_setup = reuse ? no_setup : HYPRE_BoomerAMGSetup;
    switch (kind) {
      case HypreKrylov::BiCGSTAB: HYPRE_ParCSRBiCGSTABSetPrecond(krylov, HYPRE_BoomerAMGSolve, amg_setup, amg); break;
      case HypreKrylov::GMRES: HYPRE_ParCSRGMRESSetPrecond(krylov, HYPRE_BoomerAMGSolve, amg_setup, amg); break;
      case HypreKrylov::PCG: HYPRE_ParCSRPCGSetPrecond(krylov, HYPRE_BoomerAMGSolve, amg_setup, amg); break;
    }
  }

  // Tolerance and iteration limit of this call, then setup and solve.
  void set_limits(double rel_tol, int max_iterations) {
    switch (kind) {
      case HypreKrylov::BiCGSTAB:
        HYPRE_ParCSRBiCGSTABSetTol(krylov, rel_tol);
        HYPRE_ParCSRBiCGSTABSetMaxIter(krylov, max_iterations);
        break;
      case HypreKrylov::GMRES:
        HYPRE_ParCSRGMRESSetTol(krylov, rel_tol);
        HYPRE_ParCSRGMRESSetMaxIter(krylov, max_iterations);
        break;
      case HypreKrylov::PCG:
        HYPRE_ParCSRPCGSetTol(krylov, rel_tol);
        HYPRE_ParCSRPCGSetMaxIter(krylov, max_iterations);
        break;
    }
  }
  void setup(HYPRE_ParCSRMatrix A, HYPRE_ParVector b, HYPRE_ParVector x) {
    switch (kind) {
      case HypreKrylov::BiCGSTAB: HYPRE_ParCSRBiCGSTABSetup(krylov, A, b, x); break;
      case HypreKrylov::GMRES: HYPRE_ParCSRGMRESSetup(krylov, A, b, x); break;
      case HypreKrylov::PCG: HYPRE_ParCSRPCGSetup(krylov, A, b, x); break;
    }
  }
  int solve(HYPRE_ParCSRMatrix A, HYPRE_ParVector b, HYPRE_ParVector x) {
    HYPRE_Int its = 0;
    switch (kind) {
      case HypreKrylov::BiCGSTAB:
        HYPRE_ParCSRBiCGSTABSolve(krylov, A, b, x);
        HYPRE_ParCSRBiCGSTABGetNumIterations(krylov, &its);
        break;
      case HypreKrylov::GMRES:
        HYPRE_ParCSRGMRESSolve(krylov, A, b, x);
        HYPRE_ParCSRGMRESGetNumIterations(krylov, &its);
        break;
      case HypreKrylov::PCG:
        HYPRE_ParCSRPCGSolve(krylov, A, b, x);
        HYPRE_ParCSRPCGGetNumIterations(krylov, &its);
        break;
    }
    return static_cast<int>(its);
  }
};

// Constructors: no hypre call yet (MPI is initialised by the first solve).
HypreAmgSolver::HypreAmgSolver() : HypreAmgSolver(Options{}) {}
HypreAmgSolver::HypreAmgSolver(Options options) : options_(options), state_(std::make_unique<State>()) {}
HypreAmgSolver::~HypreAmgSolver() = default;
HypreAmgSolver::HypreAmgSolver(HypreAmgSolver&&) noexcept = default;
HypreAmgSolver& HypreAmgSolver::operator=(HypreAmgSolver&&) noexcept = default;

// One PPE solve. Copy the Eigen matrix row by row into a hypre IJ matrix
// (one process owns rows and columns 0..n-1), the vectors likewise; keep
// or rebuild the Krylov and AMG objects; set up (the AMG hierarchy of this
// matrix) and solve; copy x back and measure the true relative residual
// with Eigen, so that the number reported does not depend on how each
// Krylov method tracks its residual.
HypreAmgSolver::Result HypreAmgSolver::solve(const Matrix& A_in, const Eigen::VectorXd& b,
                                             Eigen::VectorXd& x, double rel_tol, int max_iterations,
                                             HypreKrylov which) {
  using clock = std::chrono::steady_clock;
  if (A_in.rows() != A_in.cols() || b.size() != A_in.rows()) {
    throw std::invalid_argument("HypreAmgSolver::solve: A must be square and match b");
  }
  const auto n = static_cast<int>(A_in.rows());
  if (x.size() != n) x = Eigen::VectorXd::Zero(n);
  Result result;
  const double b_norm = b.norm();
  if (n == 0 || b_norm == 0.0) {  // x = 0 exactly; no hypre call needed
    x.setZero();
    result.converged = true;
    return result;
  }
  ensure_mpi_for_hypre();
  State& st = *state_;

  // Copy: hypre's IJ interface takes, per row, its column count, and the
  // columns and values of all rows in one array: Eigen's compressed rows.
  auto t0 = clock::now();
  Matrix compressed;
  const Matrix* Ap = &A_in;
  if (!A_in.isCompressed()) {
    compressed = A_in;
    compressed.makeCompressed();
    Ap = &compressed;
  }
  const Matrix& A = *Ap;
  st.ncols.resize(static_cast<std::size_t>(n));
  st.row_ids.resize(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r) {
    st.ncols[static_cast<std::size_t>(r)] = A.outerIndexPtr()[r + 1] - A.outerIndexPtr()[r];
    st.row_ids[static_cast<std::size_t>(r)] = r;
  }
  const HYPRE_BigInt* cols = nullptr;
  if constexpr (std::is_same_v<HYPRE_BigInt, int>) {
    cols = A.innerIndexPtr();
  } else {
    st.cols.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
    cols = st.cols.data();
  }
  HYPRE_IJMatrix ij_A = nullptr;
  HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, n - 1, 0, n - 1, &ij_A);
  HYPRE_IJMatrixSetObjectType(ij_A, HYPRE_PARCSR);
  HYPRE_IJMatrixSetRowSizes(ij_A, st.ncols.data());
  HYPRE_IJMatrixInitialize(ij_A);
  HYPRE_IJMatrixSetValues(ij_A, n, st.ncols.data(), st.row_ids.data(), cols, A.valuePtr());
  HYPRE_IJMatrixAssemble(ij_A);
  HYPRE_ParCSRMatrix par_A = nullptr;
  HYPRE_IJMatrixGetObject(ij_A, reinterpret_cast<void**>(&par_A));

  HYPRE_IJVector ij_b = nullptr, ij_x = nullptr;
  for (auto [ij, values] : {std::pair<HYPRE_IJVector*, const double*>{&ij_b, b.data()},
                            std::pair<HYPRE_IJVector*, const double*>{&ij_x, x.data()}}) {
    HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n - 1, ij);
    HYPRE_IJVectorSetObjectType(*ij, HYPRE_PARCSR);
    HYPRE_IJVectorInitialize(*ij);
    HYPRE_IJVectorSetValues(*ij, n, st.row_ids.data(), values);
    HYPRE_IJVectorAssemble(*ij);
  }
  HYPRE_ParVector par_b = nullptr, par_x = nullptr;
  HYPRE_IJVectorGetObject(ij_b, reinterpret_cast<void**>(&par_b));
  HYPRE_IJVectorGetObject(ij_x, reinterpret_cast<void**>(&par_x));
  result.copy_seconds = seconds_since(t0);
  try {
    check_hypre("matrix/vector copy");

    // Keep the solver objects if the method and the size are those of the
    // last call; reuse the hierarchy only if asked.
    const bool same = st.krylov != nullptr && st.kind == which && st.rows == n;
    if (!same) {
      st.destroy_solvers();
      st.create_amg(options_);
      st.create_krylov(which, options_);
    }
    const bool reuse = same && options_.reuse_setup;
    st.set_preconditioner(reuse);
    st.set_limits(rel_tol, max_iterations);

    t0 = clock::now();
    st.setup(par_A, par_b, par_x);
    result.setup_seconds = seconds_since(t0);
    check_hypre("setup");
    if (!reuse) {  // the hierarchy now rests on this matrix
      if (st.amg_matrix != nullptr) HYPRE_IJMatrixDestroy(st.amg_matrix);
      st.amg_matrix = ij_A;
      st.rows = n;
    }

    t0 = clock::now();
    result.iterations = st.solve(par_A, par_b, par_x);
    result.solve_seconds = seconds_since(t0);
    check_hypre("solve");
    HYPRE_IJVectorGetValues(ij_x, n, st.row_ids.data(), x.data());
    check_hypre("reading x");
  } catch (...) {
    if (ij_A != st.amg_matrix) HYPRE_IJMatrixDestroy(ij_A);
    HYPRE_IJVectorDestroy(ij_b);
    HYPRE_IJVectorDestroy(ij_x);
    st.destroy_solvers();
    throw;
  }
  if (ij_A != st.amg_matrix) HYPRE_IJMatrixDestroy(ij_A);
  HYPRE_IJVectorDestroy(ij_b);
  HYPRE_IJVectorDestroy(ij_x);

  result.residual = (b - A * x).norm() / b_norm;
  result.converged = x.allFinite() && result.residual <= rel_tol;
  return result;
}

}  // namespace isph
