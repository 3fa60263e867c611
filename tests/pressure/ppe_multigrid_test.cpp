// Tests of src/isph/pressure/ppe_multigrid.hpp and src/isph/pressure/ppe_krylov.hpp: the
// multigrid-preconditioned BiCGSTAB of the PPE against the Jacobi one, on the
// suite's own matrices (the still tank of §6.1's size and finer).
#include "isph/pressure/ppe_multigrid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <omp.h>
#include <string>
#include <vector>

#include "isph/boundaries/geometry.hpp"
#include "isph/pressure/ppe_krylov.hpp"
#include "isph/projections/projection_divergence_free.hpp"
#include "isph/projections/step_workspace.hpp"

namespace isph {
namespace {

// The PPE of a still tank (width x depth) at spacing dx, first step of
// projection 1 from rest (V* = g dt): the matrix K = -A and b, as
// PressurePoissonSolver::solve sees them.
struct TankPpe {
  team::Matrix K;
  team::Vector b;
  explicit TankPpe(Real dx, Real width = 0.15, Real depth = 0.15) {
    IsphParameters p;
    p.dx = dx;
    p.time.dt_fixed = 1e-3 * dx / 0.0035;
    const LatticeGeometry g = tank_geometry(width, depth, depth + 0.05, dx);
    ParticleSet s;
    const BoundaryMap map = lay_particles(g, p.fluid, s);
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.kind[i] == ParticleKind::Fluid) s.vy[i] = p.fluid.g.y * p.time.dt_fixed;
    }
    StepWorkspace ws(p, s, map);
    ws.search_and_density();
    ws.flag_free_surface();
    DivergenceFreeProjection::build_source(ws, p.time.dt_fixed);
    (void)ws.solve_pressure();
    K = ws.ppe().matrix();
    b.resize(K.rows());
    for (Eigen::Index r = 0; r < K.rows(); ++r) {
      b[r] = -ws.source()[ws.ppe().particle_of()[static_cast<std::size_t>(r)]];
    }
  }
};

KrylovReport solve_jacobi(const TankPpe& t, team::Vector& x, Real tol) {
  JacobiPreconditioner jacobi;
  jacobi.setup(t.K);
  x = team::Vector::Zero(t.K.rows());
  return bicgstab(t.K, t.b, x, jacobi, tol, 5000);
}

KrylovReport solve_amg(const TankPpe& t, team::Vector& x, Real tol) {
  SmoothedAggregationAmg amg;
  amg.setup(t.K);
  x = team::Vector::Zero(t.K.rows());
  return bicgstab(t.K, t.b, x, amg, tol, 5000);
}

KrylovReport solve_amg_gmres(const TankPpe& t, team::Vector& x, Real tol, int restart = 20,
                             int max_iterations = 5000) {
  SmoothedAggregationAmg amg;
  amg.setup(t.K);
  x = team::Vector::Zero(t.K.rows());
  GmresWorkspace work;
  return gmres(t.K, t.b, x, amg, tol, max_iterations, restart, work);
}

// Solves the tank of dx = 1 mm (large enough for the solve to run as a team
// of two) to 1e-8 at one and at two threads and expects the same iterations,
// residual and solution bit for bit.
template <class Solve>
void expect_same_bits_at_one_and_two_threads(Solve&& solve) {
  const TankPpe t(0.001);
  ASSERT_GE(t.K.rows(), kTeamSolveMinRows);
  team::Vector x1, x2;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const KrylovReport r1 = solve(t, x1, 1e-8);
  omp_set_num_threads(2);
  const KrylovReport r2 = solve(t, x2, 1e-8);
  omp_set_num_threads(threads);
  EXPECT_EQ(r1.iterations, r2.iterations);
  EXPECT_EQ(r1.residual, r2.residual);
  for (Eigen::Index i = 0; i < x1.size(); ++i) ASSERT_EQ(x1[i], x2[i]) << "unknown " << i;
}

// Property: both preconditioners solve the same system, so their solutions
// agree. At a true relative residual of 1e-10 each, the errors are at most
// cond(K) x 1e-10 relative, and cond(K) of this tank is about 350
// (research/code-review.md, T3): 1e-6 of the largest pressure is a bound
// with a margin of 30.
TEST(Multigrid, AgreesWithJacobiOnTheTankPpeSec4) {
  const TankPpe t(0.0035);
  team::Vector xj, xa;
  const KrylovReport rj = solve_jacobi(t, xj, 1e-10);
  const KrylovReport ra = solve_amg(t, xa, 1e-10);
  ASSERT_TRUE(rj.converged);
  ASSERT_TRUE(ra.converged);
  EXPECT_LE(ra.residual, 1e-10);  // the true residual, computed after the solve
  const Real scale = xj.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 100.0);  // a tank 0.15 m deep: about 1.4 kPa at the bed
  EXPECT_LE((xj - xa).cwiseAbs().maxCoeff(), 1e-6 * scale);
  // and it takes far fewer iterations (measured 72 against 6 at 1e-6):
  EXPECT_LT(3 * ra.iterations, rj.iterations);
}

