// Tests of src/isph/boundaries/boundaries.hpp and geometry.hpp: the wall and dummy
// particles of §3.5 and the repulsive wall force.
#include "isph/boundaries/boundaries.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "isph/boundaries/geometry.hpp"
#include "isph/sph/sph_operators.hpp"

namespace isph {
namespace {

constexpr Real kDx = 0.0035;

struct Laid {
  ParticleSet s;
  BoundaryMap map;
  explicit Laid(const LatticeGeometry& g) { map = lay_particles(g, FluidProperties{}, s); }
  // Index of the particle at node (a, b), or -1.
  long at(int a, int b) const {
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (std::abs(s.x[i] - a * kDx) < 1e-9 && std::abs(s.y[i] - b * kDx) < 1e-9) return static_cast<long>(i);
    }
    return -1;
  }
};

// Property: a tank is lined by one row of wall particles and two rows of
// dummies behind it (§3.5, Fig. 3), the concave corner node is a wall
// particle, and deeper nodes are left out.
TEST(LayParticles, TankHasWallRowAndTwoDummyRowsSec35) {
  const Laid t(tank_geometry(10 * kDx, 6 * kDx, 8 * kDx, kDx));
  EXPECT_EQ(t.s.kind[static_cast<std::size_t>(t.at(0, 0))], ParticleKind::Wall);   // concave corner
  EXPECT_EQ(t.s.kind[static_cast<std::size_t>(t.at(5, 0))], ParticleKind::Wall);   // bed
  EXPECT_EQ(t.s.kind[static_cast<std::size_t>(t.at(5, -1))], ParticleKind::Dummy);
  EXPECT_EQ(t.s.kind[static_cast<std::size_t>(t.at(5, -2))], ParticleKind::Dummy);
  EXPECT_EQ(t.s.kind[static_cast<std::size_t>(t.at(-2, -2))], ParticleKind::Dummy);  // corner quadrant
  EXPECT_EQ(t.s.kind[static_cast<std::size_t>(t.at(0, 8))], ParticleKind::Wall);     // wall top
  EXPECT_EQ(t.at(5, 1) >= 0 && t.s.kind[static_cast<std::size_t>(t.at(5, 1))] == ParticleKind::Fluid, true);
  std::size_t fluid = 0, wall = 0, dummy = 0;
  for (const auto k : t.s.kind) (k == ParticleKind::Fluid ? fluid : k == ParticleKind::Wall ? wall : dummy)++;
  EXPECT_EQ(fluid, 10U * 6U);
  EXPECT_EQ(wall, 10U + 2U * 9U);         // bed 1..10, corners and sides 0..8 twice
  EXPECT_EQ(dummy, 2U * 16U + 2U * 2U * 9U);  // two bed rows a = -2..13; side columns b = 0..8
}

// Property: every dummy copies a wall particle within two lattice steps,
// the nearest one (at a straight wall: the one straight across).
TEST(LayParticles, DummiesMirrorTheNearestWallParticleSec35) {
  const Laid t(tank_geometry(10 * kDx, 6 * kDx, 8 * kDx, kDx));
  for (std::size_t i = 0; i < t.s.size(); ++i) {
    const Index w = t.map.mirror[i];
    if (t.s.kind[i] != ParticleKind::Dummy) {
      EXPECT_EQ(w, i);
      continue;
    }
    EXPECT_EQ(t.s.kind[w], ParticleKind::Wall);
    EXPECT_LE(std::hypot(t.s.x[i] - t.s.x[w], t.s.y[i] - t.s.y[w]), 2.0 * std::sqrt(2.0) * kDx + 1e-12);
  }
  EXPECT_EQ(t.map.mirror[static_cast<std::size_t>(t.at(5, -2))], static_cast<Index>(t.at(5, 0)));
  EXPECT_EQ(t.map.mirror[static_cast<std::size_t>(t.at(-2, 4))], static_cast<Index>(t.at(0, 4)));
  EXPECT_EQ(t.map.mirror[static_cast<std::size_t>(t.at(-2, -2))], static_cast<Index>(t.at(0, 0)));
}

// Property: the gate lip is a convex corner wrapped by wall particles with a
// full quadrant of dummies, and the plate (5 nodes thick) has a wall row on
// each face and dummies inside.
TEST(LayParticles, GateLipIsAConvexCornerWithDummiesSec35) {
  GateDimensions d;
  d.tank_length = 10 * kDx;
  d.depth = 8 * kDx;
  d.opening = 4 * kDx;
  d.gate_top = 12 * kDx;
  d.gate_thickness = 4 * kDx;
  d.downstream_length = 6 * kDx;
  const Laid t(gate_geometry(d, kDx));
  // Plate nodes a = 11..15, from b = 4 (the lip) up.
  EXPECT_EQ(t.s.kind[static_cast<std::size_t>(t.at(11, 4))], ParticleKind::Wall);  // upstream lip corner
  EXPECT_EQ(t.s.kind[static_cast<std::size_t>(t.at(15, 4))], ParticleKind::Wall);  // downstream lip corner
  EXPECT_EQ(t.s.kind[static_cast<std::size_t>(t.at(13, 4))], ParticleKind::Wall);  // underside of the lip
  EXPECT_EQ(t.s.kind[static_cast<std::size_t>(t.at(13, 6))], ParticleKind::Dummy);  // inside the plate
  EXPECT_EQ(t.s.kind[static_cast<std::size_t>(t.at(12, 6))], ParticleKind::Dummy);
  EXPECT_EQ(t.s.kind[static_cast<std::size_t>(t.at(11, 8))], ParticleKind::Wall);
  EXPECT_EQ(t.at(13, 3) >= 0, false);  // under the lip: flow, no water at t = 0 outside the tank
}

// Property (walls.face = half_spacing, errata E-25): the solid faces lie half
// a spacing from the wall particles on the water's side, so the fluid
// particles' volumes tile the scene's dimensions exactly: the tank's water
// fills 0 <= x <= L and 0 <= y <= H (first column and row at dx/2, the last
// at L - dx/2 and H - dx/2, the wall lines at -dx/2 and L + dx/2), where
// with the wall-line face (the default) the same nodes sit at whole
// spacings and the faces are the wall lines 0 and L + dx. Tolerance: 1e-12
// m, the round-off of node * dx.
TEST(SolidFace, HalfSpacingFacesPutTheTanksWaterWhereTheSceneSaysE25) {
  constexpr Real L = 10 * kDx, H = 6 * kDx;
  for (const SolidFace face : {SolidFace::WallLine, SolidFace::HalfSpacing}) {
    ParticleSet s;
    (void)lay_particles(tank_geometry(L, H, 8 * kDx, kDx, face), FluidProperties{}, s);
    Real fx0 = 1, fx1 = -1, fy0 = 1, fy1 = -1, wx0 = 1, wx1 = -1, wy0 = 1;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.kind[i] == ParticleKind::Fluid) {
        fx0 = std::min(fx0, s.x[i]), fx1 = std::max(fx1, s.x[i]);
        fy0 = std::min(fy0, s.y[i]), fy1 = std::max(fy1, s.y[i]);
      } else if (s.kind[i] == ParticleKind::Wall) {
        wx0 = std::min(wx0, s.x[i]), wx1 = std::max(wx1, s.x[i]), wy0 = std::min(wy0, s.y[i]);
      }
    }
    const Real gap = face == SolidFace::HalfSpacing ? 0.5 * kDx : kDx;  // first fluid node from its face
    const Real wall = face == SolidFace::HalfSpacing ? -0.5 * kDx : 0.0;  // the wall line behind the face
    EXPECT_NEAR(fx0, gap, 1e-12) << to_string(face);
    EXPECT_NEAR(fy0, gap, 1e-12) << to_string(face);
    EXPECT_NEAR(fx1, gap + L - kDx, 1e-12) << to_string(face);
    EXPECT_NEAR(fy1 + 0.5 * kDx, H + (face == SolidFace::HalfSpacing ? 0 : 0.5 * kDx), 1e-12) << to_string(face);
    EXPECT_NEAR(wx0, wall, 1e-12) << to_string(face);
    EXPECT_NEAR(wy0, wall, 1e-12) << to_string(face);
    EXPECT_NEAR(wx1, L + (face == SolidFace::HalfSpacing ? 0.5 * kDx : kDx), 1e-12) << to_string(face);
  }
}

