/**
# §3.5 Solid walls: wall particles, dummy particles, repulsion

The paper follows Koshizuka's treatment (Fig. 3):
- **wall particles** (type 1) sit on the solid boundary. They do not move,
  but they are unknowns of the pressure Poisson equation exactly like fluid
  particles, so the pressure at the wall comes out of the solve;
- **dummy particles** (type 2), two rows behind the wall, complete the kernel
  support of fluid particles near the wall, so that their summation density
  matches the interior. Their velocity is zero and their pressure is copied
  from the facing wall particle: a Neumann condition dP/dn = 0;
- a **repulsive force** keeps fluid particles from crossing the wall. The
  paper does not give it (errata E-08); we use the Lennard-Jones form of
  [Monaghan1994, Eq. (3.4)] with its parameters D and r0 in the scene.

## Laying the particles

All particles of a scene sit on one square lattice of spacing dx: fluid,
wall and dummy nodes alike. A scene is described by
- a *flow domain*: the box of lattice nodes where water may go;
- *solids*: boxes of lattice nodes (tank walls, the bed, the gate plate);
- *water*: boxes of lattice nodes that hold fluid at t = 0.

A solid node becomes a wall particle if one of its 8 lattice neighbours is a
flow-domain node, a dummy if its Chebyshev (king-move) distance to the flow
domain is 2 or 3, and is left out if it is deeper. This single rule lays
straight walls with two dummy rows behind them, fills the concave corner of
a tank (the corner node is a wall: it touches the fluid diagonally) and wraps
a convex corner such as the lip of a gate with a full quadrant of dummies,
with no special cases (tests/boundaries/boundaries_test.cpp checks both corners and
that the near-wall density equals the interior density).

A dummy takes the pressure of "the facing wall particle", P_d = P_w, as the
paper says. Which wall particle faces a dummy depends on who is looking: a
dummy inside a gate plate near its lip lies behind the upstream face for
the water in the tank and behind the underside for the jet under the gate,
and those two faces carry very different pressures. So we read "facing"
per pair (errata E-15): for the pair (i, d), the dummy carries the pressure
of the wall particle, among those within two lattice steps of d, that is
nearest to particle i. Along a straight wall this is the wall particle
across from d, as with a single mirror; at a convex corner each side sees
its own face. (With one mirror per dummy, the nearest wall to the dummy,
the water above a gate lip saw the lip's dry underside, P = 0, through the
dummies of the plate, was drawn into the corner and blew up the run at
t = 0.035 s.) We tried the
hydrostatic extrapolation P_d = P_w + rho0 g . (r_d - r_w) as well: with
wall particles as PPE unknowns whose source already carries the wall flux
(V_wall = 0), it counts that flux twice and the pressure of a tank at rest
collapses to nearly zero (errata E-13), so it is not offered.
*/
#pragma once

#include <vector>

#include "isph/sph/governing_equations.hpp"
#include "isph/sph/kernel.hpp"
#include "isph/sph/neighbour_search.hpp"
#include "isph/sph/named_choice.hpp"
#include "isph/sph/particles.hpp"
#include "isph/sph/types.hpp"

namespace isph {

/// An inclusive box of lattice nodes (a0..a1) x (b0..b1); node (a, b) sits at
/// origin + (a dx, b dx).
struct NodeBox {
  int a0 = 0, b0 = 0, a1 = -1, b1 = -1;
  [[nodiscard]] bool contains(int a, int b) const {
    return a >= a0 && a <= a1 && b >= b0 && b <= b1;
  }
  [[nodiscard]] bool empty() const { return a1 < a0 || b1 < b0; }
};

/// A scene's geometry on the particle lattice.
struct LatticeGeometry {
  Real dx = 0;
  Vec2 origin{};
  NodeBox flow;                 ///< where water may go
  std::vector<NodeBox> solids;  ///< walls, bed, gate; may overlap the flow box
  std::vector<NodeBox> water;   ///< initial fluid (flow nodes outside solids only)

