/**
# §4, solved fast: smoothed-aggregation multigrid for the PPE

The PPE of §4 couples every particle to its ~20 neighbours. A Krylov solver
preconditioned by the diagonal (Jacobi) carries information one kernel
support per iteration, so its iteration count grows with the number of
particle layers, about N^(1/2) in 2-D, and the cost of a step as N^(3/2)
(measured: 118 Jacobi-preconditioned BiCGSTAB iterations at 1.9e3
unknowns, 171 at 5e3; REPORT.md, Performance). Multigrid removes that growth: smooth errors, which Jacobi
barely touches, are solved on a coarser problem where they are no longer
smooth, recursively, so the work per digit of accuracy does not grow with N.

The matrix K (the PPE's -A: positive diagonal, non-positive off-diagonals,
weakly diagonally dominant, an M-matrix, poisson_solver.hpp) changes every
step as the particles move, so the hierarchy is built from K alone
(algebraic multigrid) and anew each step. We use smoothed aggregation
[VanekMandelBrezina1996]:

1. *Strength.* j is a strong neighbour of i if |k_ij| >= theta sqrt(k_ii k_jj)
   [VanekMandelBrezina1996, Eq. (3.2)]; with the kernel's weights this keeps
   the nearer half of the support.
2. *Aggregates.* Greedy: a node whose strong neighbours are all free starts an
   aggregate with them; the rest join the aggregate of a strong neighbour,
   and what is still left starts aggregates of its own (their §3, passes 1-3).
   About 9 fine nodes make one coarse node in 2-D.
3. *Prolongation.* The tentative P0 is piecewise constant (1 on its
   aggregate): it reproduces a constant pressure, the kernel of the interior
   Laplacian. One damped-Jacobi step smooths it,
   P = (I - omega D^{-1} K) P0,  omega = 4 / (3 rho(D^{-1} K)),
   with rho bounded by Gershgorin (<= 2 for a diagonally dominant row)
   [VanekMandelBrezina1996, Eq. (4.1)]. Then P is truncated: in each row
   the entries below `truncation` (0.1) times the row's largest are
   dropped, and the rest scaled to the row's old sum, so that P carries a
   constant as it did. The smoothing step spreads each aggregate over a
   ring of neighbours with small weights, and those entries cost more than
   they give: they widen every coarse operator. Measured on the tank at
   rest (ppe_solver_benchmark --tank, one thread): at 1e5 unknowns the
   operator complexity fell from 1.37 to 1.20, the set-up from 0.165 to
   0.072 s and the solve from 0.099 to 0.091 s, at 9 BiCGSTAB iterations
   either way; on the dam break GMRES took 13.2 iterations a step instead of
   12.6 and the PPE solve 0.80 of the time (0.05 and 0.15 did less well
   at 1e5). Classical AMG truncates its interpolation the same way (hypre's
   BoomerAMG by default, to 4 or 5 entries a row). An aggregate whose
   every entry the truncation drops (a singleton whose own entry 1 - omega
   is small, omega near 1; met on a coarse level of the dam break) is
   dropped with its column: it would leave the coarse operator an empty row.
4. *Coarse operator.* Galerkin, K_c = P^T K P, and the same again on K_c until
   at most `coarse_size` unknowns are left, which a dense LU solves.

One V(1,1)-cycle, with Jacobi as the smoother on every level, is
the preconditioner of the Krylov solver (ppe_krylov.hpp: GMRES by default,
or BiCGSTAB): K is not quite symmetric (0.7 % of its entries, the fluid-wall
pairs of the dummy rule), so CG does not apply, but the cycle is a fixed
linear map and both take it as it is.
The smoother's weight is 1 (`solver.amg_smoother_weight`; 2/3 before
2026-12-18), chosen by measurement. Gershgorin bounds the spectrum of
D^{-1} K by [0, 2] for every PPE matrix (weakly diagonally dominant), so
|1 - w lambda| <= 1 for w <= 1: a weight up to 1 amplifies no mode of any K
the PPE assembles, and the scene refuses more. The largest eigenvalue
measured is 1.5-1.6 (60 power iterations, every level of the dam break and
the gate), not 2. GMRES iterations a step: the dam break 12.3 instead of
14.7, the run 0.940 of the time; the gate of Table 1 9.3 instead of 11.3,
0.952 (one thread, alternating runs, ab_timing.py; on the dam break 0.75,
0.8, 0.85, 0.9, 0.95 gave 0.985, 0.963, 0.959, 0.952, 0.943, and 1.1, past
the bound, 0.944). Why the optimum sits at 1 rather than at the
4 / (3 lambda_max) = 0.85 of the textbook is not worked out here.
Every loop of the cycle is a parallel loop over rows (no Gauss-Seidel, which
is sequential), so the solve uses every thread.

What it costs and gains is measured, not assumed (REPORT.md, Performance):
a set-up costs as much as some twenty cycles (on the dam break, about 7 ms
at 5.5e3 unknowns, two thirds of it the Galerkin products), so it is reused
over steps while it still works (poisson_solver.cpp: at most
`solver.amg_rebuild_steps`, sooner when the iterations double,
`solver.amg_rebuild_growth`). Rebuilding every step takes 9-10 iterations
instead of 12-13 but costs 1.4 times as much in all; so did V(2,2)
smoothing (9.6 iterations) and a W-cycle (12.0), measured and not taken;
so did Gauss-Seidel within fixed blocks of 1024 rows (a forward sweep from
0 before, a backward one after, the blocks coupled as in Jacobi so that
every thread count gives the same bits): 9.65 iterations instead of 12.6,
but the sweeps cost half as much again as the Jacobi steps, and the dam
break took 1.05 times as long (alternating runs, ab_timing.py).
On the dam break (5.5e3 unknowns) the run with multigrid takes half the time
of the one with Jacobi, from 1e4 unknowns on it wins by more, and its
iteration count stays nearly flat in N.
*/
#pragma once