// Property: with half_spacing every face of the gate lands where the scene
// puts it (upstream face at L, downstream face at L + t, lip at the
// opening; the orifice's edges at its bottom and top): each wall line half
// a spacing beyond its face, away from the water; a plate of 4 dx would
// leave its faces sharing a dummy and is refused, naming the rule.
TEST(SolidFace, HalfSpacingFacesPutTheGatesFacesWhereTheSceneSaysE25) {
  GateDimensions d;
  d.tank_length = 10 * kDx;
  d.depth = 8 * kDx;
  d.opening = 3 * kDx;
  d.gate_top = 12 * kDx;
  d.gate_thickness = 5 * kDx;
  d.downstream_length = 6 * kDx;
  d.face = SolidFace::HalfSpacing;
  const LatticeGeometry g = gate_geometry(d, kDx);
  ASSERT_EQ(g.solids.size(), 3U);  // upstream wall, bed, plate
  const NodeBox& plate = g.solids[2];
  const auto x = [&](int a) { return g.origin.x + a * kDx; };
  const auto y = [&](int b) { return g.origin.y + b * kDx; };
  EXPECT_NEAR(x(plate.a0) - 0.5 * kDx, d.tank_length, 1e-12);                     // upstream face
  EXPECT_NEAR(x(plate.a1) + 0.5 * kDx, d.tank_length + d.gate_thickness, 1e-12);  // downstream face
  EXPECT_NEAR(y(plate.b0) - 0.5 * kDx, d.opening, 1e-12);                         // the lip
  const GateStations st = gate_stations(d, kDx);
  EXPECT_NEAR(st.gate_upstream, x(plate.a0), 1e-12);  // the stations are the wall lines
  EXPECT_NEAR(st.gate_downstream, x(plate.a1), 1e-12);
  d.orifice = true;
  d.orifice_bottom = 2 * kDx;
  d.orifice_height = 3 * kDx;
  const LatticeGeometry o = gate_geometry(d, kDx);
  ASSERT_EQ(o.solids.size(), 4U);  // upstream wall, bed, below and above the orifice
  EXPECT_NEAR(o.origin.y + o.solids[2].b1 * kDx + 0.5 * kDx, d.orifice_bottom, 1e-12);
  EXPECT_NEAR(o.origin.y + o.solids[3].b0 * kDx - 0.5 * kDx, d.orifice_bottom + d.orifice_height, 1e-12);
  d.orifice = false;
  d.gate_thickness = 4 * kDx;
  try {
    (void)gate_geometry(d, kDx);
    ADD_FAILURE() << "a 4 dx plate with half-spacing faces was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("below 5 dx with walls.face = half_spacing"), std::string::npos) << e.what();
  }
}

