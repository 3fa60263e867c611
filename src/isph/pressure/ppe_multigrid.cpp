#include "isph/pressure/ppe_multigrid.hpp"

#include "isph/pressure/team_linear_algebra.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace isph {

namespace {

using Matrix = SmoothedAggregationAmg::Matrix;

// Steps 1-2 of the header: the strong neighbours of each row and the greedy
// aggregation of [VanekMandelBrezina1996, §3]. Returns the aggregate of every
// row and sets `count` to the number of aggregates.
std::vector<int> aggregate(const Matrix& K, Real theta, int& count) {
  const auto n = static_cast<int>(K.rows());
  const int* outer = K.outerIndexPtr();
  const int* inner = K.innerIndexPtr();
  const Real* value = K.valuePtr();
  std::vector<Real> diag(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    for (int k = outer[i]; k < outer[i + 1]; ++k) {
      if (inner[k] == i) diag[static_cast<std::size_t>(i)] = value[k];
    }
  }
  // book: strength
  // strong[k]: the entry k = (i, j), j != i, passes |k_ij| >= theta sqrt(k_ii k_jj)
  std::vector<char> strong(static_cast<std::size_t>(outer[n]), 0);
  for (int i = 0; i < n; ++i) {
    for (int k = outer[i]; k < outer[i + 1]; ++k) {
      const int j = inner[k];
      strong[static_cast<std::size_t>(k)] =
          j != i && std::abs(value[k]) >= theta * std::sqrt(diag[static_cast<std::size_t>(i)] *
                                                             diag[static_cast<std::size_t>(j)]);
    }
  }
  // book: end strength
  std::vector<int> agg(static_cast<std::size_t>(n), -1);
  // A row with no coupling at all (a Dirichlet row of the stable numbering,
  // poisson_solver.cpp) belongs to no aggregate: the smoother solves it
  // exactly, and the coarse levels never see it.
  constexpr int kIsolated = -2;
  for (int i = 0; i < n; ++i) {
    if (outer[i + 1] - outer[i] <= 1) agg[static_cast<std::size_t>(i)] = kIsolated;
  }
  count = 0;
  // Pass 1: a row whose strong neighbours are all free starts an aggregate.
  for (int i = 0; i < n; ++i) {
    if (agg[static_cast<std::size_t>(i)] != -1) continue;
    bool free = true;
    for (int k = outer[i]; k < outer[i + 1] && free; ++k) {
      if (strong[static_cast<std::size_t>(k)] && agg[static_cast<std::size_t>(inner[k])] >= 0) free = false;
    }
    if (!free) continue;
    agg[static_cast<std::size_t>(i)] = count;
    for (int k = outer[i]; k < outer[i + 1]; ++k) {
      if (strong[static_cast<std::size_t>(k)]) agg[static_cast<std::size_t>(inner[k])] = count;
    }
    ++count;
  }
  // Pass 2: the rest join the aggregate of their strongest aggregated
  // neighbour (of pass 1 only: no chains).
  std::vector<int> pass1(agg);
  for (int i = 0; i < n; ++i) {
    if (pass1[static_cast<std::size_t>(i)] != -1) continue;
    Real best = 0;
    for (int k = outer[i]; k < outer[i + 1]; ++k) {
      const int a = pass1[static_cast<std::size_t>(inner[k])];
      if (strong[static_cast<std::size_t>(k)] && a >= 0 && std::abs(value[k]) > best) {
        best = std::abs(value[k]);
        agg[static_cast<std::size_t>(i)] = a;
      }
    }
  }
  // Pass 3: what is still free starts aggregates with its free strong neighbours.
  for (int i = 0; i < n; ++i) {
    if (agg[static_cast<std::size_t>(i)] != -1) continue;
    agg[static_cast<std::size_t>(i)] = count;
    for (int k = outer[i]; k < outer[i + 1]; ++k) {
      if (strong[static_cast<std::size_t>(k)] && agg[static_cast<std::size_t>(inner[k])] < 0) {
        agg[static_cast<std::size_t>(inner[k])] = count;
      }
    }
    ++count;
  }
  for (auto& a : agg) a = std::max(a, -1);
  return agg;
}

// Rows of a sparse matrix built in parallel in one pass: each thread takes a
// contiguous range of the n rows and appends each row (its columns sorted)
// to buffers of its own, with the per-thread state make_state() gives; the
// ranges are then copied into the matrix in order, so it is allocated once,
// at its exact size, and is the same at any thread count.
// build(state, i, columns, values) appends row i and returns its length.
template <class MakeState, class BuildRow>
Matrix rows_in_parallel(int n, int cols, MakeState&& make_state, BuildRow&& build) {
  struct Part {
    int first = 0, last = 0;
    std::vector<int> length, columns;
    std::vector<Real> values;
  };
  std::vector<Part> parts;
  Matrix M(n, cols);
  int* outer = M.outerIndexPtr();
  outer[0] = 0;
#pragma omp parallel
  {
#pragma omp single
    parts.resize(static_cast<std::size_t>(omp_get_num_threads()));
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    Part& part = parts[t];
    const auto threads = static_cast<long>(parts.size());
    part.first = static_cast<int>(static_cast<long>(n) * static_cast<long>(t) / threads);
    part.last = static_cast<int>(static_cast<long>(n) * static_cast<long>(t + 1) / threads);
    part.length.resize(static_cast<std::size_t>(part.last - part.first));
    auto state = make_state();
    for (int i = part.first; i < part.last; ++i) {
      part.length[static_cast<std::size_t>(i - part.first)] = build(state, i, part.columns, part.values);
    }
  }
  for (const Part& part : parts) {
    for (int i = part.first; i < part.last; ++i) {
      outer[i + 1] = outer[i] + part.length[static_cast<std::size_t>(i - part.first)];
    }
  }
  M.resizeNonZeros(outer[n]);
  for (const Part& part : parts) {
    std::copy(part.columns.begin(), part.columns.end(), M.innerIndexPtr() + outer[part.first]);
    std::copy(part.values.begin(), part.values.end(), M.valuePtr() + outer[part.first]);
  }
  return M;
}

// Step 3: P = (I - omega D^{-1} K) P0, row by row. Row i of K P0 has the
// entry sum_{j in aggregate c} k_ij in column c, for the aggregates c of the
// neighbours of i; P0 adds 1 in column agg(i). Each thread gathers a row in a
// dense accumulator over the coarse columns (a marker says which are live),
// so a row costs its entries of K plus a sort of its few columns; each column
// receives its terms in the order of K's row, whatever the thread count.
Matrix smoothed_prolongation(const Matrix& K, const Eigen::VectorXd& inv_diag,
                             const std::vector<int>& agg, int coarse, Real omega, Real truncation) {
  const auto n = static_cast<int>(K.rows());
  const int* outer = K.outerIndexPtr();
  const int* inner = K.innerIndexPtr();
  const Real* value = K.valuePtr();
  struct RowGather {
    std::vector<int> marker, columns;
    std::vector<Real> sum;
  };
  // Row i of P into g.columns (sorted) and g.sum (by column).
  auto build_row = [&](int i, RowGather& g) {
    g.columns.clear();
    const Real scale = -omega * inv_diag[i];
    for (int k = outer[i]; k < outer[i + 1]; ++k) {
      const int a = agg[static_cast<std::size_t>(inner[k])];
      if (a < 0) continue;  // an isolated row: no column of P
      Real v = scale * value[k];
      if (inner[k] == i) v += 1.0;  // P0's 1 in column agg(i)
      const auto au = static_cast<std::size_t>(a);
      if (g.marker[au] != i) {
        g.marker[au] = i;
        g.sum[au] = v;
        g.columns.push_back(a);
      } else {
        g.sum[au] += v;
      }
    }
    std::sort(g.columns.begin(), g.columns.end());
    return static_cast<int>(g.columns.size());
  };
  auto gather = [coarse] {
    return RowGather{std::vector<int>(static_cast<std::size_t>(coarse), -1), {},
                     std::vector<Real>(static_cast<std::size_t>(coarse), 0.0)};
  };
  return rows_in_parallel(n, coarse, gather,
                          [&](RowGather& g, int i, std::vector<int>& columns, std::vector<Real>& values) {
                            const int c = build_row(i, g);
                            auto entry = [&](int k) {
                              return g.sum[static_cast<std::size_t>(g.columns[static_cast<std::size_t>(k)])];
                            };
                            // Step 3's truncation: drop the entries below `truncation`
                            // times the row's largest, scale the rest to the row's sum
                            // (at truncation 0 nothing is dropped and the scale is 1).
                            Real largest = 0, total = 0, kept = 0;
                            for (int k = 0; k < c; ++k) {
                              largest = std::max(largest, std::abs(entry(k)));
                              total += entry(k);
                            }
                            const Real floor = truncation * largest;
                            for (int k = 0; k < c; ++k) {
                              if (std::abs(entry(k)) >= floor) kept += entry(k);
                            }
                            const Real scale = kept != 0 ? total / kept : 1.0;
                            int count = 0;
                            for (int k = 0; k < c; ++k) {
                              if (std::abs(entry(k)) < floor) continue;
                              columns.push_back(g.columns[static_cast<std::size_t>(k)]);
                              values.push_back(entry(k) * scale);
                              ++count;
                            }
                            return count;
                          });
}

// Step 3's truncation can empty a column of P: an aggregate of one node
// whose own entry, 1 - omega k_ii / k_ii, is below the floor of its row
// while no neighbour's row keeps it either. Its own entry is small when
// omega is near 1, i.e. Gershgorin's bound near 4/3, on any level: the dam
// break with the relaxed density term (E-13) met it at step 205, a
// singleton of a 76-row coarse level (omega 1.007) whose own entry was
// -0.0073 beside 0.115. An empty column is a coarse unknown that
// nothing restricts to or prolongs from, so its row of P^T K P is empty and
// the coarse operator singular. It is dropped, the columns after it
// renumbered: the coarse space is the one P spans. Where no column is
// empty (every set-up that did not fail before) P is left as it is, bit for
// bit. Returns the number of columns left.
int drop_empty_columns(Matrix& P) {
  std::vector<int> renumbered(static_cast<std::size_t>(P.cols()), 0);
  for (Eigen::Index k = 0; k < P.nonZeros(); ++k) renumbered[static_cast<std::size_t>(P.innerIndexPtr()[k])] = 1;
  int kept = 0;
  for (int& c : renumbered) c = c != 0 ? kept++ : -1;
  if (kept == static_cast<int>(P.cols())) return kept;
  int* inner = P.innerIndexPtr();
  // The map is increasing, so every row stays sorted.
  for (Eigen::Index k = 0; k < P.nonZeros(); ++k) inner[k] = renumbered[static_cast<std::size_t>(inner[k])];
  Matrix compact = P.leftCols(kept);  // the columns past `kept` are empty now
  P = std::move(compact);
  return kept;
}

Eigen::VectorXd inverse_diagonal(const Matrix& K) {
  Eigen::VectorXd d = K.diagonal();
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (!(d[i] > 0.0)) {
      throw std::invalid_argument("SmoothedAggregationAmg: a non-positive diagonal entry, " + std::to_string(d[i]) +
                                  ", in row " + std::to_string(i) + " of " + std::to_string(d.size()) + " (" +
                                  std::to_string(K.row(i).nonZeros()) + " entries)");
    }
    d[i] = 1.0 / d[i];
  }
  return d;
}

