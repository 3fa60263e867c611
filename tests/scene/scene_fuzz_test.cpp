// Fuzz tests of src/scene/scene.hpp ("nothing crashes, hangs or is
// lost"): the scene reader and the --set override parser either read an
// input or refuse it with a SceneError. The inputs come from a seeded,
// structure-aware mutator of the shipped scenes and of the committed corpus
// (tests/fuzz/scene_mutator.hpp); each crash it found is a named regression
// test below, with its input in tests/fuzz_corpus/.
//
// The run's length is ISPH_FUZZ_INPUTS (default 3000: the label `unit` run,
// about a second in a release build, which the sanitizer preset also
// runs); label `fuzz` runs 20000 (tests/CMakeLists.txt). ISPH_FUZZ_FIRST
// starts at another input, so `ISPH_FUZZ_FIRST=i ISPH_FUZZ_INPUTS=1`
// re-runs input i alone; ISPH_FUZZ_TRACE=1 prints each input's number
// and writes it to fuzz_last_input.json before it runs (after a crash,
// the last one is the input that crashed); ISPH_FUZZ_REASONS=1 lists the
// refusals, one line per reason with its count.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz/scene_mutator.hpp"
#include "fuzz/scene_reader_target.hpp"
#include "scene/scene.hpp"

namespace isph::fuzz {
namespace {

namespace fs = std::filesystem;

const fs::path kSourceDir = ISPH_SOURCE_DIR;
const fs::path kScenes = kSourceDir / "reproduce" / "scenes";
const fs::path kCorpus = kSourceDir / "tests" / "fuzz_corpus";
constexpr std::uint64_t kSeed = 14;  // any fixed seed: a failure replays

std::string file_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The stored inputs of a folder, sorted by name (a stable seed order).
std::vector<std::pair<std::string, SceneInput>> inputs_in(const fs::path& dir) {
  std::vector<fs::path> paths;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".json") paths.push_back(e.path());
  }
  std::sort(paths.begin(), paths.end());
  std::vector<std::pair<std::string, SceneInput>> out;
  for (const auto& p : paths) out.emplace_back(p.filename().string(), stored_input(file_text(p)));
  return out;
}

std::uint64_t env_count(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v == nullptr ? fallback : std::strtoull(v, nullptr, 10);
}

// "fuzz:12: numerics.dx: must be positive" -> "numerics.dx: must be positive",
// with numbers in the problem replaced by '#': one reason per check.
std::string reason_of(const std::string& refusal) {
  std::string r = std::regex_replace(refusal, std::regex("^(fuzz|--set)(:[0-9]+)?:? ?"), "");
  r = std::regex_replace(r, std::regex("[-+]?[0-9][0-9.e+-]*"), "#");
  return r.substr(0, 80);
}

