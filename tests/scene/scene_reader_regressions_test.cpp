// Regression tests of src/scene/scene.cpp: each is an input the fuzzer
// (tests/scene/scene_fuzz_test.cpp) found to crash the reader or to escape it
// with an exception other than SceneError, and the refusal it now gets.
// The inputs are in tests/fuzz_corpus/regression_*.json (replayed by the
// fuzz tests too), except the deep nestings, which are built here: 100000
// levels are up to 500 kB of text.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fuzz/scene_reader_target.hpp"
#include "scene/scene.hpp"

namespace isph::fuzz {
namespace {

namespace fs = std::filesystem;

SceneInput corpus_input(const std::string& name) {
  std::ifstream in(fs::path(ISPH_SOURCE_DIR) / "tests" / "fuzz_corpus" / name, std::ios::binary);
  EXPECT_TRUE(in.good()) << name;
  std::stringstream ss;
  ss << in.rdbuf();
  return stored_input(ss.str());
}

// The refusal of an input, or "" if it was read.
std::string refusal_of(const SceneInput& input) {
  try {
    (void)parse_scene(input.text, "fuzz", input.overrides);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

// Found by input 0 of the first run: a number beyond double in the scene
// (1e999) made nlohmann's parser throw json::out_of_range (406), which
// parse_scene did not catch (it caught json::parse_error only). Fixed on
// main at the same time (fa338ab, with the keys' ranges).
TEST(SceneReaderRegression, NumberBeyondDoubleInTheSceneIsRefused) {
  const std::string why = refusal_of(corpus_input("regression_number_overflow_in_scene.json"));
  EXPECT_EQ(why.rfind("fuzz: ", 0), 0U) << why;
  EXPECT_NE(why.find("number overflow"), std::string::npos) << why;
}

// Found with it: the same number as a --set value escaped the override
// parser the same way (also fixed by fa338ab).
TEST(SceneReaderRegression, NumberBeyondDoubleInAnOverrideIsRefused) {
  const std::string why = refusal_of(corpus_input("regression_number_overflow_in_override.json"));
  EXPECT_NE(why.find("--set numerics.dx"), std::string::npos) << why;
  EXPECT_NE(why.find("number overflow"), std::string::npos) << why;
}

// Found by input 73: a scene value nested 50000 objects deep crashed the
// reader (a stack overflow in the recursive flattening of sections into
// dotted keys, which also built keys of 50000 components). It is refused
// at the 9th level now, naming the key.
TEST(SceneReaderRegression, DeeplyNestedSectionIsRefusedNotACrash) {
  const std::size_t depth = 100000;
  std::string text = "{\"schema\": 1, \"name\": ";
  for (std::size_t k = 0; k < depth; ++k) text += "{\"a\":";
  text += "1";
  text += std::string(depth, '}');
  text += "}";
  const std::string why = refusal_of({text, {}});
  EXPECT_NE(why.find("name.a.a.a.a.a.a.a.a: unknown key: nested deeper"), std::string::npos) << why.substr(0, 200);
}

// Found by input 58, under ASan: a list nested 50000 deep overflowed the
// stack in nlohmann's copy of the value into the flat key table (the copy
// recurses). A list of lists is refused before the copy now.
TEST(SceneReaderRegression, DeeplyNestedListIsRefusedNotACrash) {
  const std::size_t depth = 100000;
  const std::string text = "{\"schema\": 1, \"geometry\": {\"depth\": " + std::string(depth, '[') + "1" +
                           std::string(depth, ']') + "}}";
  const std::string why = refusal_of({text, {}});
  EXPECT_NE(why.find("geometry.depth: a list of lists or objects"), std::string::npos) << why.substr(0, 200);
}

}  // namespace
}  // namespace isph::fuzz