// Gershgorin's bound of the spectral radius of D^{-1} K: max_i sum_j |k_ij| / k_ii.
Real jacobi_spectral_bound(const Matrix& K, const Eigen::VectorXd& inv_diag) {
  Real bound = 0;
  for (int i = 0; i < K.rows(); ++i) {
    Real sum = 0;
    for (Matrix::InnerIterator it(K, i); it; ++it) sum += std::abs(it.value());
    bound = std::max(bound, sum * inv_diag[i]);
  }
  return bound;
}


// Step 4: K_c = R K P with R = P^T, row by row (Gustavson's row-by-row
// product, twice), in one pass: each thread takes a contiguous range of the
// coarse rows (rows_in_parallel); row c of R K is gathered in a dense
// accumulator over the fine columns (a marker says which are live), its
// columns kept in the order first met (they are only multiplied again, so
// they need no sort), and is multiplied by P at once into a second
// accumulator over the coarse columns, whose columns are sorted, as Eigen's
// look-ups (diagonal(), coeff()) need. Each entry sums its terms in the order
// of R's row, then K's, then P's, so K_c is the same at any thread count,
// and the same bits as the two products one after the other with R K
// stored, which this replaced: R K, the largest matrix of a set-up, is never
// formed (at 1e5 unknowns 22 MB, and as much again in its row buffers:
// massif).
Matrix galerkin_product(const Matrix& R, const Matrix& K, const Matrix& P) {
  const auto n = static_cast<int>(R.rows());
  const auto fine = static_cast<int>(K.cols());
  const auto m = static_cast<int>(P.cols());
  const int *ro = R.outerIndexPtr(), *ri = R.innerIndexPtr();
  const int *ko = K.outerIndexPtr(), *ki = K.innerIndexPtr();
  const int *po = P.outerIndexPtr(), *pi = P.innerIndexPtr();
  const Real *rv = R.valuePtr(), *kv = K.valuePtr(), *pv = P.valuePtr();
  struct Accumulators {
    std::vector<int> fine_marker, fine_columns, coarse_marker;
    std::vector<Real> fine_sum, coarse_sum;
  };
  auto make_state = [fine, m] {
    return Accumulators{std::vector<int>(static_cast<std::size_t>(fine), -1), {},
                        std::vector<int>(static_cast<std::size_t>(m), -1),
                        std::vector<Real>(static_cast<std::size_t>(fine), 0.0),
                        std::vector<Real>(static_cast<std::size_t>(m), 0.0)};
  };
  return rows_in_parallel(n, m, make_state,
                          [&](Accumulators& acc, int c, std::vector<int>& columns, std::vector<Real>& values) {
                            acc.fine_columns.clear();
                            for (int k = ro[c]; k < ro[c + 1]; ++k) {  // row c of R K
                              const int i = ri[k];
                              for (int l = ko[i]; l < ko[i + 1]; ++l) {
                                const auto j = static_cast<std::size_t>(ki[l]);
                                if (acc.fine_marker[j] != c) {
                                  acc.fine_marker[j] = c;
                                  acc.fine_sum[j] = 0;
                                  acc.fine_columns.push_back(ki[l]);
                                }
                                acc.fine_sum[j] += rv[k] * kv[l];
                              }
                            }
                            const std::size_t begin = columns.size();
                            for (const int j : acc.fine_columns) {  // times P
                              const Real t = acc.fine_sum[static_cast<std::size_t>(j)];
                              for (int l = po[j]; l < po[j + 1]; ++l) {
                                const auto d = static_cast<std::size_t>(pi[l]);
                                if (acc.coarse_marker[d] != c) {
                                  acc.coarse_marker[d] = c;
                                  acc.coarse_sum[d] = 0;
                                  columns.push_back(pi[l]);
                                }
                                acc.coarse_sum[d] += t * pv[l];
                              }
                            }
                            std::sort(columns.begin() + static_cast<std::ptrdiff_t>(begin), columns.end());
                            for (std::size_t a = begin; a < columns.size(); ++a) {
                              values.push_back(acc.coarse_sum[static_cast<std::size_t>(columns[a])]);
                            }
                            return static_cast<int>(columns.size() - begin);
                          });
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void SmoothedAggregationAmg::setup(const Matrix& K) {
  if (K.rows() != K.cols()) throw std::invalid_argument("SmoothedAggregationAmg: the matrix is not square");
  times_ = {};
  fine_ = &K;  // level 0 reads the caller's matrix (no copy)
  // The levels of the last set-up go first, all of them (their matrices and
  // the plans of their restrictions, which are of their P only): at a
  // rebuild they would otherwise sit beside the new ones' work space.
  levels_.clear();
  // Room for every level up front: growing the vector would copy the levels
  // (their matrices), the largest allocation of a set-up (heaptrack).
  levels_.reserve(static_cast<std::size_t>(params_.max_levels));
  levels_.emplace_back();
  std::size_t l = 0;
  while (true) {
    {
      Level& fine = levels_[l];
      const Matrix& A = op(l);
      fine.inv_diag = inverse_diagonal(A);
      const auto n = static_cast<int>(A.rows());
      if (l > 0) {  // the finest level's x and b are the caller's
        fine.x.resize(n);
        fine.b.resize(n);
      }
      fine.r.resize(n);
      if (n <= params_.coarse_size || static_cast<int>(levels_.size()) >= params_.max_levels) break;
      auto t0 = std::chrono::steady_clock::now();
      int coarse = 0;
      const std::vector<int> agg = aggregate(A, params_.strength, coarse);
      times_.aggregation += seconds_since(t0);
      if (coarse == 0 || coarse >= n) break;  // nothing to coarsen: this is the coarsest level
      t0 = std::chrono::steady_clock::now();
      // book: prolongation_step
      const Real omega = 4.0 / (3.0 * jacobi_spectral_bound(A, fine.inv_diag));
      fine.P = smoothed_prolongation(A, fine.inv_diag, agg, coarse, omega, params_.truncation);
      if (drop_empty_columns(fine.P) == 0) {
        // Every row keeps its largest entry for truncation <= 1, so only a K
        // with NaN entries (every comparison false) or truncation > 1 gets here.
        throw std::invalid_argument("SmoothedAggregationAmg: the truncation emptied every column of P (level " +
                                    std::to_string(l) + ", " + std::to_string(n) + " rows)");
      }
      // book: end prolongation_step
      times_.prolongation += seconds_since(t0);
    }
    const auto t0 = std::chrono::steady_clock::now();
    // book: galerkin
    // (R K) P rather than R (K P): R K has a row per coarse node, about a
    // sixth of the rows of K P (measured on the still tank's PPE,
    // ppe_solver_benchmark --tank: R (K P) took 10-20 % longer at 1e4 and
    // 1e5 unknowns), and each of its rows is multiplied by P as soon as it
    // is summed (galerkin_product), so it is never stored. Leaving R K's
    // rows unsorted made the set-up at 1e5 unknowns 25 % faster; it changes
    // the order of the sums of K_c and so the round-off (errata E-20 has
    // what that did to Fig. 5's run). R = P^T is needed here only: the cycle
    // restricts with P itself (team::multiply_transpose).
    Matrix Ac;
    {
      const Matrix R = levels_[l].P.transpose();
      Ac = galerkin_product(R, op(l), levels_[l].P);
    }
    // book: end galerkin
    times_.galerkin += seconds_since(t0);
    levels_.emplace_back();
    ++l;
    levels_[l].A = std::move(Ac);
  }
  const auto t0 = std::chrono::steady_clock::now();
  coarse_lu_.compute(Eigen::MatrixXd(op(levels_.size() - 1)));
  times_.coarse = seconds_since(t0);
  plan_team(omp_get_max_threads());
}

void SmoothedAggregationAmg::plan_team(int threads) {
  // One thread restricts without a plan (team::multiply_transpose), and a
  // step run alone (Simulation::step) must not throw away the team's.
  if (threads < 2) return;
  for (Level& level : levels_) {
    if (level.P.rows() > 0 && level.plan.threads != threads) level.plan = team::transpose_plan(level.P, threads);
  }
}

void SmoothedAggregationAmg::refresh_finest(const Matrix& K) {
  if (levels_.empty() || K.rows() != rows()) {
    throw std::logic_error("SmoothedAggregationAmg::refresh_finest: not the size of the hierarchy");
  }
  fine_ = &K;
  levels_.front().inv_diag = inverse_diagonal(K);
  if (levels_.size() == 1) coarse_lu_.compute(Eigen::MatrixXd(K));
  plan_team(omp_get_max_threads());  // a no-op unless the thread count changed
}

SmoothedAggregationAmg::Hierarchy SmoothedAggregationAmg::hierarchy() const {
  const HierarchyView v = hierarchy_view();  // the same levels, copied
  Hierarchy h;
  h.fine_rows = v.fine_rows;
  h.prolongations.assign(v.prolongations.begin(), v.prolongations.end());
  h.coarse_operators.assign(v.coarse_operators.begin(), v.coarse_operators.end());
  return h;
}

SmoothedAggregationAmg::HierarchyView SmoothedAggregationAmg::hierarchy_view() const {
  HierarchyView h;
  h.fine_rows = rows();
  for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
    h.prolongations.emplace_back(levels_[l].P);
    h.coarse_operators.emplace_back(levels_[l + 1].A);
  }
  return h;
}

