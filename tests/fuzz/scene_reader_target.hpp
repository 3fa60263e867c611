/**
# The fuzz target: one input through the scene reader

An input is a scene text and the `--set` overrides that go with it. It is
read by `parse_scene` and, if read, turned into a run's set-up by
`build_setup`. For any input there are two correct outcomes: the scene is
read, or it is refused with a `SceneError` that names the problem. Anything
else (another exception, a crash, undefined behaviour, a hang, an
allocation out of proportion to the input) is a bug of the reader, and
`read_scene_input` lets it escape to the caller: the GoogleTest runs
(tests/scene/scene_fuzz_test.cpp) and the optional libFuzzer entry point
(tests/fuzz/libfuzzer_scene_reader.cpp) share this one definition.

Particles are never laid here: that cost is proportional to the scene's
size by design, and build_setup's resource guard (estimate_resources,
from the geometry alone) refuses a scene too large to lay before then, so
build_setup is O(1) in the scene's size and every input is built, tiny dx
included.

A stored input (the corpus, tests/fuzz_corpus/) is one file: the scene text,
in which each line that begins with `//--set ` also names one override. The
line is a JSON comment, so the text the reader sees is unchanged.
*/
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace isph::fuzz {

struct SceneInput {
  std::string text;
  std::vector<std::string> overrides;  ///< "key=value", value in JSON syntax
};

enum class SceneOutcome {
  Read,     ///< parse_scene and build_setup both succeeded
  Refused,  ///< a SceneError; `refusal` holds its message
};

struct SceneResult {
  SceneOutcome outcome = SceneOutcome::Read;
  std::string refusal;
};

/// Read one input: parse_scene, then build_setup. Returns Read or Refused;
/// every other exception escapes.
[[nodiscard]] SceneResult read_scene_input(const SceneInput& input);

/// The `//--set key=value` lines of a stored input, in order.
[[nodiscard]] SceneInput stored_input(const std::string& file_text);

/// The same input as one file that stored_input reads back.
[[nodiscard]] std::string to_stored_text(const SceneInput& input);

/// Every key of the scene format, from the reader's own table (isph keys).
[[nodiscard]] std::vector<std::string> scene_key_names();

/// Every key with its default value as JSON text, from the same table.
[[nodiscard]] std::vector<std::pair<std::string, std::string>> scene_key_defaults();

}  // namespace isph::fuzz
