#include "isph/sph/neighbour_search.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <omp.h>

namespace isph {

namespace {

// The buffer of a neighbour list grown to exactly `size` entries. A plain
// resize() would let the vector double its capacity, and the list, resized
// down to its pairs after the search, would keep up to twice the memory it
// uses (at 1e5 particles 18 MB held for 8 MB of pairs: massif).
void grow(std::vector<Index>& buffer, std::size_t size) {
  buffer.reserve(size);
  buffer.resize(size);
}

// The one neighbour predicate of the suite (see the header).
inline bool within_support(Real xi, Real yi, Real xj, Real yj, Real support2) {
  const Real dx = xi - xj;
  const Real dy = yi - yj;
  return dx * dx + dy * dy < support2;
}

// Exclusive prefix sum of counts[0..n) into offset[0..n], offset[n] = total.
void counts_to_offsets(std::vector<Index>& offset) {
  Index running = 0;
  for (auto& o : offset) {
    const Index c = o;
    o = running;
    running += c;
  }
}

}  // namespace

CellLinkedList::CellLinkedList(Real support_radius)
    : support_(support_radius),
      // The cell is the support radius, as in §3.4, widened by one part in 1e9:
      // with a cell exactly 2h, a pair at distance 2h(1 - 1e-16) could land two
      // cells apart after rounding of (x - origin)/cell. The widening makes the
      // 3 x 3 stencil provably sufficient and changes nothing else.
      cell_(support_radius * (1.0 + 1e-9)) {
  if (!(support_radius > 0.0) || !std::isfinite(support_radius)) {
    throw std::invalid_argument("CellLinkedList: support radius must be positive and finite");
  }
  inv_cell_ = 1.0 / cell_;
}

void CellLinkedList::build(std::span<const Real> x, std::span<const Real> y) {
  const std::size_t n = x.size();
  if (y.size() != n) throw std::invalid_argument("CellLinkedList::build: x and y differ in size");
  cell_of_.resize(n);
  sorted_.resize(n);
  if (n == 0) {
    nx_ = ny_ = 0;
    cell_start_.assign(1, 0);
    return;
  }

  Real xmin = x[0], xmax = x[0], ymin = y[0], ymax = y[0];
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      std::ostringstream msg;
      msg << "CellLinkedList::build: particle " << i << " has a non-finite position (" << x[i]
          << ", " << y[i] << ")";
      throw std::runtime_error(msg.str());
    }
    xmin = std::min(xmin, x[i]);
    xmax = std::max(xmax, x[i]);
    ymin = std::min(ymin, y[i]);
    ymax = std::max(ymax, y[i]);
  }
  origin_ = {xmin, ymin};
  const Real span_x = (xmax - xmin) * inv_cell_;
  const Real span_y = (ymax - ymin) * inv_cell_;
  // A dense fluid has about 6 particles per cell; more cells than 64 per
  // particle (plus a floor for tiny sets) means particles have scattered far
  // outside any sensible domain.
  const Real max_cells = 64.0 * static_cast<Real>(n) + 4096.0;
  if ((span_x + 1.0) * (span_y + 1.0) > max_cells) {
    std::ostringstream msg;
    msg << "CellLinkedList::build: the particles span " << (xmax - xmin) << " m x "
        << (ymax - ymin) << " m, which needs more than " << max_cells
        << " cells of side " << cell_ << " m; particles have scattered (a blown-up run?)";
    throw std::runtime_error(msg.str());
  }
  nx_ = static_cast<std::size_t>(span_x) + 1;
  ny_ = static_cast<std::size_t>(span_y) + 1;
  const std::size_t ncells = nx_ * ny_;

  // book: cell_filing
  // Counting sort of the particles by cell: count, prefix-sum, scatter.
  cell_start_.assign(ncells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto cx = std::min(static_cast<std::size_t>((x[i] - xmin) * inv_cell_), nx_ - 1);
    const auto cy = std::min(static_cast<std::size_t>((y[i] - ymin) * inv_cell_), ny_ - 1);
    cell_of_[i] = static_cast<Index>(cx + nx_ * cy);
    ++cell_start_[cell_of_[i]];
  }
  counts_to_offsets(cell_start_);
  std::vector<Index> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted_[fill[cell_of_[i]]++] = static_cast<Index>(i);
  // book: end cell_filing
  // The positions in cell order: the search reads the candidates of a
  // stencil row from consecutive memory (the same numbers, so the same
  // neighbours in the same order as reading x[j], y[j]).
  sorted_x_.resize(n);
  sorted_y_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    sorted_x_[k] = x[sorted_[k]];
    sorted_y_[k] = y[sorted_[k]];
  }
}