void SmoothedAggregationAmg::restore(Hierarchy h) {
  const std::size_t coarse = h.coarse_operators.size();
  if (h.prolongations.size() != coarse || coarse + 1 > static_cast<std::size_t>(params_.max_levels)) {
    throw std::invalid_argument("SmoothedAggregationAmg::restore: prolongations and coarse levels do not pair up");
  }
  for (std::size_t l = 0; l < coarse; ++l) {
    const Eigen::Index fine_rows = l == 0 ? h.fine_rows : h.coarse_operators[l - 1].rows();
    const Matrix& P = h.prolongations[l];
    const Matrix& Kc = h.coarse_operators[l];
    if (P.rows() != fine_rows || P.cols() != Kc.rows() || Kc.rows() != Kc.cols()) {
      throw std::invalid_argument("SmoothedAggregationAmg::restore: level " + std::to_string(l) +
                                  " does not fit the level above");
    }
  }
  times_ = {};
  fine_ = nullptr;  // until refresh_finest
  levels_.clear();
  levels_.reserve(static_cast<std::size_t>(params_.max_levels));
  levels_.resize(coarse + 1);
  levels_.front().r.resize(h.fine_rows);
  for (std::size_t l = 0; l < coarse; ++l) {
    levels_[l].P = std::move(h.prolongations[l]);
    Level& c = levels_[l + 1];
    c.A = std::move(h.coarse_operators[l]);
    c.inv_diag = inverse_diagonal(c.A);
    c.x.resize(c.A.rows());
    c.b.resize(c.A.rows());
    c.r.resize(c.A.rows());
  }
  // With one level the LU is of the finest K, made by refresh_finest.
  if (coarse > 0) coarse_lu_.compute(Eigen::MatrixXd(levels_.back().A));
  plan_team(omp_get_max_threads());
}