// Property: wall + two dummy rows complete the support of every fluid
// particle next to a wall, so their summation density (Eq. 2) equals that of
// the deep interior — along straight walls, in the concave tank corners and
// next to the convex corners of a plate hanging into the water. (The top two
// rows are left out: above them there is air, not wall.)
TEST(LayParticles, NearWallDensityEqualsInteriorDensitySec35) {
  LatticeGeometry g = tank_geometry(12 * kDx, 12 * kDx, 12 * kDx, kDx);
  g.solids.push_back({6, 6, 9, 12});  // a plate hanging into the water: two convex corners
  g.water = {{1, 1, 12, 5}, {1, 6, 5, 12}, {10, 6, 12, 12}};
  ParticleSet s;
  const BoundaryMap map = lay_particles(g, FluidProperties{}, s);
  const CubicSplineKernel2D kernel(1.2 * kDx);
  CellLinkedList cells(kernel.support_radius());
  cells.build(s.x, s.y);
  NeighbourList nl;
  cells.find_neighbours(s.x, s.y, nl);
  std::vector<Real> rho(s.size());
  density_summation(s, nl, kernel, rho);
  const Real interior = 999.757306732231;  // lattice value at h = 1.2 dx (sph_operators_test)
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] != ParticleKind::Fluid || s.y[i] > 10.5 * kDx) continue;
    EXPECT_NEAR(rho[i], interior, 1e-9) << "fluid particle at (" << s.x[i] / kDx << ", " << s.y[i] / kDx << ") dx";
  }
}

// Property: water placed inside a solid is refused with a message naming the node.
TEST(LayParticles, RejectsWaterInsideASolidSec35) {
  LatticeGeometry g = tank_geometry(5 * kDx, 5 * kDx, 6 * kDx, kDx);
  g.water.push_back({0, 2, 0, 2});
  ParticleSet s;
  try {
    (void)lay_particles(g, FluidProperties{}, s);
    FAIL() << "water in a wall was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inside a solid"), std::string::npos) << e.what();
  }
}

