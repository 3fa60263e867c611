/**
# §4, the Krylov solvers of the PPE: preconditioned GMRES and BiCGSTAB in one team

The PPE matrix is not symmetric (the dummy rule of §3.5 folds a dummy's
coefficient onto its wall in the fluid row only), so conjugate gradients has
no theory here; BiCGSTAB [vanderVorst1992, Alg. 1] needs only products with
K and two applications of the preconditioner M per iteration:

    r = b - K x, r0 = r, rho = alpha = omega = 1, v = p = 0
    repeat:
      rho' = r0.r;  beta = (rho'/rho)(alpha/omega);  rho = rho'
      p = r + beta (p - omega v);  y = M^{-1} p;  v = K y
      alpha = rho / (r0.v);  s = r - alpha v
      z = M^{-1} s;  t = K z;  omega = (t.s)/(t.t)
      x += alpha y + omega z;  r = s - omega t
    until |r| <= tol |b|

It replaces Eigen's BiCGSTAB for three measured reasons: Eigen runs the
vector operations on one thread and opens a parallel region per product
(two per iteration: the second core idles, and a busy core stalls every
region); it reports the recurrence residual, not |b - K x|; and its
iteration count restarts from 0 after a breakdown (research/code-review.md,
R2). Here the whole solve is one parallel region (team_linear_algebra.hpp),
or, where that measures faster (run_on_team_or_alone), no region at all,
deterministic at any thread count, and the residual reported is the true
one, computed after the last iteration.

GMRES (`solver.krylov = gmres`, the default) [Saad2003, Alg. 9.5] is the
other method for a non-symmetric K. It builds an orthonormal basis V of the
Krylov space of K M^{-1}, one vector an iteration, and takes the x = x0 +
M^{-1} V y whose residual is least; a Givens rotation an iteration keeps that
least residual known without forming x. One product with K and one
application of M an iteration, where BiCGSTAB takes two of each, at the
price of a Gram-Schmidt sweep against the basis (cheap at the 5-15
iterations the multigrid leaves) and of the basis itself,
`solver.gmres_restart` + 1 vectors (20 by default; after that many
iterations it restarts from the true residual). The preconditioned
directions M^{-1} v_j are not kept (the flexible variant [Saad2003,
Alg. 9.6] keeps them, for an M that changes between iterations; ours is
one fixed linear cycle): x is formed as x0 + M^{-1} (V y), one more cycle a
restart cycle, in place of restart vectors of memory, about 100 bytes a
particle at 12 iterations (README, "Speed, threads and the PPE solver":
the memory at 1e6). Measured on the gate of Table 2 at
the same tolerance (1e-6, multigrid): 12.6 GMRES iterations a step against
7.6 BiCGSTAB ones, i.e. 12.6 multigrid cycles against 15.3
(REPORT.md, Performance).
*/
#pragma once

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "isph/pressure/team_linear_algebra.hpp"
#include "isph/sph/thread_choice.hpp"

namespace isph {

struct KrylovReport {
  int iterations = 0;
  Real residual = 0;  ///< true |b - K x| / |b| at the end
  bool converged = false;
};

/// The report of a solve from its squared norms |b|^2 and |b - K x|^2.
inline KrylovReport krylov_report(int iterations, Real b_norm2, Real r_norm2, Real tol) {
  KrylovReport report;
  report.iterations = iterations;
  report.residual = b_norm2 > 0 ? std::sqrt(r_norm2 / b_norm2) : 0.0;
  report.converged = std::isfinite(report.residual) && report.residual <= tol;
  return report;
}

/// The diagonal (Jacobi) preconditioner, z = D^{-1} r.
class JacobiPreconditioner {
 public:
  void setup(const team::Matrix& K) {
    inv_diag_ = K.diagonal().cwiseInverse();
  }
  /// Every thread of the team calls it.
  void apply(const team::Vector& r, team::Vector& z) const {
    team::for_ranges(r.size(), [&](Eigen::Index i, Eigen::Index m) {
      z.segment(i, m) = inv_diag_.segment(i, m).cwiseProduct(r.segment(i, m));
    });
  }

