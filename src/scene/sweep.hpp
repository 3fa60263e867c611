/**
# A sweep: many runs of one scene, each an independent point

A stability map or a speed-accuracy chart is a list of runs that differ in a
few keys. A *sweep file* (JSON, comments allowed) names a scene, overrides
every point gets, and axes; the points are the product of the axes, in the
order given (the last axis varies fastest):

    {
      "schema": 1,
      "name": "stability_tank",
      "scene": "../scenes/hydrostatic_tank.json",   // relative to this file
      "set": ["detectors.action=stop", "numerics.end_time=1.24"],
      "axes": [
        {"name": "method", "points": [
          {"label": "projection 1", "set": ["method.projection=divergence_free"]},
          {"label": "projection 2", "set": ["method.projection=density_invariant"]}]},
        {"name": "dx", "key": "numerics.dx", "values": [0.007, 0.005, 0.0035]},
        {"name": "C", "key": "numerics.courant", "values": [0.1, 0.4, 1.6]}
      ]
    }

An axis is either a key and its values (`labels` optional) or a list of
labelled override sets. Every point is checked by the scene reader before
any runs: a bad point is refused (SweepError) naming the point, its labels
and the key.

Each point is one `run_scene` into `OUT/points/<id>/`, exactly what
`isph run SCENE --set ... --out OUT/points/<id>` does (`isph sweep --list`
prints those commands, one a line, for `xargs -P`, `make -j` or a batch
scheduler's job array). `<id>` is the FNV-1a hash of the resolved scene, so
two sweeps that share a point share its run, and a point whose directory
holds a run.json of the same resolved scene and of the same executable
(run.json's `binary_fnv1a64`) that completed or failed is not run again: a
rerun runs only what changed. An interrupted point runs again.

After the runs, `OUT/sweep.json` (every point: labels, values, overrides,
status, failure and its time, first trip of each detector, steps, wall
time, particles) and `OUT/sweep.csv` (the same, one row a point) are
written. A failed run is a result, not an error of the sweep.
*/
#pragma once

#include <csignal>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace isph {

class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SweepAxisPoint {
  std::string label;
  double value = 0;               ///< the key's value, or the point's position on its axis
  std::vector<std::string> set;   ///< its overrides
};
struct SweepAxis {
  std::string name, key;          ///< key empty for a list of labelled override sets
  std::vector<SweepAxisPoint> points;
};

struct SweepPoint {
  std::size_t index = 0;
  std::vector<std::size_t> position;   ///< on each axis
  std::vector<std::string> overrides;  ///< the sweep's, then each axis's
  std::string id;                      ///< hex FNV-1a of the resolved scene
};

struct SweepSpec {
  std::string name, about;
  std::filesystem::path file, scene;
  std::vector<std::string> set;
  std::vector<SweepAxis> axes;
  std::vector<SweepPoint> points;  ///< every point, checked by the scene reader
};

/// Read a sweep file and check every point (SweepError naming the file, the
/// point or the key). `extra` overrides go after the file's own `set`.
[[nodiscard]] SweepSpec load_sweep(const std::filesystem::path& file, const std::vector<std::string>& extra = {});

struct SweepOptions {
  unsigned jobs = 1;       ///< points run at once (each on one OpenMP thread when jobs > 1)
  bool progress = false;   ///< a line on stderr per point
  const volatile std::sig_atomic_t* interrupted = nullptr;
  /// The stem of the summary files: `sweep` writes sweep.json and sweep.csv.
  /// A caller that runs only some of the points into the folder of the whole
  /// sweep names its own, so that it does not overwrite the whole one.
  std::string summary = "sweep";
};

/// The directory of a point.
[[nodiscard]] std::filesystem::path point_dir(const std::filesystem::path& out, const SweepPoint& p);

/// Whether a point's run is in `out` from this scene and executable, complete or failed.
[[nodiscard]] bool point_cached(const std::filesystem::path& out, const SweepPoint& p);

/// Run the points not cached, then write sweep.json and sweep.csv (or the
/// options' summary stem); returns sweep.json's content. Points are independent: one failing or throwing
/// does not stop the others (a SceneError at run time is recorded as the
/// point's status "error").
nlohmann::json run_sweep(const SweepSpec& spec, const std::filesystem::path& out, const SweepOptions& options);

/// sweep.json and sweep.csv (or SUMMARY.json, .csv) from the points' run.json
/// files as they are (points not run are "missing").
nlohmann::json collect_sweep(const SweepSpec& spec, const std::filesystem::path& out,
                             const std::string& summary = "sweep");

/// The `isph run` command of each point, one a line.
[[nodiscard]] std::string sweep_commands(const SweepSpec& spec, const std::filesystem::path& out,
                                         const std::string& isph);

}  // namespace isph