// Property: multigrid's iteration count does not grow with the resolution
// where Jacobi's does. From dx = 3.5 mm to dx/2 (four times the unknowns):
// Jacobi's count grows like the number of particle layers, x2 (measured
// 72 -> 141 at 1e-6), so we require > 1.5 of it, which shows this tank is a
// fair test; the multigrid count may grow by at most 1.5x (measured 6 -> 7).
TEST(Multigrid, IterationsNearlyIndependentOfResolutionSec4) {
  const TankPpe coarse(0.0035), fine(0.00175);
  team::Vector x;
  const int jc = solve_jacobi(coarse, x, 1e-6).iterations;
  const int jf = solve_jacobi(fine, x, 1e-6).iterations;
  const KrylovReport ac = solve_amg(coarse, x, 1e-6);
  const KrylovReport af = solve_amg(fine, x, 1e-6);
  ASSERT_TRUE(ac.converged && af.converged);
  EXPECT_GT(static_cast<double>(jf), 1.5 * jc);
  EXPECT_LE(static_cast<double>(af.iterations), 1.5 * ac.iterations);
}

// Property: the hierarchy coarsens (several levels, fewer unknowns on each)
// without filling in: the operator complexity of smoothed aggregation in 2-D
// is about 1.3-1.5 untruncated (measured 1.31-1.37) and 1.2 with the
// truncation of step 3 (measured 1.18-1.20); 2 would mean the aggregates
// have collapsed to pairs or the coarse operators have filled in.
TEST(Multigrid, HierarchyCoarsensWithoutFillSec4) {
  const TankPpe t(0.00175);
  SmoothedAggregationAmg amg;
  amg.setup(t.K);
  EXPECT_GE(amg.levels(), 3);
  EXPECT_GT(amg.operator_complexity(), 1.0);
  EXPECT_LT(amg.operator_complexity(), 2.0);
}

// Property: the smoother's weight is read by every cycle, not fixed at the
// set-up (poisson_solver.cpp sets it before each solve, so that a resumed
// run, whose hierarchy comes from a checkpoint, smooths with the scene's
// weight): a weight set after the set-up changes the next cycle, and
// setting the first one back gives its bits again.
TEST(Multigrid, SmootherWeightTakesEffectAtTheNextCycle) {
  const TankPpe t(0.0035);
  SmoothedAggregationAmg amg;
  amg.setup(t.K);
  ASSERT_EQ(amg.parameters().jacobi_weight, 1.0);
  team::Vector z1(t.K.rows()), z2(t.K.rows()), z3(t.K.rows());
  amg.apply(t.b, z1);
  SmoothedAggregationAmg::Parameters p = amg.parameters();
  p.jacobi_weight = 2.0 / 3.0;
  amg.set_parameters(p);
  amg.apply(t.b, z2);
  EXPECT_GT((z2 - z1).norm(), 1e-3 * z1.norm());  // a different cycle (measured 6.9e-3 of |z1|)
  RecordProperty("relative_change", std::to_string((z2 - z1).norm() / z1.norm()));
  p.jacobi_weight = 1.0;
  amg.set_parameters(p);
  amg.apply(t.b, z3);
  for (Eigen::Index i = 0; i < z1.size(); ++i) ASSERT_EQ(z3[i], z1[i]) << "row " << i;
}

// Property: the solve is the same bit for bit at one and two threads (the
// dot products are summed over fixed blocks, team_linear_algebra.hpp). The
// tank is large enough for the solve to run as a team of two.
TEST(Multigrid, SameBitsAtOneAndTwoThreads) {
  expect_same_bits_at_one_and_two_threads(solve_amg);
}

// Property: a solve that cannot reach its tolerance in the iterations given
// says so (converged false, the true residual above the tolerance) instead
// of returning a partial answer as a solution.
TEST(Multigrid, IterationLimitIsReportedSec4) {
  const TankPpe t(0.0035);
  SmoothedAggregationAmg amg;
  amg.setup(t.K);
  team::Vector x = team::Vector::Zero(t.K.rows());
  const KrylovReport r = bicgstab(t.K, t.b, x, amg, 1e-14, 1);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.residual, 1e-14);
  EXPECT_EQ(r.iterations, 1);
}