void CellLinkedList::find_neighbours(std::span<const Real> x, std::span<const Real> y,
                                     NeighbourList& out, std::size_t listed) const {
  const std::size_t n = x.size();
  if (n != cell_of_.size()) {
    throw std::logic_error("CellLinkedList::find_neighbours: call build() on these particles first");
  }
  const std::size_t m = std::min(listed, n);
  out.offset.assign(n + 1, 0);
  scratch_.resize(static_cast<std::size_t>(std::max(omp_get_max_threads(), 1)));
  scratch_size_.resize(scratch_.size(), 0);
  // One distance test per candidate pair: each thread fills its own block of
  // particles into a buffer of its own, then the blocks are copied into place.
  // The result is the same list, in the same order, as a count-then-fill of
  // two passes, at half the distance tests.
#pragma omp parallel
  {
    const auto threads = static_cast<std::size_t>(omp_get_num_threads());
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    // The first thread's block is the front of the list: it fills the list
    // itself, and the others' buffers, freed once copied, are the only
    // second copy, of their blocks (sized from the last search, which a
    // step's motion hardly changes).
    std::vector<Index>& mine = t == 0 ? out.index : scratch_[t];
    if (t > 0) grow(mine, scratch_size_[t]);
    const std::size_t begin = m * t / threads, end = m * (t + 1) / threads;
    const Real support2 = support_ * support_;
    std::size_t count = 0;  // entries of `mine` in use (its size is the capacity)
    for (std::size_t i = begin; i < end; ++i) {
      const std::size_t before = count;
      // book: nine_cells
      const std::size_t c = cell_of_[i];
      const std::size_t cx = c % nx_, cy = c / nx_;
      const std::size_t x0 = cx > 0 ? cx - 1 : 0, x1 = std::min(cx + 1, nx_ - 1);
      const std::size_t y0 = cy > 0 ? cy - 1 : 0, y1 = std::min(cy + 1, ny_ - 1);
      const Real xi = x[i], yi = y[i];
      for (std::size_t by = y0; by <= y1; ++by) {
        const std::size_t first = cell_start_[x0 + nx_ * by];
        const std::size_t last = cell_start_[x1 + nx_ * by + 1];
        if (mine.size() < count + (last - first)) grow(mine, (count + (last - first)) * 5 / 4 + 1024);
        Index* dst = mine.data();
        // Branch-free: every candidate is written, and the end moves on only
        // for a neighbour (about a third of them: a branch would mispredict).
        for (std::size_t k = first; k < last; ++k) {
          const Index j = sorted_[k];
          dst[count] = j;
          count += static_cast<std::size_t>(within_support(xi, yi, sorted_x_[k], sorted_y_[k], support2) & (j != i));
        }
      }
      out.offset[i] = static_cast<Index>(count - before);
      // book: end nine_cells
    }
#pragma omp barrier
#pragma omp single
    {
      counts_to_offsets(out.offset);
      out.index.resize(out.offset[n]);
    }
    if (t > 0) {
      if (end > begin) std::copy_n(mine.begin(), count, out.index.begin() + out.offset[begin]);
      scratch_size_[t] = count + count / 16 + 1024;
      std::vector<Index>().swap(mine);
    }
  }
}

void find_neighbours_all_pairs(std::span<const Real> x, std::span<const Real> y,
                               Real support_radius, NeighbourList& out) {
  const std::size_t n = x.size();
  const Real support2 = support_radius * support_radius;
  out.offset.assign(n + 1, 0);
  out.index.clear();
  for (std::size_t i = 0; i < n; ++i) {
    out.offset[i] = static_cast<Index>(out.index.size());
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i && within_support(x[i], y[i], x[j], y[j], support2)) {
        out.index.push_back(static_cast<Index>(j));
      }
    }
  }
  out.offset[n] = static_cast<Index>(out.index.size());
}

}  // namespace isph
