/**
# §4 The pressure Poisson equation

Both projections end in the same linear problem, one equation per unknown
particle i (fluid and wall particles not on the free surface; with the
`air_ghost` condition of free_surface_pressure.hpp, surface particles too):

    sum_j a_ij (P_i - P_j) = b_i,

with a_ij from Eq. (27) or Eq. (28) (pressure_laplacian.hpp) and b_i the
source of the projection (ppe_source.hpp). The neighbours j are of three
kinds, and each enters the row differently:
- an unknown particle: its pressure is a column of the matrix;
- a free-surface particle: P_j = 0, a Dirichlet value, so only a_ij P_i
  stays on the diagonal;
- a dummy particle: P_j = P_w, with w its wall particle (boundaries.hpp),
  so the coefficient moves to column w, or cancels if w = i: the Neumann
  condition dP/dn = 0 of §3.5.

With `air_ghost`, a surface row adds the air's (2 D_i / rho_i^2) P_i to its
diagonal (free_surface_pressure.hpp): the air at P = 0 is its anchor.

We store the matrix with the sign flipped (a_ij < 0, so -A has a positive
diagonal) in Eigen's compressed row storage, built in place in two parallel
passes with no allocation per pair. The matrix is not symmetric (the dummy
substitution and Eq. (28)'s 1/rho_i^2 break the symmetry), so we solve with
a Krylov method for non-symmetric systems (`solver.krylov`, ppe_krylov.hpp):
restarted GMRES by default (one preconditioner application an iteration),
or BiCGSTAB (two), warm-started from the previous pressure, to a relative
residual of 1e-5 (`solver.tolerance`; errata E-20 says what it moves), with
a preconditioner chosen by name (`solver.preconditioner`):
- `amg`, the default: smoothed-aggregation multigrid (ppe_multigrid.hpp),
  whose iteration count does not grow with N (BiCGSTAB: 6-9 from 2e3 to
  1e5 unknowns on the still tank, where Jacobi needs 72-490; GMRES to 1e-5:
  10-13 on the gate and the dam break, one cycle an iteration). Its set-up is reused over steps, so the rows
  must keep their order from one step to the next: with `amg` every
  non-dummy particle has a row, a surface particle's the identity row
  P_i = 0, b_i = 0 (decoupled: no interior row has its column), which leaves
  the pressure the same and the row numbering stable;
- `jacobi`: the diagonal; the rows are then the unknowns alone;
- `ilut`: Eigen's incomplete LU, refactorised every step (slow; a reference).

Two failures are reported, never papered over (no noise is added to make a
matrix invertible):
- a connected group of unknowns that touches no Dirichlet value has no
  unique pressure: `assemble` refuses it, naming a particle of the group;
- a solve that does not reach the tolerance within the iteration limit
  throws `PpeError` with its iteration count and residual.
*/
#pragma once

#include <algorithm>
#include <Eigen/Sparse>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "isph/boundaries/boundaries.hpp"
#include "isph/boundaries/free_surface_pressure.hpp"
#include "isph/sph/kernel.hpp"
#include "isph/sph/named_choice.hpp"
#include "isph/sph/neighbour_search.hpp"
#include "isph/sph/particles.hpp"
#include "isph/pressure/ppe_krylov.hpp"
#include "isph/pressure/ppe_multigrid.hpp"
#include "isph/pressure/pressure_laplacian.hpp"

