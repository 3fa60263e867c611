/**
# Particle storage

All particles of a scene — fluid, the wall particles that sit on solid
boundaries, and the dummy particles behind them (§3.5) — live in one
`ParticleSet`, stored as a structure of arrays: one contiguous array per
field. Every hot loop of the suite walks one or two of these arrays in index
order, which is what caches and vectorising compilers want, and a particle
costs 7 doubles + 2 bytes = 58 bytes, so 1e6 particles take 58 MB.

The set holds state only; the physics that changes it lives elsewhere.
*/
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "isph/sph/types.hpp"

namespace isph {

/// The three kinds of particle of §3.5 (Fig. 3 of the paper).
enum class ParticleKind : std::uint8_t {
  Fluid = 0,  ///< moves with the flow; a PPE unknown unless on the free surface
  Wall = 1,   ///< type 1: on the solid boundary, fixed, a PPE unknown
  Dummy = 2,  ///< type 2: behind the wall, fixed, V = 0, P copied from the wall
};

[[nodiscard]] const char* to_string(ParticleKind kind);

struct ParticleSet {
  std::vector<Real> x, y;    ///< position [m]
  std::vector<Real> vx, vy;  ///< velocity [m/s]
  std::vector<Real> p;       ///< pressure [Pa], gauge (free surface P = 0)
  std::vector<Real> rho;     ///< density [kg/m^3]
  std::vector<Real> m;       ///< mass [kg per metre of depth: the model is 2-D]
  std::vector<ParticleKind> kind;
  std::vector<std::uint8_t> free_surface;  ///< 1 if flagged free surface (§3.5)

  [[nodiscard]] std::size_t size() const { return x.size(); }

  void reserve(std::size_t n);

  /// Append one particle at rest with pressure zero; returns its index.
  Index add(Real px, Real py, Real mass, Real density, ParticleKind k);

  /// Reorder every field so that new particle k is old particle order[k]
  /// (order must be a permutation of 0..size()-1). Used to sort particles by
  /// cell, which keeps neighbours close in memory: on a shuffled set of 1e6
  /// particles the summation density runs 6 times slower than on a sorted one
  /// (verification/benchmarks/core_benchmark.cpp).
  void permute(const std::vector<Index>& order);
};

/// Move every fluid particle by an offset drawn uniformly from
/// [-amplitude, amplitude] in x and in y [m], from a splitmix64 stream of
/// `seed` (the same offsets on every platform, in particle order). A
/// stability test runs a scene at several seeds: a lattice exactly at rest
/// hides the modes that a perturbed one shows.
void jitter_fluid_positions(ParticleSet& s, Real amplitude, std::uint64_t seed);

/// max over the fluid particles of std::hypot(vx, vy) [m/s], 0 with none:
/// the bits of that loop, with std::hypot (slow: it guards against overflow)
/// taken only where |v|^2 is within 1e-9 of the largest |v|^2. Both roundings
/// are within a few ulp, so no other particle can hold the maximum.
[[nodiscard]] Real max_fluid_speed(const ParticleSet& s);

}  // namespace isph