  [[nodiscard]] bool is_solid(int a, int b) const;
  [[nodiscard]] bool is_flow(int a, int b) const { return flow.contains(a, b) && !is_solid(a, b); }
};

/// The boundary particles of a scene and their wall partners.
struct BoundaryMap {
  /// For every particle: the wall particle nearest to a dummy (its pressure
  /// for output); for fluid and wall particles, the particle itself.
  std::vector<Index> mirror;
  /// Candidate facing walls of each particle (compressed rows; empty unless
  /// a dummy): the wall particles within two lattice steps, nearest first.
  std::vector<Index> candidate_offset, candidates;
  /// Solid boxes of the geometry in metres (for the penetration check).
  struct Box {
    Real x0, y0, x1, y1;
  };
  std::vector<Box> solids_m;
  Real dx = 0;
};

/// Append the particles of a geometry (fluid, then wall, then dummy) to s,
/// each of mass rho0 dx^2 and density rho0, and return the boundary map.
/// Throws std::invalid_argument naming the problem if the geometry is empty
/// or puts water inside a solid.
BoundaryMap lay_particles(const LatticeGeometry& geometry, const FluidProperties& fluid,
                          ParticleSet& s);

/// The particle whose pressure j carries as seen from a particle at
/// (xi, yi): j itself unless j is a dummy, else its facing wall (E-15).
// book: pressure_partner
[[nodiscard]] inline Index pressure_partner(const ParticleSet& s, const BoundaryMap& map, Index j,
                                            Real xi, Real yi) {
  const Index first = map.candidate_offset[j], last = map.candidate_offset[j + 1];
  if (first == last) return j;
  Index best = map.candidates[first];
  Real best_d2 = (s.x[best] - xi) * (s.x[best] - xi) + (s.y[best] - yi) * (s.y[best] - yi);
  for (Index k = first + 1; k < last; ++k) {
    const Index w = map.candidates[k];
    const Real d2 = (s.x[w] - xi) * (s.x[w] - xi) + (s.y[w] - yi) * (s.y[w] - yi);
    if (d2 < best_d2 - 1e-12 * best_d2) {
      best = w;
      best_d2 = d2;
    }
  }
  return best;
}
// book: end pressure_partner

/// Set the pressure of every dummy particle to that of its nearest wall
/// particle (for output; the operators use pressure_partner).
void apply_dummy_pressure(ParticleSet& s, const BoundaryMap& map);

/// (1/rho) grad P in the symmetric form of sph_operators.hpp, with each
/// dummy j carrying the pressure of its facing wall for particle i (E-15).
/// `pair_F`: the pairs' F_ij kept at these positions, or empty.
void pressure_gradient_with_walls(const ParticleSet& s, const NeighbourList& nl,
                                  const CubicSplineKernel2D& kernel, const BoundaryMap& map,
                                  std::span<Real> gx_out, std::span<Real> gy_out,
                                  std::span<const Real> pair_F = {});

/// Where the repulsive force measures its distance from.
/// - WallParticles: from each wall particle [Monaghan1994] (the usual form).
///   Halfway between two wall particles a fluid particle is dx/2 from each,
///   the default cut-off: there the force vanishes, and a fast particle can
///   slip between them (measured where the jet of Fig. 5 hits the end wall).
/// - WallLines: from the solid's face, the line of its wall particles (the
///   boxes of BoundaryMap::solids_m): the same profile along the normal of
///   the nearest face, with no gap between particles; a particle already
///   inside is pushed out along the normal of the face it is nearest.
enum class RepulsionFrom { WallParticles, WallLines };
inline constexpr NameTable<RepulsionFrom, 2> kRepulsionForms{
    {{"wall_particles", RepulsionFrom::WallParticles}, {"wall_lines", RepulsionFrom::WallLines}}};
[[nodiscard]] inline RepulsionFrom repulsion_from_name(std::string_view name) {
  return choose_by_name("wall repulsion form", name, kRepulsionForms);
}
[[nodiscard]] inline const char* to_string(RepulsionFrom f) { return name_of(f, kRepulsionForms); }

/// What a fluid particle found inside a solid at the end of a step
/// (inside_a_solid: more than dx/2 beyond its wall line) does to the run.
/// - Fail (the default): the run stops, naming the particle (the
///   penetration check of simulation.hpp, with `run.penetration_limit`).
/// - PushOut: the particle is mirrored back across the face of the solid it
///   is nearest (the wall line, as far outside as it was inside), and the
///   part of its velocity into that face is removed (u.n = 0, the
///   no-penetration condition; nothing reflected, so no energy made); the
///   step then counts it. Not in the paper (errata E-22). Only particles
///   that would have failed the run move, so a run without penetrations is
///   the same to the bit with either choice.
enum class PenetrationResponse { Fail, PushOut };
inline constexpr NameTable<PenetrationResponse, 2> kPenetrationResponses{
    {{"fail", PenetrationResponse::Fail}, {"push_out", PenetrationResponse::PushOut}}};
[[nodiscard]] inline PenetrationResponse penetration_response_from_name(std::string_view name) {
  return choose_by_name("wall penetration response", name, kPenetrationResponses);
}

/// Parameters of the repulsive wall force [Monaghan1994, Eq. (3.4)].
struct WallRepulsion {
  Real D = 1.0;               ///< strength [m^2/s^2], about g times the water depth
  Real r0_over_dx = 0.5;      ///< cut-off distance r0 as a fraction of dx
  int p1 = 12, p2 = 4;        ///< exponents of [Monaghan1994]
  RepulsionFrom from = RepulsionFrom::WallLines;
};

/// Add the repulsive acceleration of wall particles on fluid particles to (ax, ay):
///   a_i += D [(r0/r)^p1 - (r0/r)^p2] r_ij / r^2   for r < r0,
/// with its magnitude capped at (r0 - r) / dt^2: over one step of dt the
/// force may push a particle back to r0 but not beyond (errata E-08). The
/// (r0/r)^12 term is built for the small steps of weakly compressible SPH;
/// at ISPH's dt = 1 ms a particle that strayed to r = 0.3 dx received a kick
/// of hundreds of m/s and blew up the gate run.
void add_wall_repulsion(const ParticleSet& s, const NeighbourList& nl, const WallRepulsion& rep,
                        Real dx, Real dt, std::span<Real> ax, std::span<Real> ay);

/// The same force measured from the faces of the solid boxes (RepulsionFrom::WallLines):
///   a_i += min(D [(r0/d)^p1 - (r0/d)^p2] / d, (r0 - d) / dt^2) n   for d < r0,
/// d the distance of particle i from the nearest point of a box (negative
/// inside it), n the unit normal pointing out of the box there.
void add_wall_line_repulsion(const ParticleSet& s, const BoundaryMap& map, const WallRepulsion& rep,
                             Real dx, Real dt, std::span<Real> ax, std::span<Real> ay);

/// Remove the fluid particles flagged in `remove` (one entry per particle)
/// from s, and renumber the boundary map to match. Throws
/// std::invalid_argument if a wall or dummy particle is flagged.
void remove_fluid_particles(ParticleSet& s, BoundaryMap& map, const std::vector<char>& remove);

/// Whether particle i is a fluid particle that has crossed into a solid by
/// more than half a lattice spacing beyond its wall-particle line (the
/// dummy zone).
[[nodiscard]] bool inside_a_solid(const ParticleSet& s, const BoundaryMap& map, std::size_t i);

/// Number of fluid particles inside a solid (inside_a_solid).
[[nodiscard]] std::size_t count_wall_penetrations(const ParticleSet& s, const BoundaryMap& map);

/// PenetrationResponse::PushOut: every fluid particle inside a solid
/// (inside_a_solid) is mirrored across the nearest face of the solid that
/// holds it, again from there if the image lies in another solid (a corner),
/// and its velocity component into each such face is set to zero. Returns
/// how many were moved.
std::size_t push_out_of_solids(ParticleSet& s, const BoundaryMap& map);

}  // namespace isph
