// Tests of src/scene/domain_reach.hpp: with domain.lay = reach the solids
// are laid only as far as the water can go by end_time, the paper's scenes
// lose nothing, a cut changes no result, and a run that outruns the bound
// fails by name.
#include "scene/domain_reach.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "isph/simulation/simulation.hpp"
#include "scene/run_scene.hpp"
#include "scene/scene.hpp"

namespace isph {
namespace {

const std::string kScenes = std::string(ISPH_SOURCE_DIR) + "/reproduce/scenes/";

SceneSetup setup_of(const std::string& name, std::vector<std::string> sets) {
  return build_setup(load_scene(kScenes + name, sets));
}

bool same_boxes(const LatticeGeometry& a, const LatticeGeometry& b) {
  auto same = [](const NodeBox& p, const NodeBox& q) {
    return p.a0 == q.a0 && p.b0 == q.b0 && p.a1 == q.a1 && p.b1 == q.b1;
  };
  if (!same(a.flow, b.flow) || a.solids.size() != b.solids.size() || a.water.size() != b.water.size()) return false;
  for (std::size_t k = 0; k < a.solids.size(); ++k) {
    if (!same(a.solids[k], b.solids[k])) return false;
  }
  return same(a.water.front(), b.water.front());
}

// Property: the dam break's bed (0.45 m past the column, to x = 0.602 m)
// is laid to Ritter's reach plus the kernel support and no further, in
// whole spacings: its last node within one spacing past x_w + 2 sqrt(g H)
// T + 2h, x_w the water's edge half a spacing past its last column. The
// water is the same, and the particles left out are the bed's three rows
// (wall and two dummies) over the columns cut.
TEST(DomainReach, TheDamBreaksBedIsLaidToRittersReachAndNoFurther) {
  const SceneSetup reach = setup_of("dam_break.json", {});
  const SceneSetup scene = setup_of("dam_break.json", {"domain.lay=scene"});
  const Real dx = reach.params.dx, support = 2 * reach.params.h();
  const DomainReach& r = reach.reach;
  EXPECT_NEAR(r.speed, 2 * std::sqrt(9.81 * 0.15), 1e-12);
  EXPECT_NEAR(r.distance, r.speed * 0.14, 1e-12);
  EXPECT_NEAR(r.water_edge, (43 + 0.5) * dx, 1e-12);  // 0.15 m / 3.5 mm = 43 columns
  ASSERT_TRUE(r.cut());
  EXPECT_NEAR(r.x, r.water_edge + r.distance, 1e-12);
  EXPECT_EQ(r.y, std::numeric_limits<Real>::infinity()) << "the walls' tops are within the reach: not lowered";
  EXPECT_GE(reach.stations.bed_end, r.x + support - 1e-12);
  EXPECT_LT(reach.stations.bed_end, r.x + support + dx);
  EXPECT_NEAR(scene.stations.bed_end, r.scene_bed_end, 1e-12);
  EXPECT_NEAR(reach.stations.bed_end, r.laid_bed_end, 1e-12);
  EXPECT_NEAR(reach.params.reach_x, r.x, 0.0);
  EXPECT_EQ(scene.params.reach_x, std::numeric_limits<Real>::infinity());

  ParticleSet a, b;
  (void)lay_particles(reach.geometry, reach.params.fluid, a);
  (void)lay_particles(scene.geometry, scene.params.fluid, b);
  auto fluid = [](const ParticleSet& s) { return std::count(s.kind.begin(), s.kind.end(), ParticleKind::Fluid); };
  EXPECT_EQ(fluid(a), fluid(b));
  const long columns_cut = std::lround((scene.stations.bed_end - reach.stations.bed_end) / dx);
  EXPECT_EQ(columns_cut, 29);  // 0.602 m to 0.5005 m
  EXPECT_EQ(static_cast<long>(b.size() - a.size()), 3 * columns_cut);
}

// Property: nothing of the paper's gate, orifice and Fig. 5 scenes, of the
// Koshizuka & Oka tank and of the tank at rest lies beyond the reach at
// their end times: the two ways of laying them give the same boxes.
TEST(DomainReach, ThePapersScenesLoseNothing) {
  for (const char* name : {"gate.json", "orifice.json", "gate_wall.json", "ko_dam_break.json", "hydrostatic_tank.json"}) {
    const SceneSetup reach = setup_of(name, {});
    const SceneSetup scene = setup_of(name, {"domain.lay=scene"});
    EXPECT_FALSE(reach.reach.cut()) << name;
    EXPECT_TRUE(same_boxes(reach.geometry, scene.geometry)) << name;
  }
}

// Property: a run much shorter than the scene's (the gate to 0.04 s: D =
// 0.097 m) lowers the walls and the gate's top too, to the surface plus D
// plus the support, and shortens the bed; the tank at rest to 0.02 s lowers
// its walls; half-spacing faces move the bound with the origin.
TEST(DomainReach, AShortRunLowersTheWallsAndTheGate) {
  for (const char* face : {"wall_line", "half_spacing"}) {
    const SceneSetup s =
        setup_of("gate.json", {"numerics.end_time=0.04", "numerics.output_times=[0]", std::string("walls.face=") + face,
                               "numerics.dx=0.0025", "gate.thickness=0.015"});
    const Real dx = s.params.dx, support = 2 * s.params.h();
    const DomainReach& r = s.reach;
    const Real y0 = s.geometry.origin.y;
    EXPECT_NEAR(r.water_top, y0 + (60 + 0.5) * dx, 1e-12) << face;  // 0.15 m / 2.5 mm = 60 rows
    EXPECT_NEAR(r.y, r.water_top + r.distance, 1e-12) << face;
    EXPECT_NEAR(r.scene_top, 0.35, 1e-12);
    const Real top = y0 + s.geometry.flow.b1 * dx;  // the highest node laid
    EXPECT_GE(top, r.y + support - 1e-12) << face;
    EXPECT_LT(top, r.y + support + dx) << face;
    for (const NodeBox& b : s.geometry.solids) EXPECT_LE(b.b1, s.geometry.flow.b1) << face;
    EXPECT_LT(r.laid_bed_end, r.scene_bed_end) << face;
  }
  // An end wall beyond the reach goes with the bed; the scene's top is still its own.
  const SceneSetup walled = setup_of("gate_wall.json", {"numerics.end_time=0.04", "numerics.output_times=[0]",
                                                        "channel.end_wall_height=0.5"});
  EXPECT_TRUE(walled.reach.end_wall_left_out);
  EXPECT_FALSE(walled.gate.end_wall);
  EXPECT_NEAR(walled.reach.scene_top, 0.5, 1e-12);
  const SceneSetup tank =
      setup_of("hydrostatic_tank.json", {"numerics.end_time=0.02", "numerics.output_times=[0]", "geometry.wall_height=0.5"});
  EXPECT_TRUE(tank.reach.cut());
  EXPECT_EQ(tank.reach.x, std::numeric_limits<Real>::infinity()) << "a closed tank: nothing to cut in x";
  EXPECT_LT(tank.reach.laid_top, 0.5);
}

// Property: a cut changes no result. The left-out particles are beyond the
// support of every fluid particle and are not read; the dam break at dx =
// 7 mm to 0.14 s, laid both ways, ends with the same fluid state (equal to
// the last bit here, which is what the order-preserving laying gives; the
// tolerance 1e-12 m allows only a rounding in the residual's norm, which
// sums over the rows of the left-out walls too).
TEST(DomainReach, ACutChangesNoResult) {
  std::vector<ParticleSet> end;
  for (const char* lay : {"domain.lay=reach", "domain.lay=scene"}) {
    PreparedScene p = prepare_scene(kScenes + "dam_break.json", {lay, "numerics.dx=0.007"});
    Simulation sim(std::move(p.particles), std::move(p.map), p.setup.params, flow_box_m(p.setup.geometry));
    while (sim.time() < p.setup.end_time - 1e-9) (void)sim.step();
    end.push_back(sim.particles());
  }
  ASSERT_LT(end[0].size(), end[1].size());
  std::vector<std::size_t> fa, fb;
  for (std::size_t i = 0; i < end[0].size(); ++i) if (end[0].kind[i] == ParticleKind::Fluid) fa.push_back(i);
  for (std::size_t i = 0; i < end[1].size(); ++i) if (end[1].kind[i] == ParticleKind::Fluid) fb.push_back(i);
  ASSERT_EQ(fa.size(), fb.size());
  Real worst = 0;
  for (std::size_t k = 0; k < fa.size(); ++k) {
    worst = std::max({worst, std::abs(end[0].x[fa[k]] - end[1].x[fb[k]]), std::abs(end[0].y[fa[k]] - end[1].y[fb[k]])});
  }
  EXPECT_LE(worst, 1e-12);
}

// Property: a fluid particle past the reach fails the run as left_domain,
// naming the bound and domain.lay = scene; the same state with no reach
// goes on. A tank at rest whose reach is set below its surface (a flow
// that "outran" its bound at once) stands in for a real splash.
TEST(DomainReach, AParticlePastTheReachFailsTheRunByName) {
  const SceneSetup s = setup_of("hydrostatic_tank.json", {"numerics.end_time=0.02", "numerics.output_times=[0]"});
  for (const bool cut : {false, true}) {
    IsphParameters p = s.params;
    if (cut) p.reach_y = s.reach.water_top - 2 * p.dx;
    ParticleSet particles;
    BoundaryMap map = lay_particles(s.geometry, p.fluid, particles);
    Simulation sim(std::move(particles), std::move(map), p, flow_box_m(s.geometry));
    try {
      (void)sim.step();
      EXPECT_FALSE(cut) << "a particle past the reach was carried on";
    } catch (const RunFailure& e) {
      EXPECT_TRUE(cut) << e.what();
      EXPECT_EQ(e.kind(), FailureKind::LeftDomain);
      const std::string what = e.what();
      EXPECT_NE(what.find("above y = "), std::string::npos) << what;
      EXPECT_NE(what.find("domain.lay = scene"), std::string::npos) << what;
      EXPECT_NE(what.find("the first, fluid particle"), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace isph
