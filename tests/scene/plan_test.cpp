// isph plan (src/scene/plan.hpp): the cheapest measured point that meets the
// scene's accuracy target, and a refusal that names what is missing.
#include "scene/plan.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace isph {
namespace {

const std::string kGate = std::string(ISPH_SOURCE_DIR) + "/reproduce/scenes/gate.json";

nlohmann::json chart() {
  nlohmann::json c;
  c["schema"] = kChartSchema;
  c["scene"] = "gate.json";
  c["scene_values"] = load_scene(kGate, {}).values;
  c["times"] = {0.04, 0.1, 0.14};
  c["machine"] = "test";
  // rms [m], wall [s]: the cheap and coarse, the dear and exact, one failed run.
  c["points"] = {
      {{"method", "a"}, {"dx", 0.0035}, {"overrides", {"numerics.dx=0.0035"}}, {"wall_s", 1.0}, {"rms_mean", 0.004}},
      {{"method", "b"}, {"dx", 0.0025}, {"overrides", {"numerics.dx=0.0025"}}, {"wall_s", 3.0}, {"rms_mean", 0.002}},
      {{"method", "c"}, {"dx", 0.0025}, {"overrides", {"numerics.dx=0.0025", "solver.tolerance=0.001"}},
       {"wall_s", 2.0}, {"rms_mean", 0.0021}},
      {{"method", "d"}, {"dx", 0.00125}, {"overrides", {"numerics.dx=0.00125"}}, {"wall_s", 9.0}, {"rms_mean", nullptr}}};
  return c;
}

std::string refusal(const Scene& s, const nlohmann::json& c) {
  try {
    (void)plan_from_chart(s, c, "chart.json");
  } catch (const PlanError& e) {
    return e.what();
  }
  return "";
}

TEST(Plan, TheCheapestPointThatMeetsTheTarget) {
  const Plan p = plan_from_chart(load_scene(kGate, {"accuracy.surface_rms=0.0025"}), chart(), "chart.json");
  EXPECT_EQ(p.method, "c");  // b and c meet 2.5 mm; c costs 2 s, b 3 s
  EXPECT_EQ(p.overrides, (std::vector<std::string>{"numerics.dx=0.0025", "solver.tolerance=0.001"}));
  EXPECT_EQ(p.met, 2U);
  EXPECT_EQ(p.measured, 3U);  // the failed run is no measurement
  EXPECT_TRUE(p.differences.empty());
  const Plan loose = plan_from_chart(load_scene(kGate, {"accuracy.surface_rms=0.005"}), chart(), "chart.json");
  EXPECT_EQ(loose.method, "a");
}

// Property: of the points that meet the target within kCostNoise of the
// cheapest one's cost, the plan takes the most exact and names the
// cheapest; a point just beyond the margin is not taken.
TEST(Plan, WithinTheNoiseOfTheCheapestCostTheMoreExactPoint) {
  nlohmann::json c = chart();
  // c (2.0 s, 2.1 mm) is the cheapest that meets 2.5 mm; e costs 20 % more
  // and is more exact; f is more exact still and costs 30 % more.
  c["points"].push_back({{"method", "e"}, {"dx", 0.0025}, {"overrides", {"numerics.dx=0.0025"}}, {"wall_s", 2.4},
                         {"rms_mean", 0.0018}});
  c["points"].push_back({{"method", "f"}, {"dx", 0.0025}, {"overrides", {"numerics.dx=0.0025"}}, {"wall_s", 2.6},
                         {"rms_mean", 0.0012}});
  const Plan p = plan_from_chart(load_scene(kGate, {"accuracy.surface_rms=0.0025"}), c, "chart.json");
  EXPECT_EQ(p.method, "e");
  EXPECT_EQ(p.cheapest_method, "c");
  EXPECT_DOUBLE_EQ(p.cheapest_wall_s, 2.0);
  const Plan plain = plan_from_chart(load_scene(kGate, {"accuracy.surface_rms=0.0025"}), chart(), "chart.json");
  EXPECT_TRUE(plain.cheapest_method.empty()) << "b costs 50 % more than c: not within the noise";
}

// Property: accuracy.discharge alone or with the surface target: a point
// meets the scene when its |discharge error| and its surface RMS are each
// within their targets; a chart without discharges meets no discharge
// target and says to regenerate it; a scene with no flow under a gate has
// no discharge to plan for.
TEST(Plan, TheDischargeTargetAloneOrWithTheSurfaces) {
  nlohmann::json c = chart();
  // a: 1 s, 4 mm, -3 %; b: 3 s, 2 mm, +0.5 %; c: 2 s, 2.1 mm, +4 %.
  c["points"][0]["discharge_error"] = -0.03;
  c["points"][1]["discharge_error"] = 0.005;
  c["points"][2]["discharge_error"] = 0.04;
  const Plan q = plan_from_chart(load_scene(kGate, {"accuracy.discharge=0.035"}), c, "chart.json");
  EXPECT_EQ(q.method, "a");  // a and b meet 3.5 %; a is cheaper
  EXPECT_DOUBLE_EQ(q.discharge_error, -0.03);
  EXPECT_EQ(q.met, 2U);
  const Plan both =
      plan_from_chart(load_scene(kGate, {"accuracy.discharge=0.035", "accuracy.surface_rms=0.0025"}), c, "chart.json");
  EXPECT_EQ(both.method, "b");  // c meets the surface target but not the discharge's, a the other way round
  EXPECT_EQ(both.met, 1U);
  const std::string none = refusal(load_scene(kGate, {"accuracy.discharge=0.001"}), c);
  EXPECT_NE(none.find("accuracy.discharge = 0.1 %: no measured configuration of chart.json meets it"),
            std::string::npos) << none;
  EXPECT_NE(none.find("the most exact is b"), std::string::npos) << none;
  const std::string old = refusal(load_scene(kGate, {"accuracy.discharge=0.5"}), chart());
  EXPECT_NE(old.find("the chart holds no discharge: regenerate it"), std::string::npos) << old;
  const std::string orifice = refusal(load_scene(kGate, {"accuracy.discharge=0.05", "gate.orifice=true"}), c);
  EXPECT_NE(orifice.find("accuracy.discharge: the scene has no flow under a gate"), std::string::npos) << orifice;
}

TEST(Plan, AnotherGeometryIsNamedAsAnExtrapolation) {
  const Plan p = plan_from_chart(load_scene(kGate, {"accuracy.surface_rms=0.005", "gate.opening=0.03"}), chart(),
                                 "chart.json");
  ASSERT_EQ(p.differences.size(), 1U);
  EXPECT_EQ(p.differences[0], "gate.opening = 0.03 (measured: 0.035)");
}

// Property: a scene that sets a method key the chosen point does not set
// (here particle shifting) is told so: the printed run would keep it, and
// the point's error is not that run's. A key the point sets is not named.
TEST(Plan, AMethodKeyThePlanDoesNotSetIsNamed) {
  const Plan p = plan_from_chart(
      load_scene(kGate, {"accuracy.surface_rms=0.0025", "shifting.method=lind_2012", "solver.tolerance=1e-6"}),
      chart(), "chart.json");
  EXPECT_EQ(p.method, "c");  // sets solver.tolerance, not shifting.method
  ASSERT_EQ(p.differences.size(), 1U);
  EXPECT_EQ(p.differences[0],
            "shifting.method = \"lind_2012\" (measured: \"none\"; the plan does not set it, so the run keeps it)");
  const Plan b = plan_from_chart(load_scene(kGate, {"accuracy.surface_rms=0.005", "solver.tolerance=1e-6"}), chart(),
                                 "chart.json");
  EXPECT_EQ(b.method, "a");  // sets only numerics.dx: the tolerance stays the scene's
  ASSERT_EQ(b.differences.size(), 1U);
  EXPECT_NE(b.differences[0].find("solver.tolerance"), std::string::npos);
}

TEST(Plan, RefusesNamingTheTargetOrTheChart) {
  EXPECT_NE(refusal(load_scene(kGate, {}), chart()).find("accuracy.surface_rms: the scene states no accuracy target"),
            std::string::npos);
  const std::string tight = refusal(load_scene(kGate, {"accuracy.surface_rms=0.001"}), chart());
  EXPECT_NE(tight.find("accuracy.surface_rms = 1 mm: no measured configuration of chart.json meets it"),
            std::string::npos)
      << tight;
  EXPECT_NE(tight.find("the most exact is b at dx = 2.5 mm with 2 mm"), std::string::npos) << tight;
  nlohmann::json other = chart();
  other["schema"] = kChartSchema + 1;
  EXPECT_NE(refusal(load_scene(kGate, {"accuracy.surface_rms=0.005"}), other).find("chart.json: not a speed-accuracy chart"),
            std::string::npos);
}

}  // namespace
}  // namespace isph
