/**
# Vector and sparse-matrix kernels for a thread team

The PPE solve (ppe_krylov.hpp) runs as one OpenMP parallel region per solve,
not one per operation: Eigen's BiCGSTAB opens two regions per iteration (its
products) and runs its vector operations on one thread, so the second core
sat idle and every region paid a fork and a join. The kernels here are
*orphaned* work-sharing loops: every thread of the enclosing team calls them,
and each does its share of the rows. Called outside a parallel region they
run on one thread, unchanged.

Determinism: a dot product is summed over fixed blocks of 1024 entries, each
block on one thread, and the block sums are added in block order by every
thread. The result is therefore the same bit for bit at any number of
threads, and so is every solve built on these kernels (the products are
row by row, hence exact per row already).
*/
#pragma once

#include <Eigen/Sparse>
#include <vector>

#include "isph/sph/types.hpp"

namespace isph::team {

using Matrix = Eigen::SparseMatrix<Real, Eigen::RowMajor, int>;
using Vector = Eigen::VectorXd;

inline constexpr Eigen::Index kDotBlock = 1024;

/// For every row i (rows shared among the team): write(i, (A x)_i).
template <class Write>
inline void for_each_row_product(const Matrix& A, const Vector& x, Write&& write) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const Real* value = A.valuePtr();
  const auto n = static_cast<int>(A.rows());
#pragma omp for schedule(static)
  for (int i = 0; i < n; ++i) {
    Real s = 0;
    for (int k = outer[i]; k < outer[i + 1]; ++k) s += value[k] * x[inner[k]];
    write(i, s);
  }
}

/// y = A x. x and y must differ.
inline void multiply(const Matrix& A, const Vector& x, Vector& y) {
  for_each_row_product(A, x, [&y](int i, Real s) { y[i] = s; });
}

/// r = b - A x, subtracting entry by entry from b_i (not b_i - (A x)_i: the
/// two round differently, and the reproduction's Fig. 5 run, whose reach
/// turns on round-off (errata E-20), was measured with this one).
inline void residual(const Matrix& A, const Vector& x, const Vector& b, Vector& r) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const Real* value = A.valuePtr();
  const auto n = static_cast<int>(A.rows());
#pragma omp for schedule(static)
  for (int i = 0; i < n; ++i) {
    Real s = b[i];
    for (int k = outer[i]; k < outer[i + 1]; ++k) s -= value[k] * x[inner[k]];
    r[i] = s;
  }
}

/// y += A x.
inline void multiply_add(const Matrix& A, const Vector& x, Vector& y) {
  for_each_row_product(A, x, [&y](int i, Real s) { y[i] += s; });
}

/// f(first, length) over the blocks of [0, n), shared among the team: the
/// body is a vector expression on segments, which Eigen vectorises.
template <class Body>
inline void for_blocks(Eigen::Index n, Body&& f) {
  const auto blocks = static_cast<long>((n + kDotBlock - 1) / kDotBlock);
#pragma omp for schedule(static)
  for (long k = 0; k < blocks; ++k) {
    const Eigen::Index first = k * kDotBlock;
    f(first, std::min(n, first + kDotBlock) - first);
  }
}

/// Block sums of a dot product, shared by the team. Two buffers, used in
/// turn, so that a thread that runs ahead into the next dot product cannot
/// overwrite sums another thread is still adding up.
class DotScratch {
 public:
  void reserve(Eigen::Index n) {
    const auto blocks = static_cast<std::size_t>((n + kDotBlock - 1) / kDotBlock);
    if (sums_[0].size() < blocks) {
      sums_[0].resize(blocks);
      sums_[1].resize(blocks);
    }
  }
  /// Every thread of the team calls it with the same turn sequence; the
  /// caller must have called reserve(n) before the parallel region.
  // book: fixed_block_sum
  template <class Block>
  Real reduce(Eigen::Index n, int& turn, Block&& block) {
    std::vector<Real>& s = sums_[static_cast<std::size_t>(turn)];
    turn ^= 1;
    const auto blocks = static_cast<long>((n + kDotBlock - 1) / kDotBlock);
#pragma omp for schedule(static)
    for (long k = 0; k < blocks; ++k) {
      const Eigen::Index first = k * kDotBlock;
      const Eigen::Index last = std::min(n, first + kDotBlock);
      s[static_cast<std::size_t>(k)] = block(first, last);
    }
    Real total = 0;  // the implicit barrier above: every block is summed
    for (long k = 0; k < blocks; ++k) total += s[static_cast<std::size_t>(k)];
    return total;
  }
  // book: end fixed_block_sum

 private:
  std::vector<Real> sums_[2];
};

/// a . b
inline Real dot(DotScratch& scratch, int& turn, const Vector& a, const Vector& b) {
  return scratch.reduce(a.size(), turn, [&](Eigen::Index first, Eigen::Index last) {
    return a.segment(first, last - first).dot(b.segment(first, last - first));  // Eigen's SIMD dot
  });
}

}  // namespace isph::team
