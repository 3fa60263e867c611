#include "scene/domain_reach.hpp"

#include <algorithm>
#include <cmath>

namespace isph {

namespace {

// Whole spacings from `from` that cover `to` (at least the rounding of the
// geometry's own lround, so that a laid length is exactly n dx).
int spacings_to_cover(Real from, Real to, Real dx) { return static_cast<int>(std::ceil((to - from) / dx - 1e-9)); }
int nodes(Real length, Real dx) { return static_cast<int>(std::lround(length / dx)); }
// The lattice origin's y (geometry.cpp): the bed's wall line, dx/2 below the face with half_spacing.
Real origin_y(SolidFace face, Real dx) { return face == SolidFace::HalfSpacing ? -0.5 * dx : 0.0; }

// [Ritter1892]: U = 2 sqrt(g H), D = U T; the surface of the water at
// t = 0 is half a spacing above its top row, its edge half a spacing past
// its last column.
DomainReach reach_of(Real depth, Real dx, Real y0, Real gravity, Real end_time) {
  DomainReach r;
  r.speed = 2 * std::sqrt(std::abs(gravity) * depth);
  r.distance = r.speed * end_time;
  r.water_top = y0 + (nodes(depth, dx) + 0.5) * dx;
  return r;
}

// A height h (above y = 0, laid as nodes(h) rows from the origin y0) lowered
// to the reach: the rows up to water_top + D + support. Returns whether it cut.
bool lower_to_reach(Real& height, const DomainReach& r, Real y0, Real dx, Real support) {
  const int needed = spacings_to_cover(y0, r.water_top + r.distance + support, dx);
  if (nodes(height, dx) <= needed) return false;
  height = needed * dx;
  return true;
}

}  // namespace

DomainReach lay_gate_by_reach(GateDimensions& d, Real dx, Real support, Real gravity, Real end_time) {
  const GateStations st = gate_stations(d, dx);
  const Real y0 = origin_y(d.face, dx);
  DomainReach r = reach_of(d.depth, dx, y0, gravity, end_time);
  r.water_edge = st.gate_upstream - 0.5 * dx;
  r.scene_bed_end = r.laid_bed_end = st.bed_end;
  auto top_of = [&] { return std::max({d.wall_height, d.gate ? d.gate_top : 0.0, d.end_wall ? d.end_wall_height : 0.0}); };
  r.scene_top = top_of();  // before the end wall may go with the bed
  // The bed: its last node at the reach plus the support.
  const Real bed_start = st.bed_end - nodes(d.downstream_length, dx) * dx;
  const int needed = spacings_to_cover(bed_start, r.water_edge + r.distance + support, dx);
  if (needed < nodes(d.downstream_length, dx)) {
    d.downstream_length = std::max(needed, 3) * dx;  // the geometry's own least bed
    r.end_wall_left_out = d.end_wall;
    d.end_wall = false;
    r.x = r.water_edge + r.distance;
    r.laid_bed_end = gate_stations(d, dx).bed_end;
  }
  // The walls: every top the scene states, lowered to the same reach.
  bool lowered = lower_to_reach(d.wall_height, r, y0, dx, support);
  if (d.gate) lowered = lower_to_reach(d.gate_top, r, y0, dx, support) || lowered;
  if (d.end_wall) lowered = lower_to_reach(d.end_wall_height, r, y0, dx, support) || lowered;
  if (lowered) r.y = r.water_top + r.distance;
  r.laid_top = top_of();
  return r;
}

DomainReach lay_tank_by_reach(Real depth, Real& wall_height, Real dx, SolidFace face, Real support, Real gravity,
                              Real end_time) {
  const Real y0 = origin_y(face, dx);
  DomainReach r = reach_of(depth, dx, y0, gravity, end_time);
  r.water_edge = r.x;  // closed on both sides: nothing to cut in x
  r.scene_top = wall_height;
  if (lower_to_reach(wall_height, r, y0, dx, support)) r.y = r.water_top + r.distance;
  r.laid_top = wall_height;
  return r;
}

}  // namespace isph