// Property: GMRES solves the system BiCGSTAB solves (the same bound as the
// Jacobi agreement above: cond(K) ~ 350 times 1e-10 each, with a margin of
// 30), its reported residual is the true one, and it takes fewer
// preconditioner applications (one an iteration against BiCGSTAB's two:
// measured 16 against 2 x 9 at 1e-10 on this tank), which is its reason to be.
TEST(Gmres, AgreesWithBicgstabOnTheTankPpeSec4) {
  const TankPpe t(0.0035);
  team::Vector xb, xg;
  const KrylovReport rb = solve_amg(t, xb, 1e-10);
  const KrylovReport rg = solve_amg_gmres(t, xg, 1e-10);
  ASSERT_TRUE(rb.converged);
  ASSERT_TRUE(rg.converged);
  EXPECT_LE(rg.residual, 1e-10);
  const team::Vector r = t.b - t.K * xg;
  EXPECT_NEAR(r.norm() / t.b.norm(), rg.residual, 1e-3 * rg.residual);
  const Real scale = xb.cwiseAbs().maxCoeff();
  EXPECT_LE((xb - xg).cwiseAbs().maxCoeff(), 1e-6 * scale);
  EXPECT_LE(rg.iterations, 2 * rb.iterations);
}

// Property: a restart keeps the iterate and goes on from the true residual,
// so a basis of two vectors still converges (restarted GMRES on this
// M-matrix does not stagnate; it only needs more iterations: measured 15
// against 13 at 1e-8), and the limit
// of iterations counts across restarts.
TEST(Gmres, RestartsConvergeAndCountAcrossRestartsSec4) {
  const TankPpe t(0.0035);
  team::Vector x_full, x_short, x_limited;
  const KrylovReport full = solve_amg_gmres(t, x_full, 1e-8);
  const KrylovReport short_basis = solve_amg_gmres(t, x_short, 1e-8, 2);
  ASSERT_TRUE(full.converged);
  ASSERT_TRUE(short_basis.converged);
  EXPECT_GE(short_basis.iterations, full.iterations);
  const KrylovReport limited = solve_amg_gmres(t, x_limited, 1e-14, 2, 5);
  EXPECT_FALSE(limited.converged);
  EXPECT_EQ(limited.iterations, 5);
  EXPECT_GT(limited.residual, 1e-14);
}

// Property: GMRES is the same bit for bit at one and two threads (the team's
// block dot products; every thread repeats the small dense algebra).
TEST(Gmres, SameBitsAtOneAndTwoThreads) {
  expect_same_bits_at_one_and_two_threads(
      [](const TankPpe& t, team::Vector& x, Real tol) { return solve_amg_gmres(t, x, tol); });
}
// Restarted GMRES as ppe_krylov.hpp's gmres, with none of its passes fused:
// w = K z, then each dot product of the modified Gram-Schmidt taken after
// the subtraction before it, each by team::dot, each subtraction over the
// whole vector. On one thread (no parallel region).
KrylovReport unfused_gmres(const team::Matrix& K, const team::Vector& b, team::Vector& x,
                           const SmoothedAggregationAmg& M, Real tol, int max_iterations, std::size_t m) {
  const Eigen::Index n = K.rows();
  std::vector<team::Vector> v(m + 1, team::Vector(n));
  team::Vector w(n), z(n);
  team::DotScratch scratch;
  scratch.reserve(n);
  int turn = 0;
  GmresLeastSquares ls(m);  // the dense algebra is gmres's own: only the passes differ
  const Real bn2 = team::dot(scratch, turn, b, b);
  const Real target = tol * std::sqrt(bn2);
  int k = 0;
  team::residual(K, x, b, v[0]);
  Real beta = std::sqrt(team::dot(scratch, turn, v[0], v[0]));
  while (beta > target && k < max_iterations && bn2 > 0) {
    v[0] *= 1.0 / beta;
    ls.start(beta);
    std::size_t j = 0;
    for (; j < m && k < max_iterations; ++j) {
      ++k;
      M.apply(v[j], z);
      team::multiply(K, z, w);
      for (std::size_t i = 0; i <= j; ++i) {
        ls.h(i, j) = team::dot(scratch, turn, w, v[i]);
        w -= ls.h(i, j) * v[i];
      }
      const Real hn = std::sqrt(team::dot(scratch, turn, w, w));
      ls.h(j + 1, j) = hn;
      if (hn > 0) v[j + 1] = (1.0 / hn) * w;
      if (ls.rotate(j) <= target || hn == 0) {
        ++j;
        break;
      }
    }
    ls.solve(j);
    if (j > 0) {
      w = ls.y[0] * v[0];
      for (std::size_t c = 1; c < j; ++c) w += ls.y[c] * v[c];
      M.apply(w, z);
      x += z;
    }
    team::residual(K, x, b, v[0]);
    beta = std::sqrt(team::dot(scratch, turn, v[0], v[0]));
  }
  return krylov_report(k, bn2, beta * beta, tol);
}

