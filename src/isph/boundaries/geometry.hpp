/**
# Lattice geometries of the paper's scenes (§6)

Helpers that turn the dimensions of a tank, a gate or an orifice into the
boxes of lattice nodes of `LatticeGeometry` (boundaries.hpp). Lengths are in
metres and rounded to whole particle spacings; node (a, b) sits at
origin + (a dx, b dx), with the bed's wall line at b = 0 and the upstream
wall's at a = 0, so the first fluid node is (1, 1).

Where the solid's *face* lies relative to its wall particles is a choice
(scene key `walls.face`, errata E-25), and it decides where the scene's
dimensions are measured from:
- `wall_line` (the default, the reading of the reproduction): the face is
  the line of the wall particles. The origin is (0, 0), the upstream wall
  and the bed at x = 0 and y = 0, and a tank of N = round(L / dx) fluid
  columns is (N + 1) dx wide between its wall lines, its water of M rows
  (M + 1/2) dx deep: at dx = 3.5 mm the tank of §6.1 is 0.154 m long and
  its water 0.15225 m deep (E-18).
- `half_spacing`: the face lies half a spacing from the wall particles on
  the water's side, so that the fluid particles' volumes (dx^2 each) tile
  the scene's dimensions. The origin is (-dx/2, -dx/2): the upstream wall
  line at x = -dx/2, its face at 0; N columns fill 0 <= x <= N dx and M
  rows 0 <= y <= M dx, the scene's L and H to the lattice's rounding. Every face of the gate follows the
  same rule: the plate's wall lines half a spacing inside its faces (one
  node fewer across it), the lip's and the orifice's upper edge's one node
  higher, so that the faces land where the scene puts them, to the
  lattice's rounding.

The scene files (src/scene/scene.hpp) fill these structures; every choice the paper
leaves open (gate thickness, opening, downstream length) is a field here
and is recorded in paper/errata.md (E-14).
*/
#pragma once

#include "isph/boundaries/boundaries.hpp"

namespace isph {

/// Where a solid's face lies relative to its wall particles (walls.face).
enum class SolidFace { WallLine, HalfSpacing };
inline constexpr NameTable<SolidFace, 2> kSolidFaces{
    {{"wall_line", SolidFace::WallLine}, {"half_spacing", SolidFace::HalfSpacing}}};
[[nodiscard]] inline SolidFace solid_face_from_name(std::string_view name) {
  return choose_by_name("walls.face", name, kSolidFaces);
}
[[nodiscard]] inline const char* to_string(SolidFace f) { return name_of(f, kSolidFaces); }

/// A closed tank with an open top (the hydrostatic tank).
[[nodiscard]] LatticeGeometry tank_geometry(Real width, Real depth, Real wall_height, Real dx,
                                            SolidFace face = SolidFace::WallLine);

/// The §6.1 gate: a tank of `tank_length` holding water `depth` deep behind
/// a vertical plate (its upstream wall line the first node beyond the
/// water: at x = tank_length + dx with walls.face = wall_line), `gate_thickness` thick, whose lip is `opening` above
/// the bed and whose top is at `gate_top`; a horizontal bed continues
/// `downstream_length` beyond the plate and ends open, or at a vertical wall.
/// Variants: `gate = false` (the gate removed: a dry-bed dam break) and
/// `orifice = true` (the plate reaches the bed and has an opening
/// `orifice_height` high whose lower edge is `orifice_bottom` above the bed).
struct GateDimensions {
  Real tank_length = 0.15;       ///< §6.1
  Real depth = 0.15;             ///< §6.1
  Real wall_height = 0.35;       ///< height of the upstream tank wall
  bool gate = true;              ///< false: no plate (dam break)
  Real gate_top = 0.35;          ///< §6.1 "gate height" (errata E-14)
  Real opening = 0.035;          ///< bed to lip; not given by the paper (E-14)
  Real gate_thickness = 0.014;   ///< at least 4 dx so that each face has wall + 2 dummies (E-14)
  bool orifice = false;          ///< Fig. 10
  Real orifice_bottom = 0.055;   ///< Fig. 10: lower edge above the bed
  Real orifice_height = 0.045;   ///< Fig. 10
  Real downstream_length = 0.3;  ///< bed beyond the plate
  bool end_wall = false;         ///< a vertical wall at the end of the bed (Fig. 5)
  Real end_wall_height = 0.2;
  SolidFace face = SolidFace::WallLine;  ///< walls.face (errata E-25)
};
[[nodiscard]] LatticeGeometry gate_geometry(const GateDimensions& d, Real dx);

/// x of the plate's wall lines (upstream, downstream: the faces with
/// walls.face = wall_line, half a spacing outside them with half_spacing)
/// and of the end of the bed (the last fluid column's x plus one spacing) [m].
struct GateStations {
  Real gate_upstream = 0, gate_downstream = 0, bed_end = 0;
};
[[nodiscard]] GateStations gate_stations(const GateDimensions& d, Real dx);

/// How many particles `lay_particles` will lay for a geometry, bounded from
/// above in O(number of boxes), without laying any: the water boxes' nodes,
/// plus, for each solid box, its nodes within 3 lattice steps of the box's
/// own edge (only those can be within 3 steps of a flow node, the reach of
/// the wall and dummy rows) and within 3 steps of the flow box. Exact for
/// boxes that do not overlap; overlapping corners are counted twice. Used
/// to refuse a scene that would not fit in memory before anything is laid.
[[nodiscard]] double particle_count_bound(const LatticeGeometry& g);

/// The flow box of a geometry in metres.
[[nodiscard]] BoundaryMap::Box flow_box_m(const LatticeGeometry& g);

}  // namespace isph
