#include "isph/pressure/poisson_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>

#include "isph/sph/sph_operators.hpp"

namespace isph {

template <class Form>
void PressurePoissonSolver::fill_rows(const ParticleSet& s, const NeighbourList& nl,
                                      const CubicSplineKernel2D& kernel, Real eta,
                                      const BoundaryMap& map, FreeSurfacePressure surface, Real dx,
                                      std::span<const Real> pair_F) {
  const std::size_t n = s.size();
  const Real eta2 = eta * eta;
  const bool air_ghost = has_air_ghosts(surface);
  const bool extrapolated = surface == FreeSurfacePressure::AirGhostExtrapolated;
  const Real delta = air_ghost_surface_distance(dx);
  // air_ghost: the geometric weight of a full lattice support, per unit mass
  const Real g_full = air_ghost ? lattice_laplacian_weight(kernel, eta, dx) : 0.0;
  unknown_of_.assign(n, -1);
  particle_of_.clear();
  // Dirichlet rows (stable numbering): every non-dummy particle has a row,
  // a surface particle's the identity row P = 0.
  const bool dirichlet_rows = dirichlet_rows_;
  for (std::size_t i = 0; i < n; ++i) {
    if (s.kind[i] != ParticleKind::Dummy && (air_ghost || dirichlet_rows || !s.free_surface[i])) {
      unknown_of_[i] = static_cast<int>(particle_of_.size());
      particle_of_.push_back(static_cast<Index>(i));
    }
  }
  const auto rows = static_cast<int>(particle_of_.size());
  slot_offset_.resize(static_cast<std::size_t>(rows) + 1);
  slot_offset_[0] = 0;
  for (int r = 0; r < rows; ++r) {
    slot_offset_[static_cast<std::size_t>(r) + 1] =
        slot_offset_[static_cast<std::size_t>(r)] +
        static_cast<int>(nl.of(particle_of_[static_cast<std::size_t>(r)]).size()) + 1;
  }
  row_count_.assign(static_cast<std::size_t>(rows), 0);
  anchored_.assign(static_cast<std::size_t>(rows), 0);
  // Each row is built in a small buffer of its thread, then written into the
  // matrix's own arrays at an upper bound of its position (|N(i)| + 1
  // entries); one pass then closes the gaps. No second copy of the matrix.
  A_.resize(rows, rows);
  A_.resizeNonZeros(slot_offset_.back());
  int* inner = A_.innerIndexPtr();
  Real* values = A_.valuePtr();

#pragma omp parallel
  {
  std::vector<std::pair<int, Real>> buffer;
  // Chunks of rows of equal slots (neighbours + 1), eight a thread, taken in
  // turn (as for_each_particle_balanced does: an even split by count left
  // thread 0 with 1.6 times the worker's time here).
  const int chunks = kChunksPerThread * omp_get_num_threads();
  const auto chunk_begin = [&](int chunk) {
    const std::int64_t target = static_cast<std::int64_t>(slot_offset_.back()) * chunk / chunks;
    return static_cast<int>(std::lower_bound(slot_offset_.begin(), slot_offset_.end() - 1, target) -
                            slot_offset_.begin());
  };
#pragma omp for schedule(dynamic, 1)
  for (int chunk = 0; chunk < chunks; ++chunk) {
  const int chunk_end = chunk + 1 == chunks ? rows : chunk_begin(chunk + 1);
  for (int r = chunk_begin(chunk); r < chunk_end; ++r) {
    const auto ru = static_cast<std::size_t>(r);
    const Index i = particle_of_[ru];
    if (dirichlet_rows && s.free_surface[i]) {  // P_i = 0, decoupled
      inner[slot_offset_[ru]] = r;
      values[slot_offset_[ru]] = 1.0;
      row_count_[ru] = 1;
      anchored_[ru] = 1;
      continue;
    }
    buffer.resize(nl.of(i).size() + 1);
    auto* row = buffer.data();
    int count = 0;
    Real diag = 0;
    bool anchored = false;
    Real support = 0;  // sum_j m_j g_ij, the geometric weight of the real support
    Real s1x = 0, s1y = 0;  // sum_j m_j g_ij (r_j - r_i), its first moment
    // book: ppe_row
    const auto first = static_cast<std::size_t>(nl.offset[i]);
    const std::span<const Index> list = nl.of(i);
    for (std::size_t q = 0; q < list.size(); ++q) {
      const Index j = list[q];
      const Real dxij = s.x[i] - s.x[j], dyij = s.y[i] - s.y[j];
      const Real r2 = dxij * dxij + dyij * dyij;
      const Real g = pair_F_or_computed(pair_F, first + q, kernel, r2) * r2 / (r2 + eta2);
      support += s.m[j] * g;
      s1x -= s.m[j] * g * dxij;
      s1y -= s.m[j] * g * dyij;
      const Real a = Form::coefficient(s.m[j], s.rho[i], s.rho[j], g);  // a_ij < 0
      const Index w = pressure_partner(s, map, j, s.x[i], s.y[i]);  // j, or a dummy's facing wall (E-15)
      if (w == i) continue;           // Neumann: a_ij (P_i - P_i) = 0
      diag += a;
      const int col = unknown_of_[w];
      if (col < 0 || (dirichlet_rows && s.free_surface[w])) {
        anchored = true;  // Dirichlet neighbour: P_w = 0
      } else {
        row[count++] = {col, a};  // -A: -(-a_ij) = a_ij off the diagonal
      }
    }
    // book: end ppe_row
    if (air_ghost && s.free_surface[i]) {
      // The empty part of the support is air (free_surface_pressure.hpp). Ghosts
      // at P = 0: D_i = G_full - sum_j m_j g_ij, coefficient 2 D_i / rho_i^2.
      // Extrapolated ghosts, P_a = P_i (1 - d_a/delta): 2 D1_i / (delta rho_i^2),
      // D1_i = -|sum_j m_j g_ij (r_j - r_i)|, where the empty part lies on one
      // side; where it lies all around (a drop: D1_i = 0) the P = 0 ghosts, so
      // the stronger of the two anchors. Diagonal only.
      Real deficit = std::min(s.m[i] * g_full - support, 0.0);
      if (extrapolated) deficit = std::min(deficit, -std::hypot(s1x, s1y) / delta);
      if (deficit < 0) {
        diag += 2.0 * deficit / (s.rho[i] * s.rho[i]);
        anchored = true;
      }
    }
    row[count++] = {r, -diag};  // -A: positive diagonal
    // Sort by column (insertion sort: about 20 entries) and merge duplicates
    // (a wall and its own dummies land in the same column). Two stable sorts
    // of the same bits were measured and not kept (the dam break, one
    // thread, 4 alternating runs, 2026-12-18): 8-byte keys, the column above
    // the entry's place, moving half the bytes: the run 0.995 of the time
    // (assembly 0.97); each entry's rank counted without a branch: 1.000
    // (assembly 1.04).
    for (int k = 1; k < count; ++k) {
      const auto e = row[k];
      int m = k - 1;
      while (m >= 0 && row[m].first > e.first) {
        row[m + 1] = row[m];
        --m;
      }
      row[m + 1] = e;
    }
    int merged = 0;
    for (int k = 0; k < count; ++k) {
      if (merged > 0 && row[merged - 1].first == row[k].first) {
        row[merged - 1].second += row[k].second;
      } else {
        row[merged++] = row[k];
      }
    }
    for (int k = 0; k < merged; ++k) {
      inner[slot_offset_[ru] + k] = row[k].first;
      values[slot_offset_[ru] + k] = row[k].second;
    }
    row_count_[ru] = merged;
    anchored_[ru] = anchored ? 1 : 0;
  }
  }
  }

  // Close the gaps: row r moves left from its upper-bound slot to its place.
  int* outer = A_.outerIndexPtr();
  outer[0] = 0;
  for (int r = 0; r < rows; ++r) {
    const auto ru = static_cast<std::size_t>(r);
    outer[r + 1] = outer[r] + row_count_[ru];
    if (outer[r] != slot_offset_[ru]) {
      std::copy_n(inner + slot_offset_[ru], row_count_[ru], inner + outer[r]);
      std::copy_n(values + slot_offset_[ru], row_count_[ru], values + outer[r]);
    }
  }
  A_.resizeNonZeros(outer[rows]);
}

void PressurePoissonSolver::check_anchors(const ParticleSet& s, UnanchoredGroups policy) {
  atmospheric_.clear();
  // Every connected group of rows needs a Dirichlet anchor. The quick test:
  // a search from the anchored rows along the matrix's entries; when it
  // reaches every row (the normal case), each group has an anchor. Otherwise
  // the union-find below, which also reads the entries in both directions,
  // decides, and names a particle of the group without one.
  const auto rows = static_cast<int>(particle_of_.size());
  {
    const int* outer = A_.outerIndexPtr();
    const int* inner = A_.innerIndexPtr();
    std::vector<int>& queue = check_queue_;
    std::vector<char>& reached = check_reached_;
    queue.clear();
    reached.assign(static_cast<std::size_t>(rows), 0);
    for (int r = 0; r < rows; ++r) {
      if (anchored_[static_cast<std::size_t>(r)]) {
        reached[static_cast<std::size_t>(r)] = 1;
        queue.push_back(r);
      }
    }
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const int r = queue[head];
      for (int k = outer[r]; k < outer[r + 1]; ++k) {
        if (!reached[static_cast<std::size_t>(inner[k])]) {
          reached[static_cast<std::size_t>(inner[k])] = 1;
          queue.push_back(inner[k]);
        }
      }
    }
    if (queue.size() == static_cast<std::size_t>(rows)) return;
  }
  std::vector<int> parent(static_cast<std::size_t>(rows));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int a) {
    while (parent[static_cast<std::size_t>(a)] != a) {
      parent[static_cast<std::size_t>(a)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
      a = parent[static_cast<std::size_t>(a)];
    }
    return a;
  };
  const int* outer = A_.outerIndexPtr();
  const int* inner = A_.innerIndexPtr();
  for (int r = 0; r < rows; ++r) {
    for (int k = outer[r]; k < outer[r + 1]; ++k) {
      const int a = find(r), b = find(inner[k]);
      if (a != b) parent[static_cast<std::size_t>(a)] = b;
    }
  }
  std::vector<char> root_anchored(static_cast<std::size_t>(rows), 0);
  for (int r = 0; r < rows; ++r) {
    if (anchored_[static_cast<std::size_t>(r)]) root_anchored[static_cast<std::size_t>(find(r))] = 1;
  }
  if (policy == UnanchoredGroups::Atmospheric) {
    // Each row of an unanchored group becomes P_r = 0: its entries off the
    // diagonal are zeroed (they all point into the group itself, which is
    // cut off from every other row), its diagonal set to 1, and solve()
    // gives it b = 0 and P = 0.
    atmospheric_.assign(static_cast<std::size_t>(rows), 0);
    Real* values = A_.valuePtr();
    for (int r = 0; r < rows; ++r) {
      if (root_anchored[static_cast<std::size_t>(find(r))]) continue;
      atmospheric_[static_cast<std::size_t>(r)] = 1;
      for (int k = outer[r]; k < outer[r + 1]; ++k) values[k] = inner[k] == r ? 1.0 : 0.0;
    }
    return;
  }
  for (int r = 0; r < rows; ++r) {
    if (!root_anchored[static_cast<std::size_t>(find(r))]) {
      const int root = find(r);
      std::size_t size = 0;
      for (int q = 0; q < rows; ++q) size += find(q) == root ? 1 : 0;
      const Index i = particle_of_[static_cast<std::size_t>(r)];
      std::ostringstream msg;
      msg << "PPE is singular: a connected group of " << size << " unknown particles (one is "
          << to_string(s.kind[i]) << " particle " << i << " at (" << s.x[i] << ", " << s.y[i]
          << ") m) touches no free-surface particle, so its pressure is undetermined "
          << "(solver.unanchored_groups = atmospheric sets such a group to the air's P = 0)";
      throw PpeError(msg.str());
    }
  }
}

