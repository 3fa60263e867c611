// Tests of src/isph/sph/neighbour_search.hpp: the cell search of §3.4 must return
// exactly the neighbour set of the all-pairs reference, on every kind of cloud.
#include "isph/sph/neighbour_search.hpp"
#include "isph/sph/particles.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace isph {
namespace {

struct Cloud {
  std::vector<Real> x, y;
};

// Compare the two searches particle by particle, as sets.
void expect_same_neighbours(const Cloud& c, Real support) {
  CellLinkedList cells(support);
  cells.build(c.x, c.y);
  NeighbourList fast, reference;
  cells.find_neighbours(c.x, c.y, fast);
  find_neighbours_all_pairs(c.x, c.y, support, reference);
  ASSERT_EQ(fast.particle_count(), c.x.size());
  ASSERT_EQ(fast.pair_count(), reference.pair_count());
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    auto a = std::vector<Index>(fast.of(i).begin(), fast.of(i).end());
    auto b = std::vector<Index>(reference.of(i).begin(), reference.of(i).end());
    std::sort(a.begin(), a.end());
    ASSERT_EQ(a, b) << "particle " << i << " at (" << c.x[i] << ", " << c.y[i] << ")";
  }
}

Cloud uniform_cloud(std::size_t n, Real side, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<Real> u(0.0, side);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.x.push_back(u(rng));
    c.y.push_back(u(rng));
  }
  return c;
}

// Property: on uniform random clouds (several seeds, 1 to 60 neighbours on
// average) the cell search finds exactly the all-pairs neighbours.
TEST(CellLinkedList, SameNeighboursAsAllPairsOnRandomCloudsSec34) {
  for (unsigned seed : {1U, 2U, 3U}) {
    for (const Real support : {0.01, 0.03, 0.1}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", support " + std::to_string(support));
      expect_same_neighbours(uniform_cloud(1500, 0.5, seed), support);
    }
  }
}

// Property: on clustered clouds (dense Gaussian clumps with wide empty space
// between them, so most cells are empty) the searches agree.
TEST(CellLinkedList, SameNeighboursAsAllPairsOnClusteredCloudsSec34) {
  std::mt19937_64 rng(5);
  std::normal_distribution<Real> clump(0.0, 0.004);
  Cloud c;
  for (const auto& centre : {Vec2{0.0, 0.0}, Vec2{0.3, 0.05}, Vec2{0.31, 0.05}, Vec2{0.1, 0.6}}) {
    for (int k = 0; k < 400; ++k) {
      c.x.push_back(centre.x + clump(rng));
      c.y.push_back(centre.y + clump(rng));
    }
  }
  expect_same_neighbours(c, 0.0084);
}

// Property: particles exactly on cell faces and corners, and pairs exactly at
// the support radius, are handled like the reference: a pair at distance 2h
// is not a neighbour, a pair one ulp closer is.
TEST(CellLinkedList, SameNeighboursOnCellFacesAndAtSupportRadiusSec34) {
  const Real support = 0.125;  // a power of two: lattice distances are exact
  // A lattice of spacing support/2 starting at 0: every pair at distance
  // support (two steps apart) is exactly at the radius.
  Cloud lattice;
  for (int a = 0; a < 12; ++a) {
    for (int b = 0; b < 12; ++b) {
      lattice.x.push_back(a * support / 2);
      lattice.y.push_back(b * support / 2);
    }
  }
  expect_same_neighbours(lattice, support);

  // Particles placed exactly on the faces of the grid the search itself built.
  CellLinkedList cells(support);
  cells.build(lattice.x, lattice.y);
  Cloud faces = lattice;
  for (std::size_t k = 0; k <= cells.cells_x(); ++k) {
    for (std::size_t l = 0; l <= cells.cells_y(); ++l) {
      faces.x.push_back(cells.origin().x + static_cast<Real>(k) * cells.cell_size());
      faces.y.push_back(cells.origin().y + static_cast<Real>(l) * cells.cell_size());
    }
  }
  expect_same_neighbours(faces, support);

  // The predicate itself: distance exactly support -> out; one ulp less -> in.
  Cloud pair{{0.0, support, 0.0}, {0.0, 0.0, std::nextafter(support, 0.0)}};
  CellLinkedList three(support);
  three.build(pair.x, pair.y);
  NeighbourList nl;
  three.find_neighbours(pair.x, pair.y, nl);
  ASSERT_EQ(nl.of(0).size(), 1U);
  EXPECT_EQ(nl.of(0)[0], 2U);
}