// One V(1,1)-cycle on level l for K_l x = b from x = 0; every loop is a
// work-sharing loop of the calling team (team_linear_algebra.hpp).
// book: v_cycle
void SmoothedAggregationAmg::cycle(std::size_t l, const Vector& b, Vector& x) const {
  const Level& L = levels_[l];
  const Matrix& A = op(l);
  const auto n = static_cast<long>(A.rows());
  if (l + 1 == levels_.size()) {
#pragma omp single nowait
    x = coarse_lu_.solve(b);
    isph::barrier();
    return;
  }
  const Real w = params_.jacobi_weight;
  team::for_ranges(n, [&](Eigen::Index i, Eigen::Index m) {  // pre-smoothing from 0
    x.segment(i, m) = w * L.inv_diag.segment(i, m).cwiseProduct(b.segment(i, m));
  });
  team::residual(A, x, b, L.r);
  const Level& C = levels_[l + 1];
  team::multiply_transpose(L.P, L.plan, L.r, C.b);  // restrict: C.b = P^T r
  cycle(l + 1, C.b, C.x);
  team::multiply_add(L.P, C.x, x);  // prolong and correct
  team::residual(A, x, b, L.r);
  team::for_ranges(n, [&](Eigen::Index i, Eigen::Index m) {  // post-smoothing
    x.segment(i, m) += w * L.inv_diag.segment(i, m).cwiseProduct(L.r.segment(i, m));
  });
}
// book: end v_cycle

double SmoothedAggregationAmg::operator_complexity() const {
  if (levels_.empty()) return 0.0;
  double total = 0;
  for (std::size_t l = 0; l < levels_.size(); ++l) total += static_cast<double>(op(l).nonZeros());
  return total / static_cast<double>(op(0).nonZeros());
}

}  // namespace isph