void PressurePoissonSolver::assemble(const ParticleSet& s, const NeighbourList& nl,
                                     const CubicSplineKernel2D& kernel, Real eta,
                                     const BoundaryMap& map, const PpeParameters& params, Real dx,
                                     std::span<const Real> pair_F) {
  check_pair_F(pair_F, nl, "PressurePoissonSolver::assemble");
  const FreeSurfacePressure air = params.free_surface_pressure;
  // Multigrid reuses its set-up over steps, which needs the same rows in the
  // same order: the stable numbering. BiCGSTAB + Jacobi keeps the paper's
  // system, the unknowns alone.
  dirichlet_rows_ = params.preconditioner == PpePreconditioner::Multigrid && !has_air_ghosts(air);
  if (params.laplacian == PressureLaplacian::ShaoLo2003) {
    fill_rows<PressureLaplacianShaoLo2003>(s, nl, kernel, eta, map, air, dx, pair_F);
  } else {
    fill_rows<PressureLaplacianLee2008>(s, nl, kernel, eta, map, air, dx, pair_F);
  }
  check_anchors(s, params.unanchored_groups);
}

template <class Preconditioner>
KrylovReport PressurePoissonSolver::krylov_solve(const Preconditioner& M, const PpeParameters& params) {
  if (params.krylov == PpeKrylov::Gmres) {
    return gmres(A_, b_, x_, M, params.tolerance, params.max_iterations, params.gmres_restart, gmres_);
  }
  return bicgstab(A_, b_, x_, M, params.tolerance, params.max_iterations, krylov_);
}