// Property: degenerate sets work: no particle, one particle, all particles
// at one point (each is a neighbour of every other).
TEST(CellLinkedList, HandlesEmptySingleAndCoincidentSetsSec34) {
  expect_same_neighbours(Cloud{}, 0.1);
  expect_same_neighbours(Cloud{{0.3}, {0.7}}, 0.1);
  Cloud same{std::vector<Real>(5, 0.2), std::vector<Real>(5, 0.2)};
  CellLinkedList cells(0.1);
  cells.build(same.x, same.y);
  NeighbourList nl;
  cells.find_neighbours(same.x, same.y, nl);
  EXPECT_EQ(nl.pair_count(), 5U * 4U);
}

// Property: a particle with a non-finite position, or particles scattered
// over an absurd extent (a blown-up run), are reported, naming the cause.
TEST(CellLinkedList, RejectsNonFiniteAndScatteredParticlesSec34) {
  CellLinkedList cells(0.01);
  Cloud nan_cloud{{0.0, std::nan(""), 0.2}, {0.0, 0.1, 0.2}};
  try {
    cells.build(nan_cloud.x, nan_cloud.y);
    FAIL() << "a NaN position was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("particle 1"), std::string::npos) << e.what();
  }
  Cloud scattered{{0.0, 1.0e6}, {0.0, 1.0e6}};
  EXPECT_THROW(cells.build(scattered.x, scattered.y), std::runtime_error);
}

// Property: the grid has cells of the support radius (to 1e-9, the widening
// explained in the source) and files every particle under the cell that
// contains it.
TEST(CellLinkedList, FilesParticlesUnderTheirCellSec34) {
  const Cloud c = uniform_cloud(500, 0.2, 9);
  const Real support = 0.02;
  CellLinkedList cells(support);
  cells.build(c.x, c.y);
  EXPECT_NEAR(cells.cell_size(), support, 1e-9 * support * 1.0001);
  std::size_t filed = 0;
  for (std::size_t cell = 0; cell < cells.cells_x() * cells.cells_y(); ++cell) {
    for (const Index i : cells.particles_in_cell(cell)) {
      ++filed;
      EXPECT_EQ(cells.cell_of(i), cell);
      const Real cx = static_cast<Real>(cell % cells.cells_x());
      const Real cy = static_cast<Real>(cell / cells.cells_x());
      EXPECT_GE(c.x[i], cells.origin().x + cx * cells.cell_size());
      EXPECT_LE(c.x[i], cells.origin().x + (cx + 1) * cells.cell_size());
      EXPECT_GE(c.y[i], cells.origin().y + cy * cells.cell_size());
      EXPECT_LE(c.y[i], cells.origin().y + (cy + 1) * cells.cell_size());
    }
  }
  EXPECT_EQ(filed, c.x.size());
}

// Property: sorting the particles by cell (ParticleSet::permute with the
// grid's cell order) keeps every particle's data together and leaves the
// neighbour relation unchanged up to relabelling.
TEST(CellLinkedList, SortingByCellPreservesNeighbourRelationSec34) {
  const Cloud c = uniform_cloud(800, 0.3, 4);
  ParticleSet s;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    s.add(c.x[i], c.y[i], static_cast<Real>(i), 1000.0, ParticleKind::Fluid);  // mass tags i
  }
  const Real support = 0.03;
  CellLinkedList cells(support);
  cells.build(s.x, s.y);
  NeighbourList before;
  cells.find_neighbours(s.x, s.y, before);
  const std::vector<Index> order = cells.cell_order();
  s.permute(order);
  cells.build(s.x, s.y);
  NeighbourList after;
  cells.find_neighbours(s.x, s.y, after);
  for (std::size_t k = 0; k < s.size(); ++k) {
    ASSERT_EQ(s.m[k], static_cast<Real>(order[k]));
    ASSERT_EQ(s.x[k], c.x[order[k]]);
    std::vector<Index> a, b(before.of(order[k]).begin(), before.of(order[k]).end());
    for (const Index j : after.of(k)) a.push_back(order[j]);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    ASSERT_EQ(a, b);
  }
  EXPECT_THROW(s.permute(std::vector<Index>(s.size(), 0)), std::invalid_argument);
}

}  // namespace
}  // namespace isph
