/**
# Scene files

A scene is one JSON file (line and block comments allowed) that says
everything a run needs: geometry, physics, numerics, method, output. We
chose JSON (read by Debian's nlohmann-json) over TOML because it is the
format of the peer code users know best (SPlisHSPlasH scenes), its parser
reports the line and column of a syntax error, and a scene then maps one to
one onto the run.json that records it.

Every key, its type, default, unit and meaning is declared once, in the
table of scene.cpp (`isph keys` prints it). A scene names only what differs
from the defaults, plus `"schema": 1` (required: the format version). Keys
are dotted paths (`gate.opening`), and `--set gate.opening=0.035` overrides
one from the command line. Methods are chosen by name.

`load_scene` refuses, before anything runs, with a message naming the key
(and its line where the file has it): an unknown key, a wrong type, a
missing schema, a non-positive size, an opening not below the water or
above the gate top, an orifice that overlaps the bed or the gate top, dx too
coarse for 3 particles across the opening, output times past the end time,
an unknown method name.
*/
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "isph/boundaries/geometry.hpp"
#include "isph/projections/isph_parameters.hpp"
#include "scene/domain_reach.hpp"

namespace isph {

/// A scene that cannot be run; what() names the key and the problem.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Scene {
  nlohmann::json values;  ///< every key (dotted path) -> its value, defaults filled in
  std::string source;     ///< file name, for messages
  std::string file_text;      ///< the file's text, for the line of a key in messages
  std::vector<std::string> overridden;  ///< keys set by --set, named so in messages

  [[nodiscard]] double number(const std::string& key) const { return values.at(key).get<double>(); }
  [[nodiscard]] bool flag(const std::string& key) const { return values.at(key).get<bool>(); }
  [[nodiscard]] std::string text(const std::string& key) const { return values.at(key).get<std::string>(); }

  /// The resolved scene as a nested JSON document (what run writes to DIR).
  [[nodiscard]] nlohmann::json nested() const;
};

/// Read, override and check a scene. `overrides` are "key=value" strings,
/// the value in JSON syntax (a bare word is taken as a string).
[[nodiscard]] Scene load_scene(const std::string& path, const std::vector<std::string>& overrides);
[[nodiscard]] Scene parse_scene(const std::string& text, const std::string& source,
                                const std::vector<std::string>& overrides);

/// Every key of the table, for tests and tools that walk them.
struct SceneKey {
  std::string name;
  std::string kind;  ///< number, positive, integer, bool, text (a method name), free_text, numbers
  nlohmann::json default_value;
  double lo, hi;     ///< the physical range of a number (each element of a list)
};
[[nodiscard]] std::vector<SceneKey> scene_keys();

/// The table of keys, as text (for `isph keys`).
[[nodiscard]] std::string scene_key_table();

/// What the scene builds.
struct SceneSetup {
  IsphParameters params;
  LatticeGeometry geometry;
  GateDimensions gate;  ///< for gate scenes
  bool is_gate = true;
  GateStations stations;
  std::vector<std::pair<Real, Real>> solid_x_ranges;  ///< plates: no surface stations there
  Real end_time = 0;
  std::vector<Real> output_times;
  Real jitter = 0;         ///< numerics.jitter, in dx
  std::uint64_t seed = 1;  ///< numerics.seed
  DomainReach reach;       ///< domain.lay = reach: the bound and what it cut (nothing cut: infinite bounds)
};
/// Build what the scene describes (nothing is laid yet). Throws SceneError
/// naming numerics.dx and run.memory_limit_mib when the run would need more
/// memory than the limit (estimate_resources), before anything is allocated.
[[nodiscard]] SceneSetup build_setup(const Scene& scene);

/// What a run of a scene will cost, from its geometry alone, in O(1) of the
/// particle count: particles (an upper bound, particle_count_bound), the
/// peak memory and the steps (end_time / dt; at least this many when the
/// step is CFL-adaptive; weakly_compressible: dt the acoustic limit at rest).
struct ResourceEstimate {
  double particles = 0;
  double mebibytes = 0;
  double steps = 0;
};
[[nodiscard]] ResourceEstimate estimate_resources(const SceneSetup& setup);

/// weakly_compressible: the speed of sound from the geometry alone
/// (wcsph.sound_speed, or 10 sqrt(2 g H) with H the height of the water
/// boxes: what the Simulation resolves from the laid particles, for a scene
/// of one water box).
[[nodiscard]] double wcsph_sound_speed_estimate(const SceneSetup& setup);

/// Peak resident memory of a run of n particles [MiB], as measured
/// (README, "Speed"): 917 bytes a particle plus 8 MiB for the program.
[[nodiscard]] double run_memory_mib(double particles);

/// The memory a run of the scene may use [MiB]: run.memory_limit_mib, or
/// when that is 0 the machine's available memory (MemAvailable of
/// /proc/meminfo) less 10 %.
[[nodiscard]] double memory_limit_mib(const Scene& scene);

}  // namespace isph