// Property: the repulsion of [Monaghan1994] vanishes at and beyond r0, pushes
// a fluid particle away from a wall particle inside r0, has the printed
// magnitude D [(r0/r)^12 - (r0/r)^4] / r, and is capped at (r0 - r)/dt^2.
TEST(WallRepulsion, RepelsInsideCutOffOnlyMonaghan1994) {
  ParticleSet s;
  s.add(0.0, 0.0, 1.0, 1000.0, ParticleKind::Wall);
  s.add(0.0, 0.3 * kDx, 1.0, 1000.0, ParticleKind::Fluid);  // r = 0.3 dx < r0 = 0.5 dx
  s.add(0.6 * kDx, 0.0, 1.0, 1000.0, ParticleKind::Fluid);  // r = 0.6 dx > r0
  CellLinkedList cells(2.4 * kDx);
  cells.build(s.x, s.y);
  NeighbourList nl;
  cells.find_neighbours(s.x, s.y, nl);
  std::vector<Real> ax(3, 0.0), ay(3, 0.0);
  const WallRepulsion rep;
  add_wall_repulsion(s, nl, rep, kDx, 1e-5, ax, ay);  // dt = 10 us: cap 7e6 m/s^2, inactive
  const Real r = 0.3 * kDx, q = 0.5 / 0.3;
  EXPECT_NEAR(ay[1], rep.D * (std::pow(q, 12) - std::pow(q, 4)) / r, 1e-9 * std::abs(ay[1]));
  // At dt = 1 ms the cap (r0 - r)/dt^2 = 700 m/s^2 takes over from 4.3e5 m/s^2.
  std::fill(ay.begin(), ay.end(), 0.0);
  add_wall_repulsion(s, nl, rep, kDx, 1e-3, ax, ay);
  EXPECT_NEAR(ay[1], (0.5 - 0.3) * kDx / 1e-6, 1e-9);
  EXPECT_GT(ay[1], 0.0);
  EXPECT_EQ(ax[1], 0.0);
  EXPECT_EQ(ax[2], 0.0);
  EXPECT_EQ(ax[0], 0.0);  // walls feel nothing
}

// Property: the repulsion measured from the wall lines (the solids' faces)
// is zero for a particle on the lattice (a spacing from the wall line),
// pushes a particle halfway between two wall particles (where the
// particle-based force vanishes: it is r0 = dx/2 from both), has Monaghan's
// magnitude along the face normal, and pushes a particle that is inside a
// solid out through its nearest face, to r0 in one step (the cap).
TEST(WallRepulsion, WallLinesLeaveNoGapBetweenWallParticles) {
  Laid t(tank_geometry(6 * kDx, 4 * kDx, 6 * kDx, kDx));
  auto& s = t.s;
  WallRepulsion rep;
  rep.from = RepulsionFrom::WallLines;
  const auto on_lattice = static_cast<std::size_t>(t.at(3, 1));  // dx above the bed line
  const auto mid_gap = static_cast<std::size_t>(t.at(2, 1));
  const auto inside = static_cast<std::size_t>(t.at(4, 2));
  s.x[mid_gap] += 0.5 * kDx;  // between two bed particles, on the bed line: a gap of the particle form
  s.y[mid_gap] = 0.0;
  s.y[inside] = -0.8 * kDx;  // among the dummies, 0.8 dx under the bed line
  CellLinkedList cells(2.4 * kDx);
  cells.build(s.x, s.y);
  NeighbourList nl;
  cells.find_neighbours(s.x, s.y, nl);
  std::vector<Real> ax(s.size(), 0.0), ay(s.size(), 0.0);
  add_wall_repulsion(s, nl, WallRepulsion{}, kDx, 1e-3, ax, ay);
  EXPECT_EQ(ay[mid_gap], 0.0);  // the particle form: exactly r0 from both wall particles
  std::fill(ay.begin(), ay.end(), 0.0);
  add_wall_line_repulsion(s, t.map, rep, kDx, 1e-3, ax, ay);
  EXPECT_EQ(ay[on_lattice], 0.0);
  EXPECT_EQ(ax[on_lattice], 0.0);
  EXPECT_NEAR(ay[mid_gap], 0.5 * kDx / 1e-6, 1e-9);          // d = 0: the cap, r0 / dt^2
  EXPECT_NEAR(ay[inside], (0.5 + 0.8) * kDx / 1e-6, 1e-9);   // out to r0 in one step of 1 ms
  EXPECT_EQ(ax[inside], 0.0);
  // Outside, between 0 and r0: Monaghan's magnitude where the cap is inactive.
  std::fill(ay.begin(), ay.end(), 0.0);
  s.y[mid_gap] = 0.3 * kDx;
  add_wall_line_repulsion(s, t.map, rep, kDx, 1e-5, ax, ay);
  const Real d = 0.3 * kDx, q = 0.5 / 0.3;
  EXPECT_NEAR(ay[mid_gap], rep.D * (std::pow(q, 12) - std::pow(q, 4)) / d, 1e-9 * ay[mid_gap]);
}

