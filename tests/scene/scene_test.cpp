// Tests of src/scene/scene.hpp: every key has a type and a physical range,
// and the reader refuses what lies outside them by name; the resource guard
// refuses a scene that would not fit, before anything is laid.
#include "scene/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "isph/boundaries/boundaries.hpp"
#include "scene/run_scene.hpp"

namespace isph {
namespace {

const std::string kRoot = ISPH_SOURCE_DIR;
const std::string kMinimal = "{\"schema\": 1}";

// The message of the SceneError that parse + build give the scene with
// `set` as its one override, or "" when the scene is accepted.
std::string refusal(const std::string& set) {
  try {
    const Scene s = parse_scene(kMinimal, "minimal.json", {set});
    (void)build_setup(s);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

struct BadValue {
  std::string value;
  std::string what;
};

// The bad values of a key of each kind: a wrong type, NaN, an infinity (a
// number no double holds), a negative and a huge value, written as a user
// writes them after --set.
std::vector<BadValue> bad_values(const SceneKey& k) {
  if (k.kind == "bool") return {{"1", "wrong type"}, {"\"yes\"", "wrong type"}, {"NaN", "NaN"}, {"1e999", "infinity"}, {"-1", "negative"}};
  if (k.kind == "text" || k.kind == "free_text") {
    std::vector<BadValue> v = {{"1", "wrong type"}, {"true", "wrong type"}, {"1e999", "infinity"}, {"-1", "negative"}, {"[1]", "wrong type"}};
    if (k.kind == "text") v.push_back({"no_such_method", "unknown name"});  // a free text has no wrong word
    return v;
  }
  if (k.kind == "numbers") {
    return {{"1", "wrong type"}, {"[\"a\"]", "wrong type"}, {"[NaN]", "NaN"}, {"[1e999]", "infinity"}, {"[-1]", "negative"}, {"[1e300]", "huge"}};
  }
  std::vector<BadValue> v = {{"\"x\"", "wrong type"}, {"true", "wrong type"}, {"NaN", "NaN"}, {"1e999", "infinity"}, {"1e300", "huge"}};
  if (k.kind == "integer") v.push_back({"1.5", "wrong type"}), v.push_back({"99999999999999999999", "huge"});
  // The one number whose negative values mean something: gravity pointing
  // down (its default). Its range is still bounded (-1e4, tested below).
  if (k.name != "physics.gravity") v.push_back({"-1", "negative"});
  return v;
}

// Property: every key of `isph keys` refuses a wrong type, NaN, an infinity,
// a negative and a huge value with a SceneError that names the key.
TEST(SceneKeys, EveryKeyRefusesBadValuesByName) {
  int tried = 0;
  for (const SceneKey& k : scene_keys()) {
    for (const BadValue& b : bad_values(k)) {
      const std::string set = k.name + "=" + b.value;
      const std::string why = refusal(set);
      EXPECT_FALSE(why.empty()) << "--set " << set << " (" << b.what << ") was accepted";
      EXPECT_NE(why.find(k.name), std::string::npos) << "--set " << set << ": " << why;
      ++tried;
    }
  }
  EXPECT_GE(tried, 5 * 50);  // 50-odd keys, 5 or more bad values each
}

// Property: every number has a finite physical range (no slip of the
// keyboard such as 1e300 can pass as a length, a density or a time), and
// its default lies inside it; so does every shipped scene.
TEST(SceneKeys, EveryNumberHasAFiniteRangeHoldingItsDefault) {
  for (const SceneKey& k : scene_keys()) {
    if (k.kind != "number" && k.kind != "positive" && k.kind != "integer" && k.kind != "numbers") continue;
    EXPECT_TRUE(std::isfinite(k.hi)) << k.name;
    if (k.kind == "numbers" || k.default_value.is_null()) continue;  // null: an optional key, no default number
    const double v = k.default_value.get<double>();
    EXPECT_LE(v, k.hi) << k.name;
    EXPECT_GE(v, k.kind == "positive" ? 0.0 : k.lo) << k.name;
  }
  EXPECT_EQ(refusal("physics.gravity=-9.81"), "");
  EXPECT_NE(refusal("physics.gravity=-1e5").find("physics.gravity"), std::string::npos);
  EXPECT_EQ(refusal("name=\"NaN\""), "") << "a name is free text";
}

// Property: an empty section is accepted only if it is one of the scene's
// (a misspelt empty one names no key, and would pass unnoticed).
TEST(SceneKeys, UnknownEmptySectionIsRefused) {
  EXPECT_NO_THROW((void)parse_scene("{\"schema\": 1, \"gate\": {}}", "s.json", {}));
  try {
    (void)parse_scene("{\"schema\": 1, \"gates\": {}}", "s.json", {});
    FAIL() << "an unknown empty section was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("gates: unknown section"), std::string::npos) << e.what();
  }
}

// Property: a key appears once in the table (`isph keys` listed two twice).
TEST(SceneKeys, EachKeyOnce) {
  const std::vector<SceneKey> keys = scene_keys();
  for (std::size_t a = 0; a < keys.size(); ++a) {
    for (std::size_t b = a + 1; b < keys.size(); ++b) EXPECT_NE(keys[a].name, keys[b].name);
  }
}

// Property: particle shifting (an extension) is off by default, chosen by
// name, and its bad values are refused naming the key: an unknown method, a
// negative coefficient, a cap of no length.
TEST(SceneKeys, ShiftingIsNoneByDefaultAndRefusesBadValuesByName) {
  EXPECT_EQ(build_setup(parse_scene(kMinimal, "minimal.json", {})).params.shifting.method, ShiftingMethod::None);
  const SceneSetup lind = build_setup(parse_scene(kMinimal, "minimal.json", {"shifting.method=lind_2012", "shifting.lind_A=4"}));
  EXPECT_EQ(lind.params.shifting.method, ShiftingMethod::Lind2012);
  EXPECT_EQ(lind.params.shifting.lind_A, 4.0);
  EXPECT_EQ(build_setup(parse_scene(kMinimal, "minimal.json", {"shifting.method=xu_2009"})).params.shifting.method,
            ShiftingMethod::Xu2009);
  for (const std::string set : {"shifting.method=lind2012", "shifting.lind_A=-2", "shifting.xu_C=-0.04",
                                "shifting.tensile_R=-0.2", "shifting.max_over_dx=0", "shifting.max_over_dx=0.6"}) {
    const std::string why = refusal(set);
    EXPECT_NE(why.find(set.substr(0, set.find('='))), std::string::npos) << "--set " << set << ": '" << why << "'";
  }
  EXPECT_NE(refusal("shifting.method=lind2012").find("known: none, lind_2012, xu_2009"), std::string::npos);
}

// Property: the Krylov method is chosen by name, GMRES by default, and
// ilut (Eigen's own BiCGSTAB) is refused with GMRES by naming solver.krylov
// and the way out, while accepted with bicgstab.
TEST(SceneKeys, KrylovIsChosenByNameAndIlutOnlyWithBicgstab) {
  EXPECT_EQ(build_setup(parse_scene(kMinimal, "minimal.json", {})).params.ppe.krylov, PpeKrylov::Gmres);
  EXPECT_EQ(build_setup(parse_scene(kMinimal, "minimal.json", {"solver.krylov=bicgstab"})).params.ppe.krylov,
            PpeKrylov::Bicgstab);
  const std::string why = refusal("solver.preconditioner=ilut");
  EXPECT_NE(why.find("solver.krylov"), std::string::npos) << why;
  EXPECT_NE(why.find("solver.krylov = bicgstab"), std::string::npos) << why;
  EXPECT_NO_THROW((void)build_setup(
      parse_scene(kMinimal, "minimal.json", {"solver.krylov=bicgstab", "solver.preconditioner=ilut"})));
  EXPECT_NE(refusal("solver.krylov=cg").find("known: bicgstab, gmres"), std::string::npos) << refusal("solver.krylov=cg");
}

// Property: the bound on the particle count that the guard uses is an
// upper bound and a close one: on every shipped scene it lies within 10 %
// above the count lay_particles lays (overlapping solid corners are the
// excess).
TEST(ResourceGuard, ParticleCountBoundIsCloseAndAbove) {
  for (const char* name : {"gate.json", "orifice.json", "gate_wall.json", "dam_break.json", "hydrostatic_tank.json",
                           "ko_dam_break.json"}) {
    const PreparedScene p = prepare_scene(kRoot + "/reproduce/scenes/" + name, {});
    const double laid = static_cast<double>(p.particles.size());
    const double bound = estimate_resources(p.setup).particles;
    EXPECT_GE(bound, laid) << name;
    EXPECT_LE(bound, 1.10 * laid) << name;
  }
}

// Property: a scene that would not fit in memory is refused by name, with
// the numbers, before any particle is laid (so at once: the gate at
// dx = 1e-6 m would be 2e10 particles); so is an absurd step count, and a
// length that would overflow the lattice's node indices.
TEST(ResourceGuard, ScenesThatCannotRunAreRefusedAtOnce) {
  // Were anything laid first, 2e10 particles would exhaust memory and the
  // test would crash instead of reading the refusal.
  const std::string huge = refusal("numerics.dx=1e-6");
  EXPECT_NE(huge.find("numerics.dx"), std::string::npos) << huge;
  EXPECT_NE(huge.find("run.memory_limit_mib"), std::string::npos) << huge;
  EXPECT_NE(refusal("run.memory_limit_mib=1").find("numerics.dx"), std::string::npos);
  EXPECT_NE(refusal("numerics.dx=1e-12").find("lattice nodes across"), std::string::npos);
  const std::string steps = refusal("numerics.end_time=1e6");
  EXPECT_NE(steps.find("numerics.end_time"), std::string::npos) << steps;
  EXPECT_NE(steps.find("run.max_steps"), std::string::npos) << steps;
  EXPECT_NE(refusal("numerics.dt=1").find("numerics.dt"), std::string::npos) << "dt above end_time";
}

// Property: the weakly compressible scheme is chosen by name, and its
// keys refuse what has no meaning, naming the key: a speed of sound of 0
// or less (0 once meant "the default"; now only an absent or null key
// does), a negative density diffusion, an unknown scheme; the default is
// the paper's incompressible scheme.
TEST(SceneKeys, WeaklyCompressibleKeysRefuseBadInputByName) {
  for (const char* set : {"wcsph.sound_speed=-1", "wcsph.sound_speed=0", "wcsph.delta=-0.1", "method.scheme=wcsph",
                          "wcsph.gamma=0.5", "wcsph.artificial_viscosity=-0.01", "wcsph.acoustic_courant=0"}) {
    const std::string why = refusal(set);
    const std::string key = std::string(set).substr(0, std::string(set).find('='));
    EXPECT_NE(why.find(key), std::string::npos) << "--set " << set << ": " << (why.empty() ? "accepted" : why);
  }
  EXPECT_NE(refusal("method.scheme=wcsph").find("known: incompressible, weakly_compressible"), std::string::npos);
  const Scene s = parse_scene(kMinimal, "minimal.json", {"method.scheme=weakly_compressible", "wcsph.sound_speed=20"});
  const SceneSetup setup = build_setup(s);
  EXPECT_EQ(setup.params.scheme, Scheme::WeaklyCompressible);
  EXPECT_EQ(setup.params.wcsph.sound_speed, 20.0);
  // Absent, or null as the resolved scene (scene.json) writes it: not given,
  // so the run takes 10 sqrt(2 g H); and scene.json reads back the same.
  const Scene absent = parse_scene(kMinimal, "minimal.json", {"method.scheme=weakly_compressible"});
  EXPECT_TRUE(absent.values.at("wcsph.sound_speed").is_null());
  EXPECT_FALSE(build_setup(absent).params.wcsph.sound_speed.has_value());
  EXPECT_FALSE(build_setup(parse_scene(kMinimal, "minimal.json", {"method.scheme=weakly_compressible",
                                                                  "wcsph.sound_speed=null"}))
                   .params.wcsph.sound_speed.has_value());
  const Scene again = parse_scene(absent.nested().dump(), "scene.json", {});
  EXPECT_EQ(again.values, absent.values);
  EXPECT_EQ(build_setup(parse_scene(kMinimal, "minimal.json", {})).params.scheme, Scheme::Incompressible);
}

}  // namespace
}  // namespace isph
