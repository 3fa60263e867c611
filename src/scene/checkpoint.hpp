/**
# Checkpoints: a run that can be resumed bit for bit

`isph run SCENE --out DIR` writes `DIR/checkpoint.bin`, the full state of the
run between two steps, at every output time (t = 0 included), when it is
interrupted (SIGINT, SIGTERM) and when it completes; each write replaces the
last one atomically (write_atomically). `isph run SCENE --out DIR --resume`
reads it and continues, and the result is the uninterrupted run's, bit for
bit (tests/scene/resume_test.cpp): the same particles, the same `steps.csv` but
for its wall-time columns, the same files at the output times.

What the state must hold is everything a step reads that an earlier step
wrote: the particles and the boundary map (SimulationState,
isph/simulation/simulation.hpp), and the PPE solver's multigrid hierarchy with its
reuse counters (PressurePoissonSolver::CarriedState): the default `amg`
preconditioner reuses the set-up of an earlier step for up to
`solver.amg_rebuild_steps` solves, so a resumed solver that built a fresh
one would iterate differently. We save the hierarchy's coarse levels
themselves, not the matrix they were built from (it is overwritten by the
next assembly, and keeping a copy of it would cost a run some 15 % more
memory; the hierarchy is also the smaller: 224 kB against 461 kB for the gate);
what the set-up derives from them (R = P^T, the inverse diagonals, the
coarsest LU) is recomputed by the same code, to the same bits. BiCGSTAB's
warm start is the particles' pressure. Besides the simulation, the run's own
progress: the next output index, the entries of `particles.pvd`, the length
of `steps.csv` at the checkpoint (a resume cuts off the rows of steps that
ran after it) and the timings measured so far.

A failed run (RunFailure) keeps the checkpoint of its last output time, not
one of the step before the failure: the steps are deterministic, so a resume
would fail again at the same step (tests/scene/resume_test.cpp), and saving every
step to have it would cost a copy of the whole state per step. A resume of
it is still useful: it replays the last stretch, under a debugger say.

## File format (format version 1)

Little-endian as the machine writes it, no padding; a checkpoint is only
read by the binary that wrote it (the binary hash below), so no portability
between machines is attempted. `u32`, `u64`, `i32`, `i64`, `f64` are the
raw bytes of those types; a string is a u32 length and its bytes; a vector
is a u64 count and its elements.

| Field | Type | Meaning |
|---|---|---|
| magic | 8 bytes | `ISPHCKPT` |
| format | u32 | 1 |
| scene hash | u64 | scene_hash(): FNV-1a of the resolved scene, compact JSON |
| binary hash | u64 | FNV-1a of the executable that wrote it (/proc/self/exe), 0 if unreadable |
| version, git revision | string, string | suite_version(), suite_git_revision() |
| step, time | u64, f64 | the last step done and the time after it [s] |
| next output, pvd entries | u64, vector of (f64, string) | RunProgress |
| steps.csv bytes | u64 | length of steps.csv with the header and every row to `step` |
| timings, wall time | 5 f64, f64 | search, density, ppe_assembly, ppe_solve, update; seconds so far |
| resumed at | vector of u64 | the steps at which earlier resumes started |
| first trips | 5 u64, 5 f64 | the step and time of each measured detector's first trip |
| time, steps, removed, mass out | f64, u64, u64, f64 | Simulation's counters |
| particles | u64 n; x, y, vx, vy, p, rho, m: n f64 each; kind, free_surface: n u8 each | ParticleSet |
| map | mirror, candidate_offset, candidates: vectors of u32; solids: vector of 4 f64; dx: f64 | BoundaryMap |
| PPE | amg rows i64; age, fresh iterations, last iterations: i32 | CarriedState |
| hierarchy | fine rows i64; vector of (P, K_coarse) | when age >= 0 |
| a matrix | rows, cols, nnz: i64; outer: rows + 1 i32; inner: nnz i32; values: nnz f64 | compressed rows |
| checksum | u64 | FNV-1a of every byte before it |

## Checksum of the state

run.json's `state_checksum` is particle_checksum(): FNV-1a (64-bit) over
the raw bytes of the particle fields in this order, each array whole:
x, y, vx, vy, p, rho, m (f64), kind, free_surface (u8). Two runs have the
same particles bit for bit exactly when (up to a hash collision) the
checksums agree.
*/
#pragma once

#include <ostream>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "isph/simulation/simulation.hpp"
#include "scene/scene.hpp"

namespace isph {

inline constexpr std::uint64_t kFnvOffsetBasis = 0xcbf29ce484222325ULL;
/// 64-bit FNV-1a of n bytes, continuing from `hash`.
[[nodiscard]] std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t hash = kFnvOffsetBasis);
/// The checksum of the particles (fields and order in the header above).
[[nodiscard]] std::uint64_t particle_checksum(const ParticleSet& s);
inline constexpr const char* kParticleChecksumFields = "x,y,vx,vy,p,rho,m,kind,free_surface";
/// "0x" and 16 hex digits.
[[nodiscard]] std::string hex64(std::uint64_t v);

/// Where the run stood besides the simulation (run_scene's own state).
struct RunProgress {
  std::size_t next_output = 0;
  std::vector<std::pair<double, std::string>> series;  ///< the entries of particles.pvd
  std::uint64_t steps_csv_bytes = 0;
  PhaseTimings timings;  ///< measured, so not reproducible: run.json's totals
  double wall_time = 0;
  std::vector<std::size_t> resumed_at;
  /// The first step and time at which each measured detector tripped
  /// (failure_detectors.hpp, in the order of kMeasuredFailures; step 0: not yet).
  std::array<std::uint64_t, kMeasuredFailures.size()> first_trip_step{};
  std::array<double, kMeasuredFailures.size()> first_trip_t{};
};

/// Who wrote a checkpoint: a resume needs every field the same.
struct CheckpointOrigin {
  std::uint64_t scene_hash = 0, binary_hash = 0;
  std::string version, git_revision;
};

struct Checkpoint {
  CheckpointOrigin origin;
  RunProgress progress;
  SimulationState simulation;
};

inline constexpr const char* kCheckpointFile = "checkpoint.bin";

/// FNV-1a of scene.nested().dump() (compact JSON, keys sorted).
[[nodiscard]] std::uint64_t scene_hash(const Scene& scene);
/// FNV-1a of the running executable (/proc/self/exe; 0 if unreadable), once a process.
[[nodiscard]] std::uint64_t running_binary_hash();
/// The origin of a checkpoint written now, by this binary, for this scene.
[[nodiscard]] CheckpointOrigin current_origin(const Scene& scene);

[[nodiscard]] std::string encode_checkpoint(const CheckpointOrigin& origin, const RunProgress& progress,
                                            const SimulationState& state);
/// The same bytes streamed to `out` from the simulation's own state, with no
/// copy of it (what a run writes).
void encode_checkpoint(std::ostream& out, const CheckpointOrigin& origin, const RunProgress& progress,
                       const SimulationStateView& state);
/// Throws SceneError naming `source` and what is wrong (not a checkpoint,
/// another format version, truncated, corrupt).
[[nodiscard]] Checkpoint decode_checkpoint(const std::string& bytes, const std::string& source);

/// Read DIR's checkpoint for a resume of `scene` by this binary. Throws
/// SceneError (exit 2) if there is none, or if it was written for another
/// scene (naming the keys that differ from DIR/scene.json) or by another
/// binary (naming the version, revision or build that differs).
[[nodiscard]] Checkpoint checkpoint_to_resume(const std::filesystem::path& dir, const Scene& scene);

}  // namespace isph
