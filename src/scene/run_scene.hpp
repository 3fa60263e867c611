/**
# One run: a scene in, a directory out

`run_scene` is the whole of a run, as a function of its scene: it lays the
particles, steps to the end time, and writes into one directory everything a
user or a later analysis needs. The command line (`isph run`) and the
reproduction (`reproduce/`) both call it, so a figure of the report is made
from exactly the files a user gets from `isph run`:

- `scene.json`: the resolved scene (every key, defaults filled in);
- `particles_NNNN.vtp` + `particles.pvd`: all particles at the output times,
  for ParaView;
- `particles_NNNN.csv`: the same fields as CSV (`x,y,vx,vy,p,rho,kind,free_surface`,
  kind 0 fluid, 1 wall, 2 dummy), for gnuplot and for analyses;
- `surface_NNNN.csv`: the free-surface profile at the stations (E-16);
- `steps.csv`: one row per step (time step, Courant number, E_d of Eq. (24)
  in four variants, PPE iterations and residual, removed particles, front,
  discharge under the gate, seconds per phase, then the readings of the
  failure detectors and a 0/1 column `trip_NAME` for each);
- `run.json`: status, message, the failure's name (`failure`, null unless
  it failed), the first step and time each measured detector tripped
  (`detectors.first_trip`, failure_detectors.hpp), steps, wall time, timings per phase, version,
  git revision, threads, the checksum of the particles at the end
  (`state_checksum`, checkpoint.hpp), the step of the checkpoint and the
  steps at which the run was resumed;
- `checkpoint.bin`: the full state at the last output time, interrupt or
  end, from which `--resume` (RunOptions::resume) continues bit for bit
  (checkpoint.hpp).

Every whole file is written atomically; `steps.csv` is flushed row by row.
A run that fails (RunFailure: NaN, a PPE that does not converge, particles
in a wall) keeps everything written before and says so in run.json.

Bit-identical: the same scene and binary give the same particles, the same
files and the same steps.csv but for its wall-time columns (t_search ..
t_update), at 1 and 2 threads alike (and 3, 4: measured on the gate), and
so does a run resumed from its checkpoint (tests/scene/resume_test.cpp). The wall
times, run.json's timings and wall time, and checkpoint.bin (which carries
them) are measurements and differ from run to run.
*/
#pragma once

#include <csignal>
#include <filesystem>
#include <string>
#include <vector>

#include "isph/boundaries/boundaries.hpp"
#include "isph/sph/particles.hpp"
#include "scene/scene.hpp"

namespace isph {

/// A scene read and its particles laid: what `isph info` reports and what
/// `run_scene` starts from.
struct PreparedScene {
  Scene scene;
  SceneSetup setup;
  ParticleSet particles;
  BoundaryMap map;
  std::size_t fluid = 0, wall = 0, dummy = 0;
};
/// Throws SceneError (bad scene) before anything is laid.
[[nodiscard]] PreparedScene prepare_scene(const std::string& path, const std::vector<std::string>& overrides);

struct RunOptions {
  bool progress = false;  ///< a progress line on stderr (for a terminal)
  /// Set asynchronously (by a SIGINT or SIGTERM handler, to the signal's
  /// number) to stop after the current step, writing its state.
  const volatile std::sig_atomic_t* interrupted = nullptr;
  /// Continue from DIR's checkpoint instead of starting at t = 0
  /// (checkpoint.hpp); refused (SceneError) unless it is of this scene and binary.
  bool resume = false;
};

struct RunOutcome {
  enum class Status { Completed, Failed, Interrupted } status = Status::Completed;
  std::string message;  ///< why it failed or stopped
  std::string failure;  ///< the failure's name (failure_detectors.hpp) if it failed
  std::size_t steps = 0;
  double simulated_time = 0, wall_time = 0;
  /// The process exit code the command line uses: 0, 3 (failed), 130 (interrupted).
  [[nodiscard]] int exit_code() const {
    return status == Status::Completed ? 0 : status == Status::Failed ? 3 : 130;
  }
};

/// The suite's version and the git revision it was built from (run.json, REPORT.md).
[[nodiscard]] const char* suite_version();
[[nodiscard]] const char* suite_git_revision();

/// Run the scene at `path` (with `key=value` overrides) and write into `dir`.
/// Throws SceneError for a bad scene or an unwritable directory, before any
/// step; a failure during the run is returned, not thrown.
[[nodiscard]] RunOutcome run_scene(const std::string& path, const std::vector<std::string>& overrides,
                                   const std::filesystem::path& dir, const RunOptions& options = {});

}  // namespace isph