// Property: gmres's fused passes (w = K z with its product against the
// first basis vector; each Gram-Schmidt subtraction with the product that
// follows it) give the bits of the unfused GMRES above, as its comment
// claims: the same iterations, residual and solution bit for bit on the
// tank's PPE, with the full basis and with restarts every 3 iterations.
// Bit for bit because the claim is about bits: a fused pass that rounded
// differently would still converge, and only this comparison would see it.
TEST(Gmres, FusedArnoldiHasTheBitsOfTheUnfusedOne) {
  const TankPpe t(0.0035);
  SmoothedAggregationAmg amg;
  amg.setup(t.K);
  for (const int restart : {20, 3}) {
    team::Vector fused = team::Vector::Zero(t.K.rows()), reference = fused;
    GmresWorkspace work;
    const KrylovReport a = gmres(t.K, t.b, fused, amg, 1e-8, 500, restart, work);
    const KrylovReport r = unfused_gmres(t.K, t.b, reference, amg, 1e-8, 500, static_cast<std::size_t>(restart));
    ASSERT_TRUE(a.converged) << "restart " << restart;
    EXPECT_EQ(a.iterations, r.iterations) << "restart " << restart;
    EXPECT_EQ(a.residual, r.residual) << "restart " << restart;
    EXPECT_TRUE(fused == reference) << "restart " << restart << ": largest difference "
                                    << (fused - reference).cwiseAbs().maxCoeff();
  }
}

// Below kTeamSolveMinRows a solver's first two solves run alone and its
// third on the team (the choice's probe, isph/sph/thread_choice.hpp): the
// tank of dx = 3.5 mm (2.3e3 unknowns, between kTeamMinRows and
// kTeamSolveMinRows) solved three times from the same guess with one
// workspace at 2 threads (the multigrid set up at 2 threads, so that its
// restriction has the team's plan) must give the same iterations, residual
// and solution bit for bit, for both Krylov methods: the choice may follow
// the load only because it moves no bit.
TEST(Multigrid, TheMeasuredChoiceOfThreadsMovesNoBit) {
  if (thread_choice_fixed()) GTEST_SKIP() << "ISPH_THREAD_CHOICE=fixed in the environment";
  const TankPpe t(0.0035);
  ASSERT_GE(t.K.rows(), kTeamMinRows);
  ASSERT_LT(t.K.rows(), kTeamSolveMinRows);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
  SmoothedAggregationAmg amg;
  amg.setup(t.K);
  GmresWorkspace gmres_work;
  BicgstabWorkspace bicgstab_work;
  team::Vector x[6];
  KrylovReport r[6];
  for (int k = 0; k < 6; ++k) {
    x[k] = team::Vector::Zero(t.K.rows());
    r[k] = k < 3 ? gmres(t.K, t.b, x[k], amg, 1e-8, 500, 20, gmres_work)
                 : bicgstab(t.K, t.b, x[k], amg, 1e-8, 500, bicgstab_work);
  }
  omp_set_num_threads(threads);
  EXPECT_EQ(gmres_work.chooser.pieces(), 3);
  EXPECT_EQ(gmres_work.chooser.pieces_on_all_threads(), 1);  // the third solve, on the team
  EXPECT_EQ(bicgstab_work.chooser.pieces_on_all_threads(), 1);
  for (int k : {0, 3}) {  // the first solve of each method (alone) against its third (the team)
    EXPECT_TRUE(r[k].converged);
    EXPECT_EQ(r[k].iterations, r[k + 2].iterations);
    EXPECT_EQ(r[k].residual, r[k + 2].residual);
    for (Eigen::Index i = 0; i < x[k].size(); ++i) ASSERT_EQ(x[k][i], x[k + 2][i]) << "solve " << k << ", unknown " << i;
  }
}

// Property: step 3's truncation drops from each row of P exactly the entries
// below 0.1 of the row's largest and scales the others to the row's sum, so
// that P carries a constant as the untruncated P does. Checked row by row
// against the untruncated P of the same K (the aggregates are the same: they
// depend on K alone), to 1e-14 of the row's largest entry: the test sums and
// scales in the order of the code, the tolerance only leaves the order free.
// The truncated hierarchy must be lighter and still converge (measured at
// dx = 1.75 mm: 47269 entries of P cut to 18600, operator complexity 1.345
// to 1.189, 10 BiCGSTAB iterations to 1e-8): at most 0.6 of the entries.
TEST(Multigrid, TruncatedProlongationKeepsItsLargeEntriesAndRowSumsSec4) {
  const TankPpe t(0.00175);
  SmoothedAggregationAmg::Parameters untruncated;
  untruncated.truncation = 0;
  SmoothedAggregationAmg full(untruncated), cut;
  ASSERT_EQ(cut.parameters().truncation, 0.1);  // the default
  full.setup(t.K);
  cut.setup(t.K);
  const team::Matrix P = full.hierarchy().prolongations[0];
  const team::Matrix Q = cut.hierarchy().prolongations[0];
  ASSERT_EQ(P.rows(), Q.rows());
  ASSERT_EQ(P.cols(), Q.cols());
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    Real largest = 0, total = 0, kept = 0;
    for (team::Matrix::InnerIterator it(P, i); it; ++it) {
      largest = std::max(largest, std::abs(it.value()));
      total += it.value();
    }
    for (team::Matrix::InnerIterator it(P, i); it; ++it) {
      if (std::abs(it.value()) >= 0.1 * largest) kept += it.value();
    }
    team::Matrix::InnerIterator q(Q, i);
    Real row_sum = 0;
    for (team::Matrix::InnerIterator it(P, i); it; ++it) {
      if (std::abs(it.value()) < 0.1 * largest) continue;
      ASSERT_TRUE(q) << "row " << i << " lost column " << it.col();
      ASSERT_EQ(q.col(), it.col()) << "row " << i;
      EXPECT_NEAR(q.value(), it.value() * total / kept, 1e-14 * largest) << "row " << i;
      row_sum += q.value();
      ++q;
    }
    EXPECT_FALSE(q) << "row " << i << " has a column the untruncated row drops";
    EXPECT_NEAR(row_sum, total, 1e-14 * largest) << "row " << i;
  }
  EXPECT_LT(static_cast<double>(Q.nonZeros()), 0.6 * static_cast<double>(P.nonZeros()));
  EXPECT_LT(cut.operator_complexity(), full.operator_complexity());
  team::Vector x = team::Vector::Zero(t.K.rows());
  const KrylovReport k = bicgstab(t.K, t.b, x, cut, 1e-8, 5000);
  EXPECT_TRUE(k.converged);
}

