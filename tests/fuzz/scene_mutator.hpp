/**
# A seeded, structure-aware mutator of scene files

The GoogleTest fuzz runs (tests/scene/scene_fuzz_test.cpp) need inputs that go
deep into the reader, not only past its JSON parser: a byte-flipping fuzzer
without coverage feedback rarely writes a scene that parses and then breaks
a later check. So most mutations work on the parsed scene, knowing its
shape (sections, dotted keys, numbers, method names, output times,
lengths within a fraction of dx of those they are compared with), and a
few on the text (truncation, flipped bytes, comments, number tokens JSON
does not allow). Each input is built from one seed scene by one structural
mutation (half of them) or two to four, a text mutation or two in a
quarter of them, and one to three `--set` overrides in 3 in 10.

Input number i depends only on (seed, i): a failure at input i is
regenerated alone by `input(i)`, without running the inputs before it.
The random numbers come from std::mt19937_64 and integer arithmetic, both
defined by the standard, so the inputs are the same on every platform.
*/
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fuzz/scene_reader_target.hpp"

namespace isph::fuzz {

class SceneMutator {
 public:
  /// `seeds`: scene texts to start from (the shipped scenes and the corpus);
  /// `key_names`: the reader's keys (scene_key_names()).
  SceneMutator(std::vector<SceneInput> seeds, std::vector<std::string> key_names, std::uint64_t seed);

  /// The index-th input of this mutator.
  [[nodiscard]] SceneInput input(std::uint64_t index) const;

 private:
  std::vector<SceneInput> seeds_;
  std::vector<std::string> key_names_;
  std::uint64_t seed_;
};

}  // namespace isph::fuzz