 private:
  team::Vector inv_diag_;
};

/// Where a solve runs: a BiCGSTAB iteration with its multigrid cycles has
/// some 50 barriers, and at a few thousand unknowns the work between two
/// barriers is a few microseconds.
/// Measured at 2 threads (2 cores): with the team from 1024 unknowns the dam
/// break (5e3 unknowns) ran in 2.84 s instead of 3.24 s on an idle machine,
/// but in 17.8 s instead of 6.1 s with the other core busy; from 16384 on, the
/// tank of 1e5 particles runs 2.0 times faster at 2 threads than at 1. So
/// neither choice is right on every machine state, and a solver that solves
/// every step measures both (ThreadChoice, run_on_team_or_alone);
/// kTeamSolveMinRows is its first guess, and below kTeamMinRows a solve
/// always runs alone.
// book: team_threshold
inline constexpr Eigen::Index kTeamSolveMinRows = 16384;
inline constexpr Eigen::Index kTeamMinRows = 1024;
// book: end team_threshold

/// Run `solve` (the body of a solve, made of the team kernels) on a team of
/// every thread or on this thread alone, outside any parallel region, as the
/// choice says (isph/sph/thread_choice.hpp; from kTeamMinRows unknowns, its
/// first guess the team from kTeamSolveMinRows), and tell it what the solve
/// cost per iteration and unknown (`iterations`: written by the solve).
/// Alone means outside any parallel region, not in a region of one thread
/// (`omp parallel if`): there, when the kernels ended in OpenMP's barriers,
/// every one ended in a futex system call (libgomp wakes the team's waiters
/// even when there are none), 37 an iteration, 123e3 in the dam break
/// (strace -c), about 5 % of its run. The team's kernels now end in the
/// team's own barrier (team_barrier.hpp), which a team of one skips, but a
/// region still costs its fork and join. The arithmetic is the same either
/// way, so are the bits.
template <class Solve>
inline void run_on_team_or_alone(ThreadChoice& choice, Eigen::Index n, const int& iterations,
                                 Solve&& solve) {
  if (n < kTeamMinRows) {
    solve();
    return;
  }
  const bool team = choice.all_threads_next(n >= kTeamSolveMinRows);
  const auto t0 = std::chrono::steady_clock::now();
  if (team) {
    SpinBarrier barrier;  // the team's kernels wait on it, not on OpenMP's (team_barrier.hpp)
#pragma omp parallel
    {
      const UseTeamBarrier use(barrier);
      solve();
    }
  } else {
    solve();
  }
  choice.record(team, seconds_since(t0) / (static_cast<double>(iterations + 1) * static_cast<double>(n)));
}

/// The work vectors of bicgstab, kept by a caller that solves every step so
/// that no solve allocates them anew.
struct BicgstabWorkspace {
  team::Vector r, r0, p, v, y, z, t;
  team::DotScratch scratch;
  ThreadChoice chooser;
};

/// Solve K x = b to |b - K x| <= tol |b| from the guess in x, with the
/// preconditioner M (set up for K); at most max_iterations iterations.
template <class Preconditioner>
KrylovReport bicgstab(const team::Matrix& K, const team::Vector& b, team::Vector& x,
                      const Preconditioner& M, Real tol, int max_iterations, BicgstabWorkspace& work) {
  const Eigen::Index n = K.rows();
  for (team::Vector* w : {&work.r, &work.r0, &work.p, &work.v, &work.y, &work.z, &work.t}) w->resize(n);
  team::Vector &r = work.r, &r0 = work.r0, &p = work.p, &v = work.v, &y = work.y, &z = work.z, &t = work.t;
  team::Vector& s = r;  // s = r - alpha v overwrites r, which is not read again before r = s - omega t
  team::DotScratch& scratch = work.scratch;
  scratch.reserve(n);
  p.setZero();
  v.setZero();
  Real b_norm2 = 0, r_norm2 = 0;  // written once, by one thread
  int iterations = 0;
  run_on_team_or_alone(work.chooser, n, iterations, [&] {
    int turn = 0;
    const Real bn2 = team::dot(scratch, turn, b, b);  // every thread gets the same value
    team::residual(K, x, b, r);
#pragma omp for schedule(static) nowait
    for (Eigen::Index i = 0; i < n; ++i) r0[i] = r[i];
    isph::barrier();
    Real rn2 = team::dot(scratch, turn, r, r);
    const Real target2 = tol * tol * bn2;
    Real rho = 1, alpha = 1, omega = 1;
    int k = 0;
    Real r0_norm2 = rn2;
    const Real eps2 = std::numeric_limits<Real>::epsilon() * std::numeric_limits<Real>::epsilon();
    while (rn2 > target2 && k < max_iterations && bn2 > 0) {
      ++k;
      Real rho_new = team::dot(scratch, turn, r0, r);
      if (std::abs(rho_new) < eps2 * r0_norm2) {
        // r has become orthogonal to the shadow residual r0: restart from
        // the true residual [vanderVorst1992, §3] (Eigen does the same).
        team::residual(K, x, b, r);
#pragma omp for schedule(static) nowait
        for (Eigen::Index i = 0; i < n; ++i) r0[i] = r[i];
        isph::barrier();
        rho_new = r0_norm2 = team::dot(scratch, turn, r, r);
      }
      // book: bicgstab_iteration
      const Real beta = (rho_new / rho) * (alpha / omega);
      rho = rho_new;
      team::for_ranges(n, [&](Eigen::Index i, Eigen::Index m) {
        p.segment(i, m) = r.segment(i, m) + beta * (p.segment(i, m) - omega * v.segment(i, m));
      });
      M.apply(p, y);
      team::multiply(K, y, v);
      alpha = rho / team::dot(scratch, turn, r0, v);
      const Real s_norm2 = scratch.reduce(n, turn, [&](Eigen::Index first, Eigen::Index last) {
        const Eigen::Index len = last - first;
        s.segment(first, len) -= alpha * v.segment(first, len);
        return s.segment(first, len).squaredNorm();
      });
      if (s_norm2 <= target2) {  // converged half way: x += alpha y
#pragma omp for schedule(static) nowait
        for (Eigen::Index i = 0; i < n; ++i) x[i] += alpha * y[i];
        isph::barrier();
        rn2 = s_norm2;
        break;
      }
      M.apply(s, z);
      team::multiply(K, z, t);
      const Real tt = team::dot(scratch, turn, t, t);
      omega = tt > 0 ? team::dot(scratch, turn, t, s) / tt : 0.0;
      rn2 = scratch.reduce(n, turn, [&](Eigen::Index first, Eigen::Index last) {
        const Eigen::Index len = last - first;
        x.segment(first, len) += alpha * y.segment(first, len) + omega * z.segment(first, len);
        r.segment(first, len) -= omega * t.segment(first, len);  // r is s
        return r.segment(first, len).squaredNorm();
      });
      if (omega == 0.0) break;  // stagnation
      // book: end bicgstab_iteration
    }
    // The true residual, not the recurrence's.
    team::residual(K, x, b, r);
    const Real true2 = team::dot(scratch, turn, r, r);
#pragma omp single nowait  // read after the region's join
    {
      iterations = k;
      b_norm2 = bn2;
      r_norm2 = true2;
    }
  });
  return krylov_report(iterations, b_norm2, r_norm2, tol);
}

/// The small least-squares problem of restarted GMRES [Saad2003, Sec. 6.5.3],
/// which every thread of a team repeats: the Hessenberg matrix H, (m + 1) x m,
/// reduced to upper triangular by Givens rotations as its columns come, and
/// the rotated right-hand side g, whose last entry is the residual norm.
struct GmresLeastSquares {
  std::size_t m;
  std::vector<Real> H, g, cs, sn, y;
  explicit GmresLeastSquares(std::size_t basis)
      : m(basis), H((basis + 1) * basis, 0.0), g(basis + 1, 0.0), cs(basis, 0.0), sn(basis, 0.0), y(basis, 0.0) {}
  Real& h(std::size_t i, std::size_t j) { return H[i * m + j]; }
  /// A new cycle from a residual of norm beta: g = beta e1.
  void start(Real beta) {
    std::fill(g.begin(), g.end(), 0.0);
    g[0] = beta;
  }
  /// Column j (filled by the Arnoldi step): the earlier rotations applied,
  /// then the one that zeroes h(j + 1, j). Returns |g[j + 1]|, the residual
  /// norm after j + 1 iterations of the cycle.
  Real rotate(std::size_t j) {
    for (std::size_t i = 0; i < j; ++i) {
      const Real t = cs[i] * h(i, j) + sn[i] * h(i + 1, j);
      h(i + 1, j) = -sn[i] * h(i, j) + cs[i] * h(i + 1, j);
      h(i, j) = t;
    }
    const Real d = std::hypot(h(j, j), h(j + 1, j));
    cs[j] = d > 0 ? h(j, j) / d : 1.0;
    sn[j] = d > 0 ? h(j + 1, j) / d : 0.0;
    h(j, j) = d;
    h(j + 1, j) = 0;
    g[j + 1] = -sn[j] * g[j];
    g[j] *= cs[j];
    return std::abs(g[j + 1]);
  }
  /// y = H^{-1} g over the first j columns (back substitution).
  void solve(std::size_t j) {
    for (std::size_t r = j; r-- > 0;) {
      Real t = g[r];
      for (std::size_t c = r + 1; c < j; ++c) t -= h(r, c) * y[c];
      y[r] = h(r, r) != 0 ? t / h(r, r) : 0.0;
    }
  }
};

/// The work vectors of gmres: the Krylov basis V (restart + 1 vectors), the
/// Arnoldi vector w and one preconditioned direction z, kept between solves.
struct GmresWorkspace {
  std::vector<team::Vector> v;
  team::Vector w, z;
  team::DotScratch scratch;
  ThreadChoice chooser;
};

/// Solve K x = b to |b - K x| <= tol |b| from the guess in x by restarted
/// GMRES with right preconditioning [Saad2003, Alg. 9.5]: x = x0 + M^{-1} V y
/// with y minimising |beta e1 - H y| (Givens rotations, updated per
/// iteration, give that residual without forming x). One product with K and
/// one application of M per iteration, where BiCGSTAB needs two of each, and
/// one more application of M per restart cycle, to form x; the price is the
/// modified Gram-Schmidt against the basis, O(j n) at iteration j, and
/// restart + 3 vectors of memory. Deterministic at any thread count: every
/// thread gets the same dot products and repeats the small dense algebra.
template <class Preconditioner>
KrylovReport gmres(const team::Matrix& K, const team::Vector& b, team::Vector& x,
                   const Preconditioner& M, Real tol, int max_iterations, int restart,
                   GmresWorkspace& work) {
  const Eigen::Index n = K.rows();
  const auto m = static_cast<std::size_t>(std::max(1, restart));
  if (work.v.size() != m + 1) work.v.assign(m + 1, team::Vector());
  for (auto& v : work.v) v.resize(n);
  work.w.resize(n);
  work.z.resize(n);
  team::DotScratch& scratch = work.scratch;
  scratch.reserve(n);
  Real b_norm2 = 0, r_norm2 = 0;
  int iterations = 0;
  run_on_team_or_alone(work.chooser, n, iterations, [&] {
    int turn = 0;
    GmresLeastSquares ls(m);
    const Real bn2 = team::dot(scratch, turn, b, b);
    const Real target = tol * std::sqrt(bn2);
    int k = 0;
    team::Vector& v0 = work.v[0];
    team::residual(K, x, b, v0);
    Real beta = std::sqrt(team::dot(scratch, turn, v0, v0));
    while (beta > target && k < max_iterations && bn2 > 0) {
      const Real inv_beta = 1.0 / beta;
      team::for_ranges(n, [&](Eigen::Index i, Eigen::Index len) { v0.segment(i, len) *= inv_beta; });
      ls.start(beta);
      std::size_t j = 0;
      // book: gmres_arnoldi
      for (; j < m && k < max_iterations; ++j) {
        ++k;
        M.apply(work.v[j], work.z);
        // w = K z and modified Gram-Schmidt against the basis, each pass over
        // the blocks fused with the dot product that follows it (the product
        // with the first basis vector, each subtraction of a basis vector
        // with the product against the next, the last with w . w, its norm):
        // one pass and one barrier each, where two would give the same bits
        // (each block's dot is taken of the same values, by the expression
        // of team::dot).
        Real hij = team::multiply_and_dot(scratch, turn, K, work.z, work.w, work.v[0]);
        for (std::size_t i = 0; i <= j; ++i) {
          ls.h(i, j) = hij;
          const team::Vector& vi = work.v[i];
          const team::Vector& next = i < j ? work.v[i + 1] : work.w;
          const Real coefficient = hij;
          hij = scratch.reduce(n, turn, [&](Eigen::Index a, Eigen::Index last) {
            const Eigen::Index len = last - a;
            work.w.segment(a, len) -= coefficient * vi.segment(a, len);
            return work.w.segment(a, len).dot(next.segment(a, len));
          });
        }
        const Real hn = std::sqrt(hij);  // the last pass's product: w . w
        ls.h(j + 1, j) = hn;
        if (hn > 0) {
          const Real inv = 1.0 / hn;
          team::for_ranges(n, [&](Eigen::Index a, Eigen::Index len) {
            work.v[j + 1].segment(a, len) = inv * work.w.segment(a, len);
          });
        }
        if (ls.rotate(j) <= target || hn == 0) {
          ++j;
          break;
        }
      }
      // book: end gmres_arnoldi
      // y = H^{-1} g (upper triangular, j x j), x += M^{-1} (V y)
      ls.solve(j);
      if (j > 0) {
        const std::vector<Real>& y = ls.y;
        team::for_ranges(n, [&](Eigen::Index a, Eigen::Index len) {
          work.w.segment(a, len) = y[0] * work.v[0].segment(a, len);
          for (std::size_t c = 1; c < j; ++c) work.w.segment(a, len) += y[c] * work.v[c].segment(a, len);
        });
        M.apply(work.w, work.z);
        team::for_ranges(n, [&](Eigen::Index a, Eigen::Index len) { x.segment(a, len) += work.z.segment(a, len); });
      }
      team::residual(K, x, b, v0);  // the true residual starts the next cycle
      beta = std::sqrt(team::dot(scratch, turn, v0, v0));
      // If the rotations said converged but the true residual did not follow
      // (round-off), the loop restarts from the true residual.
    }
    const Real true2 = beta * beta;
#pragma omp single nowait  // read after the region's join
    {
      iterations = k;
      b_norm2 = bn2;
      r_norm2 = true2;
    }
  });
  return krylov_report(iterations, b_norm2, r_norm2, tol);
}

/// The same with work vectors of its own (tests, benchmarks).
template <class Preconditioner>
KrylovReport bicgstab(const team::Matrix& K, const team::Vector& b, team::Vector& x,
                      const Preconditioner& M, Real tol, int max_iterations) {
  BicgstabWorkspace work;
  return bicgstab(K, b, x, M, tol, max_iterations, work);
}

}  // namespace isph