namespace isph {

/// The preconditioner of BiCGSTAB, by name: "jacobi" (the diagonal), "ilut"
/// (Eigen's incomplete LU, refactorised every step: slow, kept as a
/// reference) or "amg" (smoothed-aggregation multigrid, ppe_multigrid.hpp:
/// an iteration count nearly independent of N).
enum class PpePreconditioner { Diagonal, IncompleteLUT, Multigrid };
inline constexpr NameTable<PpePreconditioner, 3> kPpePreconditioners{
    {{"jacobi", PpePreconditioner::Diagonal},
     {"ilut", PpePreconditioner::IncompleteLUT},
     {"amg", PpePreconditioner::Multigrid}}};
[[nodiscard]] inline PpePreconditioner ppe_preconditioner_from_name(std::string_view name) {
  return choose_by_name("PPE preconditioner", name, kPpePreconditioners);
}

/// The Krylov method, by name: "bicgstab" [vanderVorst1992] or "gmres"
/// (restarted, right-preconditioned [Saad2003, Alg. 9.5]), ppe_krylov.hpp.
enum class PpeKrylov { Bicgstab, Gmres };
inline constexpr NameTable<PpeKrylov, 2> kPpeKrylovs{
    {{"bicgstab", PpeKrylov::Bicgstab}, {"gmres", PpeKrylov::Gmres}}};
[[nodiscard]] inline PpeKrylov ppe_krylov_from_name(std::string_view name) {
  return choose_by_name("PPE Krylov method", name, kPpeKrylovs);
}

/// What to do with a group of unknowns that touches no Dirichlet value (a
/// blob of water cut off from the free surface whose particles all passed
/// the surface criterion as interior, e.g. a few particles on a wall after a
/// splash): its pressure is undetermined. "fail", the default: stop the run
/// with a message naming a particle of the group (PpeError). "atmospheric":
/// the group is in air, so its pressure is the air's, P = 0 (its rows become
/// identity rows), and the run goes on; PpeReport counts the particles.
/// The paper does not meet the case (errata E-21).
enum class UnanchoredGroups { Fail, Atmospheric };
inline constexpr NameTable<UnanchoredGroups, 2> kUnanchoredGroups{
    {{"fail", UnanchoredGroups::Fail}, {"atmospheric", UnanchoredGroups::Atmospheric}}};
[[nodiscard]] inline UnanchoredGroups unanchored_groups_from_name(std::string_view name) {
  return choose_by_name("PPE unanchored groups", name, kUnanchoredGroups);
}

struct PpeParameters {
  PressureLaplacian laplacian = PressureLaplacian::ShaoLo2003;
  PpePreconditioner preconditioner = PpePreconditioner::Multigrid;
  PpeKrylov krylov = PpeKrylov::Gmres;
  int gmres_restart = 20;  ///< gmres: basis vectors before a restart
  /// Relative residual |b - A P| / |b| at which the solve stops: 1e-5,
  /// chosen from the tolerance study (REPORT.md, Performance; errata E-20):
  /// on the gate of Table 2 it moves the surface at 0.14 s by 4e-7 m and the
  /// discharge by 5e-8 (relative) against 1e-10, and E_d not in its fourth
  /// digit; 1e-3 moves the discharge by 0.2-0.9 %. 1e-4 would move nothing
  /// Table 2 reports either, but with GMRES it ends Fig. 5's marginal run at
  /// 0.425 s (errata E-20). Tests of an identity "to solver tolerance" set
  /// 1e-9 themselves.
  Real tolerance = 1e-5;
  int max_iterations = 2000;
  /// amg: the multigrid set-up of one step is reused for at most this many
  /// solves (fewer if the iterations grow, poisson_solver.cpp).
  int amg_rebuild_steps = 10;
  /// amg: ... and set up anew once a solve takes more than this many times
  /// (and 2 more than) the iterations right after the last set-up.
  Real amg_rebuild_growth = 2.0;
  /// amg: the weight of the Jacobi smoother of every level (ppe_multigrid.hpp;
  /// 2/3 before 2026-12-18).
  Real amg_smoother_weight = 1.0;
  /// amg: entries of the prolongation below this fraction of their row's
  /// largest are dropped (ppe_multigrid.hpp, step 3; 0 keeps them all).
  Real amg_truncation = 0.1;
  /// Where P = 0 is imposed (free_surface_pressure.hpp, errata E-13).
  FreeSurfacePressure free_surface_pressure = FreeSurfacePressure::DirichletOnParticles;
  UnanchoredGroups unanchored_groups = UnanchoredGroups::Fail;
};

/// A PPE that could not be solved: singular, or not converged.
class PpeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PpeReport {
  std::size_t unknowns = 0;
  int iterations = 0;
  Real residual = 0;  ///< true relative residual |b - A P| / |b| reached
  /// Unknowns of groups without a Dirichlet anchor set to P = 0
  /// (unanchored_groups = atmospheric; 0 otherwise).
  std::size_t atmospheric = 0;
};

/// Whether the multigrid set-up of an earlier solve is to be built anew
/// before this one: after `amg_rebuild_steps` solves with it (`age`), or
/// once the last solve took more than `amg_rebuild_growth` times, and 2 more
/// than, the iterations of the solve right after the set-up (`fresh`).
[[nodiscard]] inline bool amg_set_up_is_stale(int age, int fresh, int last, const PpeParameters& p) {
  const auto grown = static_cast<int>(static_cast<Real>(fresh) * p.amg_rebuild_growth);
  return age >= p.amg_rebuild_steps || last > std::max(grown, fresh + 2);
}

class PressurePoissonSolver {
 public:
  using Matrix = Eigen::SparseMatrix<Real, Eigen::RowMajor, int>;