// book: amg_reuse
KrylovReport PressurePoissonSolver::solve_multigrid(const PpeParameters& params) {
  // The hierarchy of an earlier step preconditions this one while the rows
  // are the same and it still works: rebuilt after `amg_rebuild_steps`
  // solves, when the solve took more than `amg_rebuild_growth` times (and 2
  // more than) the iterations right after the last set-up, or when it fails
  // (then the solve is repeated with a fresh set-up).
  // The scene's multigrid parameters: the truncation is read by the next
  // set-up, the smoother's weight by every cycle (so a resumed run smooths
  // as the uninterrupted one).
  SmoothedAggregationAmg::Parameters amg_params = amg_.parameters();
  amg_params.truncation = params.amg_truncation;
  amg_params.jacobi_weight = params.amg_smoother_weight;
  amg_.set_parameters(amg_params);
  const bool same_rows = amg_age_ >= 0 && amg_rows_ == A_.rows();
  const bool stale =
      !same_rows || amg_set_up_is_stale(amg_age_, amg_fresh_iterations_, amg_last_iterations_, params);
  if (!stale) {
    amg_.refresh_finest(A_);
    ++amg_age_;
    guess_ = x_;
    KrylovReport k = krylov_solve(amg_, params);
    amg_last_iterations_ = k.iterations;
    if (k.converged) return k;
    x_ = guess_;
  }
  amg_.setup(A_);
  amg_rows_ = A_.rows();
  amg_age_ = 1;
  KrylovReport k = krylov_solve(amg_, params);
  amg_fresh_iterations_ = amg_last_iterations_ = k.iterations;
  return k;
}
// book: end amg_reuse