#include <functional>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <vector>

#include "isph/pressure/team_linear_algebra.hpp"
#include "isph/sph/types.hpp"

namespace isph {

class SmoothedAggregationAmg {
 public:
  using Matrix = Eigen::SparseMatrix<Real, Eigen::RowMajor, int>;
  using Vector = Eigen::VectorXd;

  struct Parameters {
    Real strength = 0.08;       ///< theta of the strength test
    Real jacobi_weight = 1.0;  ///< damping of the smoother (read by every cycle)
    int coarse_size = 64;       ///< at most this many unknowns: dense LU
    int max_levels = 25;
    /// entries of P below this times their row's largest are dropped (0: none)
    Real truncation = 0.1;
  };

  SmoothedAggregationAmg() = default;
  explicit SmoothedAggregationAmg(Parameters p) : params_(p) {}

  [[nodiscard]] const Parameters& parameters() const { return params_; }
  /// For the next setup() (a hierarchy built already is kept as it is);
  /// jacobi_weight applies from the next apply() on.
  void set_parameters(const Parameters& p) { params_ = p; }

  /// Build the hierarchy of K (square, positive diagonal). K is read, not
  /// copied: it must outlive every apply() until the next setup.
  void setup(const Matrix& K);
  /// Keep the hierarchy of an earlier K but smooth with this one (same size):
  /// the set-up of one step preconditions the next ones (poisson_solver.cpp).
  void refresh_finest(const Matrix& K);
  /// The coarse levels of a set-up: all a set-up computes from its K that
  /// refresh_finest keeps (the finest level is the caller's K, refreshed
  /// each solve). A checkpoint saves it (scene/checkpoint.hpp), so that a
  /// resumed run preconditions with the very hierarchy the uninterrupted run
  /// uses, and so iterates to the same bits.
  struct Hierarchy {
    Eigen::Index fine_rows = 0;
    std::vector<Matrix> prolongations;     ///< P of level l, l = 0 .. levels - 2
    std::vector<Matrix> coarse_operators;  ///< K of level l + 1 = P_l^T K_l P_l
  };
  [[nodiscard]] Hierarchy hierarchy() const;
  /// The same levels by reference, for a checkpoint written without copying
  /// them (at 1e6 rows the copy is about 150 MB); valid until the next setup().
  struct HierarchyView {
    Eigen::Index fine_rows = 0;
    std::vector<std::reference_wrapper<const Matrix>> prolongations, coarse_operators;
  };
  [[nodiscard]] HierarchyView hierarchy_view() const;
  /// Take a saved hierarchy: the inverse diagonals and the coarsest LU are
  /// recomputed from it as setup() computes them. Call refresh_finest(K)
  /// before the next apply(). Throws std::invalid_argument if the levels do
  /// not fit together.
  void restore(Hierarchy h);
  /// z = one V(1,1)-cycle applied to r, from z = 0: z ~ K^{-1} r. Called by
  /// every thread of a team (ppe_krylov.hpp), or outside a parallel region.
  void apply(const Vector& r, Vector& z) const { cycle(0, r, z); }

  [[nodiscard]] int levels() const { return static_cast<int>(levels_.size()); }
  /// Sum of the non-zeros of every level over those of the finest (~1.2 with the truncation of step 3, 1.3-1.4 without).
  [[nodiscard]] double operator_complexity() const;
  /// Rows of the finest level (its residual vector has one per row; the
  /// finest operator itself may not be known yet, after restore()).
  [[nodiscard]] Eigen::Index rows() const { return levels_.empty() ? 0 : levels_.front().r.size(); }
  /// Where the time of the last set-up went [s].
  struct SetupTimes {
    double aggregation = 0, prolongation = 0, galerkin = 0, coarse = 0;
  };
  [[nodiscard]] const SetupTimes& setup_times() const { return times_; }

 private:
  struct Level {
    Matrix A;        // the operator of this level (the finest: *fine_)
    Matrix P;        // to the next coarser level (empty on the coarsest)
    team::TransposePlan plan;  // P^T r by P's rows on a team (R = P^T is not kept)
    Vector inv_diag;
    mutable Vector x, b, r;  // work vectors of the cycle (x, b: of the coarser levels)
  };
  void cycle(std::size_t level, const Vector& b, Vector& x) const;
  void plan_team(int threads);
  [[nodiscard]] const Matrix& op(std::size_t l) const { return l == 0 ? *fine_ : levels_[l].A; }

  Parameters params_;
  std::vector<Level> levels_;
  const Matrix* fine_ = nullptr;
  Eigen::PartialPivLU<Eigen::MatrixXd> coarse_lu_;
  SetupTimes times_;
};

}  // namespace isph