  /// Build the matrix of the current state (s.free_surface and s.rho set);
  /// `dx` is the lattice spacing (the full support of `air_ghost`).
  /// A group of unknowns with no Dirichlet anchor: PpeError, or with
  /// params.unanchored_groups = atmospheric its rows become P = 0.
  /// `pair_F`: the pairs' F_ij kept at these positions (sph_operators.hpp),
  /// or empty: each row computes them.
  void assemble(const ParticleSet& s, const NeighbourList& nl, const CubicSplineKernel2D& kernel,
                Real eta, const BoundaryMap& map, const PpeParameters& params, Real dx,
                std::span<const Real> pair_F = {});

  /// Solve for the source b (one entry per particle; only unknowns read) and
  /// write the pressure of every particle: unknowns from the solve, surface
  /// particles 0, dummies from their wall. Warm start: s.p on entry.
  PpeReport solve(ParticleSet& s, std::span<const Real> source, const BoundaryMap& map,
                  const PpeParameters& params);

  /// What the solver carries from one step to the next, and nothing else:
  /// the multigrid set-up it reuses and the counters that decide when to
  /// rebuild it (solve_multigrid). The warm start is not here: it is the
  /// particles' pressure, read by solve(). Saved and restored by a
  /// checkpoint (scene/checkpoint.hpp); empty for jacobi and ilut.
  struct CarriedState {
    Eigen::Index amg_rows = 0;
    int amg_age = -1;  ///< solves since the last set-up; -1: none yet
    int amg_fresh_iterations = 0, amg_last_iterations = 0;
    SmoothedAggregationAmg::Hierarchy hierarchy;  ///< when amg_age >= 0
  };
  [[nodiscard]] CarriedState carried_state() const;
  /// The same with the hierarchy by reference (valid until the next solve).
  struct CarriedStateView {
    Eigen::Index amg_rows = 0;
    int amg_age = -1;
    int amg_fresh_iterations = 0, amg_last_iterations = 0;
    SmoothedAggregationAmg::HierarchyView hierarchy;  ///< when amg_age >= 0
  };
  [[nodiscard]] CarriedStateView carried_state_view() const;
  /// Continue from a saved state: the next solve reuses its hierarchy (or
  /// rebuilds) exactly when the solver that saved it would have.
  void restore(CarriedState state);

  /// Krylov solves that chose between the team and this thread alone
  /// (ThreadChoice, isph/sph/thread_choice.hpp), and how many of them ran on the team.
  struct TeamUse {
    long solves = 0, team_solves = 0;
  };
  [[nodiscard]] TeamUse team_use() const {
    return {krylov_.chooser.pieces() + gmres_.chooser.pieces(),
            krylov_.chooser.pieces_on_all_threads() + gmres_.chooser.pieces_on_all_threads()};
  }

  [[nodiscard]] const Matrix& matrix() const { return A_; }  ///< -A, one row per unknown
  [[nodiscard]] const std::vector<int>& unknown_of() const { return unknown_of_; }
  [[nodiscard]] const std::vector<Index>& particle_of() const { return particle_of_; }

 private:
  template <class Form>
  void fill_rows(const ParticleSet& s, const NeighbourList& nl, const CubicSplineKernel2D& kernel,
                 Real eta, const BoundaryMap& map, FreeSurfacePressure surface, Real dx,
                 std::span<const Real> pair_F);
  void check_anchors(const ParticleSet& s, UnanchoredGroups policy);
  KrylovReport solve_multigrid(const PpeParameters& params);

  Matrix A_;
  std::vector<int> unknown_of_;     // particle -> row, or -1
  std::vector<Index> particle_of_;  // row -> particle
  std::vector<char> anchored_;      // row touches a Dirichlet value
  std::vector<char> atmospheric_;   // row of an unanchored group set to P = 0 (or empty)
  // Scratch reused between steps.
  std::vector<int> slot_offset_, row_count_;
  mutable std::vector<int> check_queue_;  // check_anchors' search
  mutable std::vector<char> check_reached_;
  Eigen::VectorXd b_, x_;
  JacobiPreconditioner jacobi_;
  SmoothedAggregationAmg amg_;
  bool dirichlet_rows_ = false;  // stable numbering: surface particles as identity rows
  Eigen::Index amg_rows_ = 0;
  int amg_age_ = -1;             // solves since the last set-up; -1: none yet
  int amg_fresh_iterations_ = 0, amg_last_iterations_ = 0;
  BicgstabWorkspace krylov_;
  GmresWorkspace gmres_;
  /// The Krylov method of params on K with the preconditioner M.
  template <class Preconditioner>
  KrylovReport krylov_solve(const Preconditioner& M, const PpeParameters& params);
  Eigen::VectorXd guess_;  // the warm start, kept for a retry with a fresh set-up
  Eigen::BiCGSTAB<Matrix, Eigen::IncompleteLUT<Real, int>> bicgstab_ilut_;
};

}  // namespace isph