// A small matrix written out entry by entry, for the hand-derived cases below.
team::Matrix hand_built(int n, const std::vector<Eigen::Triplet<Real>>& entries) {
  team::Matrix K(n, n);
  K.setFromTriplets(entries.begin(), entries.end());
  return K;
}
// The defaults, but coarsened down to one row (they stop at 64): a matrix
// of a few rows then gets a coarse level at all.
SmoothedAggregationAmg::Parameters coarsening_to_one_row() {
  SmoothedAggregationAmg::Parameters p;
  p.coarse_size = 1;
  return p;
}

// Regression: an aggregate whose column of P the truncation empties. Node 0
// is coupled to node 1 too weakly to be strong (|k_01| = 1 below
// 0.08 sqrt(3 * 60) = 1.07), so pass 1 gives it an aggregate of its own;
// nodes 1 and 2 make the other. Gershgorin's bound is 4/3 (rows 0 and 1),
// so omega = 1 and node 0's own entry of P, 1 - omega k_00 / k_00, is 0,
// dropped; row 1's entry for node 0's aggregate, omega / 60, is below 0.1
// times that row's largest (19/60), dropped too. Column 0 of P is then
// empty and the coarse operator's row 0 with it: the dam break with the
// relaxed density term met this on a coarse level at step 205 and stopped
// with "a non-positive diagonal entry". The set-up must drop the column and
// solve with what is left.
TEST(Multigrid, AnAggregateTheTruncationEmptiesIsDroppedSec4) {
  const team::Matrix K = hand_built(3, {{0, 0, 3.0}, {0, 1, -1.0}, {1, 0, -1.0}, {1, 1, 60.0}, {1, 2, -19.0},
                                        {2, 1, -19.0}, {2, 2, 60.0}});
  SmoothedAggregationAmg amg(coarsening_to_one_row());
  ASSERT_NO_THROW(amg.setup(K));
  const SmoothedAggregationAmg::Hierarchy h = amg.hierarchy();
  ASSERT_EQ(h.prolongations.size(), 1u);
  const team::Matrix& P = h.prolongations[0];
  ASSERT_EQ(P.cols(), 1) << "the emptied aggregate is still a column";
  // What is left is the column of the aggregate {1, 2}: every row has it.
  for (Eigen::Index i = 0; i < 3; ++i) EXPECT_GT(P.coeff(i, 0), 0.0) << "row " << i;
  const team::Matrix expected = team::Matrix(team::Matrix(P.transpose()) * K) * P;
  ASSERT_EQ(h.coarse_operators[0].rows(), 1);
  EXPECT_NEAR(h.coarse_operators[0].coeff(0, 0), expected.coeff(0, 0), 1e-14 * expected.coeff(0, 0));
  // The cycle is a fixed non-singular map (K's leading minors are 3, 179,
  // 9657), so GMRES with it, not restarted before 3 iterations, reaches the
  // solution of 3 unknowns in at most 3 iterations in exact arithmetic; 10
  // leave room for round-off. The answer is K's own (a dense LU): a
  // relative residual of 1e-13 bounds the relative error by the condition
  // number (about 27 here: eigenvalues 2.98 to 79) times 1e-13, so 5e-12.
  const team::Vector b = team::Vector::Ones(3);
  team::Vector x = team::Vector::Zero(3);
  GmresWorkspace work;
  const KrylovReport k = gmres(K, b, x, amg, 1e-13, 10, 5, work);
  EXPECT_TRUE(k.converged);
  const team::Vector exact = Eigen::MatrixXd(K).lu().solve(b);
  EXPECT_LE((x - exact).norm(), 5e-12 * exact.norm());
}

