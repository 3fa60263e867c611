// The sweep runner (src/scene/sweep.hpp): the points of a sweep file, the
// refusal of a bad one naming what is wrong, and the cache.
#include "scene/sweep.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "scene/checkpoint.hpp"
#include "scene/scene.hpp"

namespace isph {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = ISPH_SOURCE_DIR;

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("isph_sweep_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A sweep file in `dir` naming the shipped tank; `axes` is its JSON list.
fs::path sweep_file(const fs::path& dir, const std::string& axes, const std::string& extra = "") {
  const fs::path f = dir / "sweep.json";
  std::ofstream(f) << "// a test sweep\n{\"schema\": 1, \"name\": \"t\", \"scene\": \""
                   << (kRoot / "reproduce/scenes/hydrostatic_tank.json").string() << "\", " << extra
                   << "\"set\": [\"numerics.dx=0.007\", \"numerics.end_time=0.004\", \"numerics.output_times=[0]\"],"
                   << " \"axes\": " << axes << "}";
  return f;
}

std::string refusal(const fs::path& f) {
  try {
    (void)load_sweep(f);
  } catch (const SweepError& e) {
    return e.what();
  }
  return "";
}

TEST(Sweep, PointsAreTheProductOfTheAxesLastFastest) {
  const fs::path d = fresh("product");
  const SweepSpec s = load_sweep(sweep_file(d,
      R"([{"name": "method", "points": [{"label": "p1", "set": ["method.projection=divergence_free"]},
                                         {"label": "p2", "set": ["method.projection=density_invariant"]}]},
          {"name": "C", "key": "numerics.courant", "values": [0.2, 0.4, 0.8]}])"));
  ASSERT_EQ(s.points.size(), 6U);
  EXPECT_EQ(s.points[1].position, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(s.points[3].position, (std::vector<std::size_t>{1, 0}));
  EXPECT_EQ(s.points[4].overrides.back(), "numerics.courant=0.4");
  EXPECT_EQ(s.points[4].overrides[s.points[4].overrides.size() - 2], "method.projection=density_invariant");
  // Every point is a different resolved scene, so a different id.
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    for (std::size_t j = i + 1; j < s.points.size(); ++j) EXPECT_NE(s.points[i].id, s.points[j].id);
  }
  // The id is the resolved scene's hash: the same as isph run records.
  const Scene scene = load_scene(s.scene.string(), s.points[4].overrides);
  EXPECT_EQ("0x" + s.points[4].id, hex64(scene_hash(scene)));
  // numerics.courant set the step: C h / sqrt(2 g H) = 0.4 * 1.2 * 0.007 / sqrt(2 * 9.81 * 0.15).
  EXPECT_NEAR(scene.number("numerics.dt"), 0.4 * 1.2 * 0.007 / std::sqrt(2 * 9.81 * 0.15), 1e-15);
}

TEST(Sweep, ABadSweepIsRefusedNamingWhatIsWrong) {
  const fs::path d = fresh("bad");
  // The point, its labels, the scene and the key, and why.
  const std::string out_of_range =
      refusal(sweep_file(d, R"([{"name": "C", "key": "numerics.courant", "values": [0.2, 20]}])"));
  EXPECT_NE(out_of_range.find("point 1 (C = 20): "), std::string::npos) << out_of_range;
  EXPECT_NE(out_of_range.find("hydrostatic_tank.json: --set numerics.courant: must be at least 0 and at most 10"),
            std::string::npos)
      << out_of_range;
  EXPECT_NE(refusal(sweep_file(d, R"([{"name": "x", "key": "numerics.nonsense", "values": [1]}])"))
                .find("numerics.nonsense"),
            std::string::npos);
  EXPECT_NE(refusal(sweep_file(d, "[]")).find("\"axes\" must be a non-empty list"), std::string::npos);
  EXPECT_NE(refusal(sweep_file(d, R"([{"name": "x", "key": "numerics.dt"}])")).find("non-empty list \"values\""),
            std::string::npos);
  EXPECT_NE(refusal(sweep_file(d, R"([{"name": "x", "points": [{"label": "a", "set": ["no equals sign"]}]}])"))
                .find("key=value"),
            std::string::npos);
  EXPECT_NE(refusal(sweep_file(d, R"([{"name": "x", "key": "numerics.dt", "values": [0.001]}])", "\"colour\": 1, "))
                .find("unknown key \"colour\""),
            std::string::npos);
  std::ofstream(d / "broken.json") << "{\"schema\": 1, ";
  EXPECT_NE(refusal(d / "broken.json").find("not valid JSON"), std::string::npos);
  EXPECT_NE(refusal(d / "missing.json").find("cannot read"), std::string::npos);
}