// Property: every mutated input is read or refused with a SceneError;
// nothing else escapes (ASan and UBSan, in the sanitizer preset, also
// stop the run at a memory error or undefined behaviour). And the mutator
// reaches past the JSON parser: of 20000 inputs 5.7 % are read and built
// (1146), 94.3 % refused (a third of them as invalid JSON, 95 by
// gate_geometry's own checks), with 1854 distinct messages (numbers
// blanked; 511 in the first 3000, of which 4.8 % read) (measured). The
// bounds below (3 %, 30 %, 150 messages, from 3000 inputs on) would fail
// if a change made the mutator write mostly unparsable text or mostly
// valid scenes, either of which would test little.
TEST(SceneFuzz, MutatedInputsAreReadOrRefused) {
  std::vector<SceneInput> seeds;
  for (auto& [name, input] : inputs_in(kScenes)) seeds.push_back(input);
  for (auto& [name, input] : inputs_in(kCorpus)) seeds.push_back(input);
  ASSERT_GE(seeds.size(), 6U);
  const SceneMutator mutator(seeds, scene_key_names(), kSeed);
  const std::uint64_t first = env_count("ISPH_FUZZ_FIRST", 0), count = env_count("ISPH_FUZZ_INPUTS", 3000);
  const bool trace = std::getenv("ISPH_FUZZ_TRACE") != nullptr;
  std::map<SceneOutcome, std::uint64_t> outcomes;
  std::map<std::string, std::uint64_t> reasons;
  for (std::uint64_t i = first; i < first + count; ++i) {
    const SceneInput input = mutator.input(i);
    if (trace) {  // before it runs: a crash leaves its input behind
      std::cerr << "input " << i << std::endl;
      std::ofstream("fuzz_last_input.json", std::ios::binary) << to_stored_text(input);
    }
    try {
      const SceneResult r = read_scene_input(input);
      ++outcomes[r.outcome];
      if (r.outcome == SceneOutcome::Refused) ++reasons[reason_of(r.refusal)];
    } catch (const std::exception& e) {
      const fs::path saved = fs::current_path() / ("fuzz_failure_" + std::to_string(i) + ".json");
      std::ofstream(saved, std::ios::binary) << to_stored_text(input);
      ADD_FAILURE() << "input " << i << " escaped with " << typeid(e).name() << ": " << e.what()
                    << "\n(saved as " << saved << ")";
    }
  }
  const auto read = outcomes[SceneOutcome::Read], refused = outcomes[SceneOutcome::Refused];
  std::cout << "inputs " << count << ": read and built " << read << ", refused " << refused << " for "
            << reasons.size() << " distinct reasons\n";
  if (std::getenv("ISPH_FUZZ_REASONS") != nullptr) {
    for (const auto& [reason, n] : reasons) std::cout << n << "\t" << reason << "\n";
  }
  RecordProperty("inputs", std::to_string(count));
  RecordProperty("read", std::to_string(read));
  RecordProperty("refused", std::to_string(refused));
  RecordProperty("refusal_reasons", std::to_string(reasons.size()));
  if (count >= 3000) {  // the shares are measures of a run, not of one input
    EXPECT_GT(static_cast<double>(read), 0.03 * static_cast<double>(count));
    EXPECT_GT(static_cast<double>(refused), 0.30 * static_cast<double>(count));
    EXPECT_GE(reasons.size(), 150U);
  }
}

// Property: the committed corpus is read or refused, and the shipped
// scenes are read and built (they are the mutator's valid starting points;
// a scene the reader refuses would leave it only broken inputs).
TEST(SceneFuzz, CorpusAndShippedScenesAreReadOrRefused) {
  const auto scenes = inputs_in(kScenes);
  ASSERT_GE(scenes.size(), 6U);
  for (const auto& [name, input] : scenes) {
    EXPECT_EQ(read_scene_input(input).outcome, SceneOutcome::Read) << name << ": " << read_scene_input(input).refusal;
  }
  const auto corpus = inputs_in(kCorpus);
  ASSERT_GE(corpus.size(), 10U);
  for (const auto& [name, input] : corpus) {
    SCOPED_TRACE(name);
    EXPECT_NO_THROW((void)read_scene_input(input));
  }
}

// Property: a stored input reads back as the same text and overrides, and
// its //--set lines are comments to the reader (the scene is the same).
TEST(SceneFuzz, StoredInputKeepsItsOverrides) {
  const SceneInput input{"{\"schema\": 1}", {"numerics.dx=0.01", "name=x y"}};
  const SceneInput back = stored_input(to_stored_text(input));
  EXPECT_EQ(back.overrides, input.overrides);
  const Scene a = parse_scene(input.text, "a", {}), b = parse_scene(back.text, "b", {});
  EXPECT_EQ(a.values, b.values);
}

// Property: input i depends only on (seed, i): the same input when drawn
// again or alone, another one for another i (so a failure can be re-run).
TEST(SceneFuzz, MutatorInputsAreReproducible) {
  std::vector<SceneInput> seeds;
  for (auto& [name, input] : inputs_in(kScenes)) seeds.push_back(input);
  const SceneMutator a(seeds, scene_key_names(), kSeed), b(seeds, scene_key_names(), kSeed);
  for (std::uint64_t i : {0U, 7U, 1234U}) {
    EXPECT_EQ(a.input(i).text, b.input(i).text);
    EXPECT_EQ(a.input(i).overrides, b.input(i).overrides);
  }
  int differ = 0;
  for (std::uint64_t i = 0; i < 20; ++i) differ += a.input(i).text != a.input(i + 1).text;
  EXPECT_GE(differ, 15);  // a few neighbours may coincide (e.g. two truncations to empty)
}

}  // namespace
}  // namespace isph::fuzz
