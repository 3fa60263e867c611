#include "isph/boundaries/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace isph {

namespace {
int nodes(Real length, Real dx) { return static_cast<int>(std::lround(length / dx)); }
// The lattice's origin: node (0, 0) on the faces (wall_line), or half a
// spacing behind them (half_spacing).
Vec2 origin_of(SolidFace face, Real dx) {
  return face == SolidFace::HalfSpacing ? Vec2{-0.5 * dx, -0.5 * dx} : Vec2{0, 0};
}
}  // namespace

LatticeGeometry tank_geometry(Real width, Real depth, Real wall_height, Real dx, SolidFace face) {
  if (!(dx > 0) || !(width > 0) || !(depth > 0) || !(wall_height >= depth)) {
    throw std::invalid_argument("tank_geometry: need dx, width, depth > 0 and wall_height >= depth");
  }
  const int nw = nodes(width, dx), nd = nodes(depth, dx), nh = nodes(wall_height, dx);
  LatticeGeometry g;
  g.dx = dx;
  g.origin = origin_of(face, dx);
  // Fluid nodes a = 1..nw, b = 1..nd; wall lines at a = 0, a = nw + 1, b = 0
  // (the same nodes for either face: only the origin moves).
  g.flow = {1, 1, nw, nh};
  g.solids = {{-2, -2, 0, nh}, {nw + 1, -2, nw + 3, nh}, {-2, -2, nw + 3, 0}};
  g.water = {{1, 1, nw, nd}};
  return g;
}

LatticeGeometry gate_geometry(const GateDimensions& d, Real dx) {
  const int nw = nodes(d.tank_length, dx), nd = nodes(d.depth, dx), nh = nodes(d.wall_height, dx);
  const bool half = d.face == SolidFace::HalfSpacing;
  // A face whose water is below or to the left of it (the lip, the
  // orifice's upper edge, the plate's upstream face) has its wall line
  // half a spacing beyond it with half_spacing: one node further.
  const int n_open = nodes(d.opening, dx) + (half ? 1 : 0), n_top = nodes(d.gate_top, dx);
  const int n_thick = nodes(d.gate_thickness, dx) + (half ? 0 : 1);  // nodes across the plate
  const int n_down = nodes(d.downstream_length, dx);
  const int n_ob = nodes(d.orifice_bottom, dx);
  const int n_ot = nodes(d.orifice_bottom + d.orifice_height, dx) + (half ? 1 : 0);
  const char* thick_rule = half ? "5 dx with walls.face = half_spacing" : "4 dx";
  std::ostringstream why;
  if (!(dx > 0)) why << "dx must be positive";
  else if (nw < 3 || nd < 3) why << "tank_length and depth must span at least 3 dx";
  else if (nh < nd) why << "the tank wall must be at least as high as the water";
  else if (n_down < 3) why << "downstream_length must span at least 3 dx";
  else if (d.gate && n_thick < 5) why << "gate_thickness " << d.gate_thickness << " m is below " << thick_rule << ": the faces would share dummies";
  else if (d.gate && n_top <= nd) why << "gate_top must be above the water";
  else if (d.gate && !d.orifice && n_open < 3) why << "opening " << d.opening << " m leaves fewer than 2 particle rows under the lip";
  else if (d.gate && !d.orifice && n_open >= nd) why << "opening " << d.opening << " m is not below the water depth " << d.depth << " m";
  else if (d.gate && d.orifice && n_ob < 1) why << "the orifice overlaps the bed";
  else if (d.gate && d.orifice && n_ot - n_ob < 3) why << "the orifice leaves fewer than 2 particle rows";
  else if (d.gate && d.orifice && n_ot >= n_top) why << "the orifice reaches the top of the gate";
  if (!why.str().empty()) throw std::invalid_argument("gate_geometry: " + why.str());

  LatticeGeometry g;
  g.dx = dx;
  g.origin = origin_of(d.face, dx);
  const int gate_a0 = nw + 1, gate_a1 = nw + n_thick;
  const int end_a = (d.gate ? gate_a1 : nw) + n_down;
  const int top = std::max({nh, d.gate ? n_top : 0, d.end_wall ? nodes(d.end_wall_height, dx) : 0});
  g.flow = {1, 1, end_a, top};
  g.solids = {{-2, -2, 0, nh}, {-2, -2, end_a + (d.end_wall ? 3 : 0), 0}};  // upstream wall, bed
  if (d.gate && !d.orifice) g.solids.push_back({gate_a0, n_open, gate_a1, n_top});  // lip at b = n_open
  if (d.gate && d.orifice) {
    g.solids.push_back({gate_a0, 1, gate_a1, n_ob});    // below the orifice
    g.solids.push_back({gate_a0, n_ot, gate_a1, n_top});  // above it
  }
  if (d.end_wall) g.solids.push_back({end_a + 1, -2, end_a + 3, nodes(d.end_wall_height, dx)});
  g.water = {{1, 1, nw, nd}};
  return g;
}

GateStations gate_stations(const GateDimensions& d, Real dx) {
  const bool half = d.face == SolidFace::HalfSpacing;
  const int nw = nodes(d.tank_length, dx), n_thick = nodes(d.gate_thickness, dx) + (half ? 0 : 1);
  const int n_down = nodes(d.downstream_length, dx);
  const Real x0 = origin_of(d.face, dx).x;
  GateStations st;
  st.gate_upstream = x0 + (nw + 1) * dx;
  st.gate_downstream = d.gate ? x0 + (nw + n_thick) * dx : st.gate_upstream;
  st.bed_end = x0 + ((d.gate ? nw + n_thick : nw) + n_down) * dx;
  return st;
}

namespace {
// Nodes of box `b` that also lie in box `c` (as a double: no overflow).
double common_nodes(const NodeBox& b, const NodeBox& c) {
  const double na = std::min(b.a1, c.a1) - std::max(b.a0, c.a0) + 1.0;
  const double nb = std::min(b.b1, c.b1) - std::max(b.b0, c.b0) + 1.0;
  return na > 0 && nb > 0 ? na * nb : 0.0;
}
}  // namespace

double particle_count_bound(const LatticeGeometry& g) {
  constexpr int kReach = 3;  // wall row + 2 dummy rows (lay_particles)
  double n = 0;
  for (const auto& w : g.water) n += common_nodes(w, w);
  const NodeBox near_flow{g.flow.a0 - kReach, g.flow.b0 - kReach, g.flow.a1 + kReach, g.flow.b1 + kReach};
  for (const auto& box : g.solids) {
    const NodeBox core{box.a0 + kReach, box.b0 + kReach, box.a1 - kReach, box.b1 - kReach};
    n += common_nodes(box, near_flow) - (core.empty() ? 0.0 : common_nodes(core, near_flow));
  }
  return n;
}

BoundaryMap::Box flow_box_m(const LatticeGeometry& g) {
  return {g.origin.x + g.flow.a0 * g.dx, g.origin.y + g.flow.b0 * g.dx,
          g.origin.x + g.flow.a1 * g.dx, g.origin.y + g.flow.b1 * g.dx};
}

}  // namespace isph