TEST(Sweep, APointRunsOnceAndIsCachedByItsSceneAndExecutable) {
  const fs::path d = fresh("cache");
  const SweepSpec s = load_sweep(sweep_file(d, R"([{"name": "C", "key": "numerics.courant", "values": [0.2, 0.4]}])"));
  const fs::path out = d / "out";
  EXPECT_FALSE(point_cached(out, s.points[0]));
  const nlohmann::json first = run_sweep(s, out, {});
  ASSERT_EQ(first["points"].size(), 2U);
  for (const auto& p : first["points"]) {
    EXPECT_EQ(p["status"], "completed");
    EXPECT_TRUE(p["current"].get<bool>());
  }
  EXPECT_TRUE(point_cached(out, s.points[0]));
  EXPECT_TRUE(fs::exists(out / "sweep.csv"));
  // A second run runs nothing: run.json is the first run's, byte for byte
  // (its wall time would differ had the point run again).
  std::ifstream a(point_dir(out, s.points[1]) / "run.json");
  const std::string before((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
  (void)run_sweep(s, out, {});
  std::ifstream b(point_dir(out, s.points[1]) / "run.json");
  const std::string after((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
  EXPECT_EQ(before, after);
  // A run.json of another executable is not a cached result.
  nlohmann::json r = nlohmann::json::parse(after);
  r["binary_fnv1a64"] = "0x0000000000000001";
  std::ofstream(point_dir(out, s.points[1]) / "run.json") << r.dump();
  EXPECT_FALSE(point_cached(out, s.points[1]));
  // --list: one isph run command a point, into the point's directory.
  const std::string commands = sweep_commands(s, out, "isph");
  EXPECT_EQ(std::count(commands.begin(), commands.end(), '\n'), 2);
  EXPECT_NE(commands.find(point_dir(out, s.points[1]).string()), std::string::npos);
}

// Property: a caller that runs some of a sweep's points into the sweep's
// folder under its own summary name leaves the whole sweep's sweep.json as
// it was (the stability target runs two points of the speed-accuracy
// chart's sweep; it used to overwrite the chart's summary with them).
TEST(Sweep, ASubsetUnderItsOwnSummaryLeavesTheWholeSweepJson) {
  const fs::path d = fresh("subset");
  SweepSpec s = load_sweep(sweep_file(d, R"([{"name": "C", "key": "numerics.courant", "values": [0.2, 0.4]}])"));
  const fs::path out = d / "out";
  (void)run_sweep(s, out, {});
  std::ifstream a(out / "sweep.json");
  const std::string whole((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
  s.points.resize(1);
  SweepOptions o;
  o.summary = "subset";
  const nlohmann::json sub = run_sweep(s, out, o);
  EXPECT_EQ(sub["points"].size(), 1U);
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(out / "subset.json"))["points"].size(), 1U);
  EXPECT_TRUE(fs::exists(out / "subset.csv"));
  std::ifstream b(out / "sweep.json");
  const std::string after((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
  EXPECT_EQ(whole, after);
  EXPECT_EQ(nlohmann::json::parse(after)["points"].size(), 2U);
}

}  // namespace
}  // namespace isph