PressurePoissonSolver::CarriedState PressurePoissonSolver::carried_state() const {
  const CarriedStateView v = carried_state_view();  // the same fields, the hierarchy copied
  CarriedState c{v.amg_rows, v.amg_age, v.amg_fresh_iterations, v.amg_last_iterations, {}};
  if (amg_age_ >= 0) c.hierarchy = amg_.hierarchy();
  return c;
}

PressurePoissonSolver::CarriedStateView PressurePoissonSolver::carried_state_view() const {
  CarriedStateView c;
  c.amg_rows = amg_rows_;
  c.amg_age = amg_age_;
  c.amg_fresh_iterations = amg_fresh_iterations_;
  c.amg_last_iterations = amg_last_iterations_;
  if (amg_age_ >= 0) c.hierarchy = amg_.hierarchy_view();
  return c;
}

void PressurePoissonSolver::restore(CarriedState state) {
  if (state.amg_age >= 0) {
    if (state.hierarchy.fine_rows != state.amg_rows) {
      throw std::invalid_argument("PressurePoissonSolver::restore: the hierarchy has " +
                                  std::to_string(state.hierarchy.fine_rows) + " rows, the state " +
                                  std::to_string(state.amg_rows));
    }
    amg_.restore(std::move(state.hierarchy));
  }
  amg_rows_ = state.amg_rows;
  amg_age_ = state.amg_age;
  amg_fresh_iterations_ = state.amg_fresh_iterations;
  amg_last_iterations_ = state.amg_last_iterations;
}