// The same case in the middle of the numbering, beside aggregates of two
// nodes: {0, 1} and {3, 4} are strongly coupled pairs (|k_01| = 19 >= 0.08 *
// 60), node 2 is coupled to 1 and 3 too weakly to join them (0.5 below
// 0.08 sqrt(3 * 60) = 1.07) and makes the aggregate of its own in the
// middle. Row 2 sets Gershgorin's bound, (3 + 0.5 + 0.5) / 3 = 4/3, above
// the pairs' rows (79.5/60), so again omega = 1 and node 2's own entry is
// 0; rows 1 and 3 give its aggregate omega 0.5/60, below a tenth of their
// 19/60. Column 1 empties; column 2 must become column 1, and every row
// keep its entries: row 2 has 1/6 in both columns (0.5/3 each, nothing
// dropped from them, so nothing rescaled).
TEST(Multigrid, AMiddleAggregateTheTruncationEmptiesIsDroppedAndTheRestRenumberedSec4) {
  const team::Matrix K =
      hand_built(5, {{0, 0, 60.0}, {0, 1, -19.0}, {1, 0, -19.0}, {1, 1, 60.0}, {1, 2, -0.5}, {2, 1, -0.5},
                     {2, 2, 3.0}, {2, 3, -0.5}, {3, 2, -0.5}, {3, 3, 60.0}, {3, 4, -19.0}, {4, 3, -19.0},
                     {4, 4, 60.0}});
  SmoothedAggregationAmg amg(coarsening_to_one_row());
  ASSERT_NO_THROW(amg.setup(K));
  const SmoothedAggregationAmg::Hierarchy h = amg.hierarchy();
  ASSERT_EQ(h.prolongations.size(), 1u);
  const team::Matrix& P = h.prolongations[0];
  ASSERT_EQ(P.cols(), 2) << "the emptied middle aggregate is still a column";
  // The columns of each row after the renumbering: {0, 1} -> 0, {3, 4} -> 1.
  const std::vector<std::vector<int>> columns{{0}, {0}, {0, 1}, {1}, {1}};
  for (int i = 0; i < 5; ++i) {
    std::vector<int> got;
    for (team::Matrix::InnerIterator it(P, i); it; ++it) got.push_back(static_cast<int>(it.col()));
    EXPECT_EQ(got, columns[static_cast<std::size_t>(i)]) << "row " << i;
  }
  // 0.5/3 computed as omega (1/3) 0.5 in double: a few ulps of 1/6.
  EXPECT_NEAR(P.coeff(2, 0), 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(P.coeff(2, 1), 1.0 / 6.0, 1e-15);
  const team::Matrix expected = team::Matrix(team::Matrix(P.transpose()) * K) * P;
  const team::Matrix& Kc = h.coarse_operators[0];
  ASSERT_EQ(Kc.rows(), 2);
  // Eigen sums each entry of P^T K P in another order than the set-up's
  // fused product: a few ulps of the largest, of terms of one sign or two.
  const Real scale = expected.coeffs().cwiseAbs().maxCoeff();
  EXPECT_LE(team::Matrix(Kc - expected).coeffs().cwiseAbs().maxCoeff(), 1e-14 * scale);
}

// Property: the coarse operator of a set-up is the Galerkin product P^T K P
// of step 4, formed here by Eigen's own sparse products: the same pattern
// and the same values but for round-off. The fused product sums each entry
// in its own order (R's row, then K's, then P's), Eigen in another, so the
// entries agree to a few ulps of the largest |k_ij| times the ~100 terms
// of an entry: 1e-12 of max |K_c| holds that with a margin of some 50.
TEST(Multigrid, CoarseOperatorIsTheGalerkinProductSec4) {
  const TankPpe t(0.0035);
  SmoothedAggregationAmg amg;
  amg.setup(t.K);
  const SmoothedAggregationAmg::Hierarchy h = amg.hierarchy();
  ASSERT_GE(h.coarse_operators.size(), 2u);
  const team::Matrix* fine = &t.K;
  for (std::size_t l = 0; l < h.coarse_operators.size(); ++l) {
    const team::Matrix& P = h.prolongations[l];
    const team::Matrix R = P.transpose();
    const team::Matrix expected = team::Matrix(R * (*fine)) * P;
    const team::Matrix& got = h.coarse_operators[l];
    ASSERT_EQ(got.rows(), expected.rows());
    const Real scale = expected.coeffs().cwiseAbs().maxCoeff();
    EXPECT_LE((team::Matrix(got - expected)).coeffs().cwiseAbs().maxCoeff(), 1e-12 * scale) << "level " << l;
    fine = &got;
  }
}

// Property: the restriction P^T r computed from P's rows (no R stored) is
// the product with R = P^T stored, bit for bit: on one thread, on a team of
// two with its plan (the columns two threads' rows share summed after, in
// row order), and on a team whose plan was made for another size (then one
// thread of the team computes it all). The tank is fine enough for the
// plan to have shared columns and owned ones.
TEST(Multigrid, RestrictionFromTheProlongationsRowsIsTheTransposesBits) {
  const TankPpe t(0.001);
  SmoothedAggregationAmg amg;
  amg.setup(t.K);
  const team::Matrix P = amg.hierarchy().prolongations.front();
  const team::Matrix R = P.transpose();
  team::Vector r(P.rows());
  for (Eigen::Index i = 0; i < r.size(); ++i) r[i] = std::sin(0.37 * static_cast<Real>(i)) + 1e-3 * t.b[i];
  team::Vector expected(P.cols());
  team::multiply(R, r, expected);  // outside a parallel region: one thread
  const team::TransposePlan two = team::transpose_plan(P, 2), three = team::transpose_plan(P, 3);
  const auto shared = static_cast<long>(std::count(two.shared.begin(), two.shared.end(), 1));
  EXPECT_GT(shared, 0);
  EXPECT_LT(shared, P.cols() / 10);
  team::Vector serial(P.cols()), team_of_two(P.cols()), wrong_plan(P.cols());
  team::multiply_transpose(P, two, r, serial);
#pragma omp parallel num_threads(2)
  {
    team::multiply_transpose(P, two, r, team_of_two);
    team::multiply_transpose(P, three, r, wrong_plan);
  }
  for (Eigen::Index c = 0; c < P.cols(); ++c) {
    ASSERT_EQ(serial[c], expected[c]) << "coarse row " << c;
    ASSERT_EQ(team_of_two[c], expected[c]) << "coarse row " << c;
    ASSERT_EQ(wrong_plan[c], expected[c]) << "coarse row " << c;
  }
}

// Property: the team's products (multiply, multiply_add, residual,
// multiply_and_dot), which sum two rows side by side, give every row the
// bits of one row summed alone, entry by entry in its order (the reference
// below, written out here). Matrices of an odd and an even number of rows,
// rows of unequal length (the second of a pair longer, or shorter) and
// empty rows; outside a region, and on teams of 2 and 3.
TEST(TeamProducts, TwoRowsAtOnceHaveTheBitsOfOneRowAtATime) {
  for (const int n : {1, 2, 7, 2048 + 3}) {
    std::vector<Eigen::Triplet<Real>> entries;
    for (int i = 0; i < n; ++i) {
      const int length = i % 5 == 3 ? 0 : 1 + (i * 7) % 23;  // every fifth row empty
      for (int q = 0; q < length; ++q) {
        entries.emplace_back(i, (i + 13 * q) % n, std::sin(0.1 * i + 0.7 * q) + 0.3);
      }
    }
    team::Matrix A(n, n);
    A.setFromTriplets(entries.begin(), entries.end());
    team::Vector x(n), b(n), c(n);
    for (int i = 0; i < n; ++i) {
      x[i] = std::cos(0.37 * i);
      b[i] = 1.0 + std::sin(0.11 * i);
      c[i] = std::sin(1.3 * i);
    }
    team::Vector Ax(n), r_ref(n), y0 = b;
    for (int i = 0; i < n; ++i) {
      Real s = 0, t = b[i];
      for (team::Matrix::InnerIterator it(A, i); it; ++it) {
        s += it.value() * x[it.col()];
        t -= it.value() * x[it.col()];
      }
      Ax[i] = s;
      r_ref[i] = t;
    }
    for (const int threads : {1, 2, 3}) {
      team::Vector y(n), added = y0, r(n), y_dot(n);
      Real d = 0;
      team::DotScratch scratch;
      scratch.reserve(n);
#pragma omp parallel num_threads(threads)
      {
        int turn = 0;
        team::multiply(A, x, y);
        team::multiply_add(A, x, added);
        team::residual(A, x, b, r);
        const Real dd = team::multiply_and_dot(scratch, turn, A, x, y_dot, c);
#pragma omp single
        d = dd;
      }
      for (int i = 0; i < n; ++i) {
        ASSERT_EQ(y[i], Ax[i]) << "multiply, n " << n << ", threads " << threads << ", row " << i;
        ASSERT_EQ(added[i], y0[i] + Ax[i]) << "multiply_add, row " << i;
        ASSERT_EQ(r[i], r_ref[i]) << "residual, row " << i;
        ASSERT_EQ(y_dot[i], Ax[i]) << "multiply_and_dot, row " << i;
      }
      team::DotScratch alone;
      alone.reserve(n);
      int turn = 0;
      EXPECT_EQ(d, team::dot(alone, turn, Ax, c)) << "n " << n << ", threads " << threads;
    }
  }
}

// Property: rows_of_thread cuts the rows into contiguous ranges, in thread
// order, covering every row once, each holding 1/T of the weight (entries
// + 1 a row) to within the weight of one row; more threads than rows give
// empty ranges.
TEST(TeamProducts, RowRangesHoldEqualWeights) {
  std::vector<Eigen::Triplet<Real>> entries;
  const int n = 1001;
  for (int i = 0; i < n; ++i) {
    const int length = i < 700 ? 20 : (i % 3 == 0 ? 0 : 1);  // long rows first, then short and empty ones
    for (int q = 0; q < length; ++q) entries.emplace_back(i, (i + q) % n, 1.0);
  }
  team::Matrix A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  const int* outer = A.outerIndexPtr();
  const long total = static_cast<long>(A.nonZeros()) + n;
  for (const int threads : {1, 2, 3, 7}) {
    int next = 0;
    for (int t = 0; t < threads; ++t) {
      const team::RowRange r = team::rows_of_thread(A, t, threads);
      ASSERT_EQ(r.begin, next) << "threads " << threads << ", t " << t;
      ASSERT_LE(r.begin, r.end);
      const long weight = static_cast<long>(outer[r.end] - outer[r.begin]) + (r.end - r.begin);
      // each of the range's two cuts lies less than one row (at most 20 + 1)
      // past its target, and the targets round down by less than 1
      EXPECT_LE(std::abs(weight - total / threads), 21 + 1) << "threads " << threads << ", t " << t;
      next = r.end;
    }
    EXPECT_EQ(next, n);
  }
  const team::Matrix tiny = A.topLeftCorner(2, 2);
  EXPECT_EQ(team::rows_of_thread(tiny, 4, 5).begin, team::rows_of_thread(tiny, 4, 5).end);
}

// Property: a solver that set up one matrix and then another (a rebuild,
// as every few steps of a run) solves the second on a team of two bit for
// bit as a fresh solver on one thread: nothing of the first set-up (its
// levels, the plans of its restrictions) is left to act on the second.
TEST(Multigrid, ARebuildOnATeamSolvesAsAFreshSetUp) {
  const TankPpe first(0.001), second(0.001, 0.15, 0.14);
  ASSERT_GE(second.K.rows(), kTeamSolveMinRows);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
  SmoothedAggregationAmg rebuilt;
  rebuilt.setup(first.K);
  rebuilt.setup(second.K);
  team::Vector x2 = team::Vector::Zero(second.K.rows());
  const KrylovReport r2 = bicgstab(second.K, second.b, x2, rebuilt, 1e-8, 5000);
  omp_set_num_threads(1);
  team::Vector x1;
  const KrylovReport r1 = solve_amg(second, x1, 1e-8);
  omp_set_num_threads(threads);
  EXPECT_TRUE(r2.converged);
  EXPECT_EQ(r1.iterations, r2.iterations);
  EXPECT_EQ(r1.residual, r2.residual);
  for (Eigen::Index i = 0; i < x1.size(); ++i) ASSERT_EQ(x1[i], x2[i]) << "unknown " << i;
}

// Property: a hierarchy saved and restored into another object (as a
// checkpoint does) preconditions bit for bit as the one that was set up:
// the same cycle output, with the finest level refreshed from a matrix other
// than the one it was built from (the reuse of poisson_solver.cpp). A
// hierarchy that does not fit together is refused.
TEST(Multigrid, RestoredHierarchyCyclesBitIdentically) {
  const TankPpe set_up_from(0.0035), refreshed_with(0.0035, 0.15, 0.14);
  ASSERT_NE(set_up_from.K.rows(), refreshed_with.K.rows());  // rows differ: use one tank for both below
  const team::Matrix& K = set_up_from.K;
  team::Matrix K2 = K;
  for (Eigen::Index k = 0; k < K2.nonZeros(); ++k) K2.valuePtr()[k] *= 1.0 + 1e-3 * static_cast<Real>(k % 7);
  SmoothedAggregationAmg original;
  original.setup(K);
  ASSERT_GE(original.levels(), 3);
  SmoothedAggregationAmg::Hierarchy saved = original.hierarchy();
  EXPECT_EQ(saved.prolongations.size(), static_cast<std::size_t>(original.levels() - 1));
  SmoothedAggregationAmg restored;
  restored.restore(saved);
  EXPECT_EQ(restored.levels(), original.levels());
  original.refresh_finest(K2);
  restored.refresh_finest(K2);
  team::Vector z1(K.rows()), z2(K.rows());
  original.apply(set_up_from.b, z1);
  restored.apply(set_up_from.b, z2);
  EXPECT_EQ(z1, z2);  // every entry, exactly
  EXPECT_GT((z1 - set_up_from.b).norm(), 0.0);  // the cycle did something

  SmoothedAggregationAmg::Hierarchy broken = original.hierarchy();
  broken.coarse_operators.pop_back();
  EXPECT_THROW(restored.restore(broken), std::invalid_argument);
  broken = original.hierarchy();
  broken.fine_rows += 1;
  EXPECT_THROW(restored.restore(broken), std::invalid_argument);
}

}  // namespace
}  // namespace isph