// Property: a fluid particle that has crossed half a spacing past the wall
// line into the dummy rows is counted as a penetration; one on the fluid
// side, even close to the wall, is not.
TEST(WallPenetration, CountsFluidInsideSolidsSec35) {
  Laid t(tank_geometry(6 * kDx, 4 * kDx, 6 * kDx, kDx));
  EXPECT_EQ(count_wall_penetrations(t.s, t.map), 0U);
  const auto i = static_cast<std::size_t>(t.at(3, 1));
  t.s.y[i] = 0.2 * kDx;  // close to the bed, still above its wall line
  EXPECT_EQ(count_wall_penetrations(t.s, t.map), 0U);
  t.s.y[i] = -1.0 * kDx;  // among the dummies
  EXPECT_EQ(count_wall_penetrations(t.s, t.map), 1U);
}

// Property (E-22): push_out mirrors a particle found inside a solid across
// the nearest face (as far outside as it was inside), removes the part of
// its velocity into that face and keeps the rest; in a corner of the tank
// it is mirrored through both faces. A particle not inside (even within
// half a spacing of the wall line, which is no penetration) is not touched.
TEST(WallPenetration, PushOutMirrorsThroughTheNearestFaceE22) {
  Laid t(tank_geometry(6 * kDx, 4 * kDx, 6 * kDx, kDx));
  const auto in = static_cast<std::size_t>(t.at(3, 1));
  const auto leaving = static_cast<std::size_t>(t.at(4, 2));
  const auto shallow = static_cast<std::size_t>(t.at(2, 2));
  const auto corner = static_cast<std::size_t>(t.at(1, 3));
  t.s.y[in] = -0.8 * kDx;
  t.s.vx[in] = 0.3;
  t.s.vy[in] = -1.0;
  t.s.y[leaving] = -0.9 * kDx;
  t.s.vy[leaving] = 0.2;  // already moving out: kept
  t.s.y[shallow] = -0.3 * kDx;  // inside the wall line by less than dx / 2
  t.s.vy[shallow] = -0.5;
  t.s.x[corner] = -0.7 * kDx;
  t.s.y[corner] = -0.9 * kDx;
  t.s.vx[corner] = -1.0;
  t.s.vy[corner] = -1.0;
  ASSERT_EQ(count_wall_penetrations(t.s, t.map), 3U);
  const ParticleSet before = t.s;
  EXPECT_EQ(push_out_of_solids(t.s, t.map), 3U);
  EXPECT_EQ(count_wall_penetrations(t.s, t.map), 0U);
  // Mirrors of a few spacings: exact to the rounding of 2 d added to x.
  const Real tol = 1e-15;
  EXPECT_NEAR(t.s.y[in], 0.8 * kDx, tol);
  EXPECT_EQ(t.s.x[in], before.x[in]);
  EXPECT_EQ(t.s.vx[in], 0.3);
  EXPECT_EQ(t.s.vy[in], 0.0);
  EXPECT_NEAR(t.s.y[leaving], 0.9 * kDx, tol);
  EXPECT_EQ(t.s.vy[leaving], 0.2);
  EXPECT_NEAR(t.s.x[corner], 0.7 * kDx, tol);
  EXPECT_NEAR(t.s.y[corner], 0.9 * kDx, tol);
  EXPECT_EQ(t.s.vx[corner], 0.0);
  EXPECT_EQ(t.s.vy[corner], 0.0);
  for (std::size_t i = 0; i < t.s.size(); ++i) {
    if (i == in || i == leaving || i == corner) continue;
    EXPECT_EQ(t.s.x[i], before.x[i]) << i;
    EXPECT_EQ(t.s.y[i], before.y[i]) << i;
    EXPECT_EQ(t.s.vy[i], before.vy[i]) << i;
  }
  EXPECT_EQ(push_out_of_solids(t.s, t.map), 0U);  // nothing left inside
}

}  // namespace
}  // namespace isph