PpeReport PressurePoissonSolver::solve(ParticleSet& s, std::span<const Real> source,
                                       const BoundaryMap& map, const PpeParameters& params) {
  const auto rows = static_cast<int>(particle_of_.size());
  PpeReport report;
  report.unknowns = particle_of_.size();
  b_.resize(rows);
  x_.resize(rows);
  // book: ppe_sign
  for (int r = 0; r < rows; ++r) {
    const Index i = particle_of_[static_cast<std::size_t>(r)];
    const bool dirichlet = (dirichlet_rows_ && s.free_surface[i]) ||
                           (!atmospheric_.empty() && atmospheric_[static_cast<std::size_t>(r)]);
    b_[r] = dirichlet ? 0.0 : -source[i];  // -A P = -b
    x_[r] = dirichlet ? 0.0 : s.p[i];       // warm start
  }
  // book: end ppe_sign
  if (rows > 0 && b_.norm() == 0.0) {
    x_.setZero();
  } else if (rows > 0) {
    bool ok = true;
    switch (params.preconditioner) {
      case PpePreconditioner::Diagonal:
      case PpePreconditioner::Multigrid: {
        KrylovReport k;
        if (params.preconditioner == PpePreconditioner::Diagonal) {
          jacobi_.setup(A_);
          k = krylov_solve(jacobi_, params);
        } else {
          k = solve_multigrid(params);
        }
        report.iterations = k.iterations;
        report.residual = k.residual;
        ok = k.converged;
        break;
      }
      case PpePreconditioner::IncompleteLUT: {
        bicgstab_ilut_.setTolerance(params.tolerance);
        bicgstab_ilut_.setMaxIterations(params.max_iterations);
        bicgstab_ilut_.compute(A_);
        x_ = bicgstab_ilut_.solveWithGuess(b_, x_);
        report.iterations = static_cast<int>(bicgstab_ilut_.iterations());
        report.residual = (b_ - A_ * x_).norm() / b_.norm();  // the true residual
        ok = bicgstab_ilut_.info() == Eigen::Success;
        break;
      }
    }
    if (!ok || !(report.residual <= params.tolerance) || !x_.allFinite()) {
      std::ostringstream msg;
      msg << "PPE did not converge: relative residual " << report.residual << " after "
          << report.iterations << " "
          << (params.krylov == PpeKrylov::Gmres && params.preconditioner != PpePreconditioner::IncompleteLUT
                  ? "GMRES"
                  : "BiCGSTAB")
          << " iterations (tolerance " << params.tolerance
          << ", limit " << params.max_iterations << ", " << rows << " unknowns)";
      throw PpeError(msg.str());
    }
  }
  if (!atmospheric_.empty()) {
    for (int r = 0; r < rows; ++r) {
      if (!atmospheric_[static_cast<std::size_t>(r)]) continue;
      x_[r] = 0.0;  // exactly the air's pressure, not the solver's approximation of it
      ++report.atmospheric;
    }
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] == ParticleKind::Dummy) continue;
    const bool unknown = unknown_of_[i] >= 0 && !(dirichlet_rows_ && s.free_surface[i]);
    s.p[i] = unknown ? x_[unknown_of_[i]] : 0.0;  // surface (paper's condition): P = 0
  }
  apply_dummy_pressure(s, map);
  return report;
}

}  // namespace isph
