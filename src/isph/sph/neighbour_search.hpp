/**
# §3.4 Neighbour search: the linked list of cells

Every SPH sum of §3.1 runs over the particles j within the kernel support of
particle i, |x_i - x_j| < 2h. Testing all pairs costs N^2 per step; the paper
instead lays a temporary grid of square cells of side kh = 2h over the domain
(Fig. 2), files each particle under its cell, and looks for the neighbours of
i only in the 3 x 3 block of cells around the cell of i. Any particle closer
than one cell side lies in that block, so nothing is missed, and the cost per
step is O(N).

We file particles by a counting sort (two passes over the particles, one over
the cells) instead of the classical singly linked "head/next" chains: it is
the same algorithm with the chains laid out contiguously, so the candidates of
a cell are read from consecutive memory.

The search produces a `NeighbourList` in compressed-row form (the neighbours
of i are index[offset[i] .. offset[i+1])). It is built once per time step and
then read by every operator of the step: density, viscosity, the PPE rows and
the pressure gradient, with no allocation per pair.

Definition used throughout: j is a neighbour of i if j != i and
r_ij^2 < (2h)^2, evaluated as (x_i - x_j)^2 + (y_i - y_j)^2 in that order by
both searches, so the cell search and the all-pairs reference agree bit for
bit (tests/sph/neighbour_search_test.cpp). A particle exactly at distance 2h is
not a neighbour; it would contribute W = 0 anyway.
*/
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "isph/sph/types.hpp"

namespace isph {

/// Neighbours of every particle, compressed-row storage.
struct NeighbourList {
  std::vector<Index> offset;  ///< size n + 1
  std::vector<Index> index;   ///< neighbour indices, grouped by particle

  [[nodiscard]] std::size_t particle_count() const {
    return offset.empty() ? 0 : offset.size() - 1;
  }
  [[nodiscard]] std::size_t pair_count() const { return index.size(); }
  [[nodiscard]] std::span<const Index> of(std::size_t i) const {
    return {index.data() + offset[i], index.data() + offset[i + 1]};
  }
};

/// The cell grid of §3.4 (Fig. 2).
class CellLinkedList {
 public:
  /// support_radius: the kernel support 2h [m]; it sets the cell side.
  explicit CellLinkedList(Real support_radius);

  /// File every particle under its cell, O(N). Throws std::runtime_error if
  /// a coordinate is not finite or the particles spread over so many cells
  /// that the grid would not fit in memory (the symptom of a blown-up run).
  void build(std::span<const Real> x, std::span<const Real> y);

  /// All neighbour pairs of the particles given to build(), O(N). Only the
  /// particles i < `listed` get a list (the others an empty one), though all
  /// are found as neighbours: the dummies, laid last, are read by their
  /// neighbours but read nobody (StepWorkspace::search_and_density).
  void find_neighbours(std::span<const Real> x, std::span<const Real> y, NeighbourList& out,
                       std::size_t listed = static_cast<std::size_t>(-1)) const;

  [[nodiscard]] Real support_radius() const { return support_; }
  [[nodiscard]] Real cell_size() const { return cell_; }
  [[nodiscard]] Vec2 origin() const { return origin_; }
  [[nodiscard]] std::size_t cells_x() const { return nx_; }
  [[nodiscard]] std::size_t cells_y() const { return ny_; }
  /// Cell of particle i as a flat index cx + nx * cy.
  [[nodiscard]] std::size_t cell_of(std::size_t i) const { return cell_of_[i]; }
  /// All particles in cell order (cell by cell, increasing index within a
  /// cell): the permutation to pass to ParticleSet::permute to sort by cell.
  /// Measured and not taken for the runs: sorting the fluid particles by
  /// cell every 10 (50) steps of the dam break (6.5e3 particles; a search,
  /// density and fresh multigrid set-up after each sort) made it 1.06
  /// (1.09) times slower, every phase with it (ab_timing.py, 3 alternating
  /// runs): at this size the lattice's own order, row by row, serves the
  /// caches as well; the case for sorting is at 1e5-1e6 particles.
  [[nodiscard]] const std::vector<Index>& cell_order() const { return sorted_; }
  /// Particles filed under a cell (flat index), in increasing index order.
  [[nodiscard]] std::span<const Index> particles_in_cell(std::size_t cell) const {
    return {sorted_.data() + cell_start_[cell], sorted_.data() + cell_start_[cell + 1]};
  }

 private:
  Real support_;
  Real cell_;
  Real inv_cell_ = 0;
  Vec2 origin_{};
  std::size_t nx_ = 0, ny_ = 0;
  std::vector<Index> cell_start_;  // ncells + 1
  std::vector<Index> sorted_;      // particle indices ordered by cell
  std::vector<Index> cell_of_;     // flat cell index of each particle
  std::vector<Real> sorted_x_, sorted_y_;  // positions in the order of sorted_
  // The neighbour buffers of threads 1, 2, ... (thread 0 fills the list
  // itself), allocated once a call at the size the last call needed and
  // freed when copied; find_neighbours is therefore not safe to call
  // concurrently.
  mutable std::vector<std::vector<Index>> scratch_;
  mutable std::vector<std::size_t> scratch_size_;
};

/// O(N^2) reference: test every pair. For tests and the benchmark baseline.
void find_neighbours_all_pairs(std::span<const Real> x, std::span<const Real> y,
                               Real support_radius, NeighbourList& out);

}  // namespace isph
