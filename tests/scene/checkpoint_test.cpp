// Tests of src/scene/checkpoint.hpp and Simulation::state/restore, in one
// process: a run saved to checkpoint bytes at a step, read back into a new
// Simulation and continued, ends bit for bit where the uninterrupted run
// ends, at every step of a coarse gate run (so across the multigrid's
// rebuilds and reuses), with amg and with jacobi, and across the outflow's
// removal of particles; and a corrupt or foreign file is refused by name.
#include "scene/checkpoint.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <omp.h>

#include <cstring>
#include <string>
#include <vector>

#include "scene/run_scene.hpp"

namespace isph {
namespace {

const std::string kRoot = ISPH_SOURCE_DIR;

// These runs in this process at one thread: they test the resume, not the
// threads (resume_test.cpp compares 1 and 2 threads), and a second thread on
// a busy machine only makes them slower.
class OneThread : public ::testing::Environment {
 public:
  void SetUp() override { omp_set_num_threads(1); }
};
[[maybe_unused]] const auto* const kOneThread = ::testing::AddGlobalTestEnvironment(new OneThread);

// The coarse gate of tests/cli/cli_test.cpp (dx = 7 mm: ~1e3 particles, a
// millisecond a step).
const std::vector<std::string> kCoarseGate = {"numerics.dx=0.007", "gate.opening=0.028", "gate.thickness=0.028",
                                              "output.station_spacing=0.007"};

struct SceneRun {
  PreparedScene prepared;
  Simulation sim;
  explicit SceneRun(const std::string& scene, const std::vector<std::string>& overrides)
      : prepared(prepare_scene(kRoot + "/reproduce/scenes/" + scene, overrides)),
        sim(prepared.particles, prepared.map, prepared.setup.params, flow_box_m(prepared.setup.geometry)) {}
};

// What each step reports that steps.csv records (all but the wall times),
// compared exactly.
struct StepRecord {
  std::size_t step;
  Real t, dt, vmax, residual, ed_interior, ed_all;
  int iterations;
  std::size_t removed;
  bool operator==(const StepRecord&) const = default;
};
StepRecord record(const StepReport& r) {
  return {r.step, r.t, r.dt, r.vmax, r.ppe.residual, r.error.interior_continuity, r.error.all_summation,
          r.ppe.iterations, r.removed};
}

struct Reference {
  std::vector<std::string> checkpoints;  // checkpoints[k]: the state after k steps
  std::vector<StepRecord> steps;
  std::uint64_t final_checksum = 0;
};

Reference uninterrupted(const std::string& scene, const std::vector<std::string>& overrides, int steps) {
  SceneRun run(scene, overrides);
  Reference ref;
  const CheckpointOrigin origin = current_origin(run.prepared.scene);
  for (int k = 0; k < steps; ++k) {
    ref.checkpoints.push_back(encode_checkpoint(origin, {}, run.sim.state()));
    ref.steps.push_back(record(run.sim.step()));
  }
  ref.checkpoints.push_back(encode_checkpoint(origin, {}, run.sim.state()));
  ref.final_checksum = particle_checksum(run.sim.particles());
  return ref;
}

// Resume a fresh run of the scene from checkpoint k and step to the end.
std::uint64_t resumed(const std::string& scene, const std::vector<std::string>& overrides, const Reference& ref,
                      std::size_t k, bool keep_solver_state = true) {
  SceneRun run(scene, overrides);
  Checkpoint c = decode_checkpoint(ref.checkpoints[k], "checkpoint " + std::to_string(k));
  if (!keep_solver_state) c.simulation.ppe = {};
  run.sim.restore(std::move(c.simulation));
  EXPECT_EQ(run.sim.steps(), k);
  for (std::size_t s = k; s < ref.steps.size(); ++s) {
    const StepRecord r = record(run.sim.step());
    if (keep_solver_state) {
      EXPECT_EQ(r, ref.steps[s]) << "resumed at step " << k << ", step " << s + 1;
    }
  }
  return particle_checksum(run.sim.particles());
}

// Property: with the default amg, resuming after any of the first 30 steps
// (rebuilds at steps 1, 11, 21 or sooner when the iterations grow, reuses
// between) continues exactly: every step's report and the final particles.
TEST(Checkpoint, ResumeAtEveryStepIsBitIdenticalWithMultigrid) {
  std::vector<std::string> overrides = kCoarseGate;
  overrides.emplace_back("solver.preconditioner=amg");
  const Reference ref = uninterrupted("gate.json", overrides, 30);
  for (std::size_t k = 0; k <= 30; ++k) {
    EXPECT_EQ(resumed("gate.json", overrides, ref, k), ref.final_checksum) << "resumed at step " << k;
  }
}

// Property: the same with jacobi (no hierarchy; the warm start alone).
TEST(Checkpoint, ResumeAtEveryStepIsBitIdenticalWithJacobi) {
  std::vector<std::string> overrides = kCoarseGate;
  overrides.emplace_back("solver.preconditioner=jacobi");
  const Reference ref = uninterrupted("gate.json", overrides, 30);
  for (std::size_t k = 0; k <= 30; k += 3) {
    EXPECT_EQ(resumed("gate.json", overrides, ref, k), ref.final_checksum) << "resumed at step " << k;
  }
}

// Property (the control: why the hierarchy is saved): resumed with a fresh
// multigrid set-up instead of the saved one, a run that was reusing an older
// set-up iterates differently and ends elsewhere, though within the solver's
// tolerance of it. If this ever passes with equal checksums, the hierarchy
// stopped mattering and the test above lost its power.
TEST(Checkpoint, ResumeWithoutTheHierarchyDiffers) {
  std::vector<std::string> overrides = kCoarseGate;
  overrides.emplace_back("solver.preconditioner=amg");
  const Reference ref = uninterrupted("gate.json", overrides, 30);
  int differing = 0;
  for (const std::size_t k : {5, 15, 25}) {
    differing += resumed("gate.json", overrides, ref, k, false) != ref.final_checksum ? 1 : 0;
  }
  EXPECT_EQ(differing, 3);
}

// Property: across the outflow (particles removed, the boundary map
// renumbered, the PPE rows fewer) a resume is exact too: a coarse dam break
// on a 5 cm bed, whose first particles leave at about step 60.
TEST(Checkpoint, ResumeAcrossTheOutflowIsBitIdentical) {
  const std::vector<std::string> overrides = {"numerics.dx=0.007", "channel.length=0.05",
                                              "output.station_spacing=0.007"};
  const Reference ref = uninterrupted("dam_break.json", overrides, 110);
  std::size_t first_removal = 0;
  for (const StepRecord& r : ref.steps) {
    if (r.removed > 0 && first_removal == 0) first_removal = r.step;
  }
  ASSERT_GT(first_removal, 0U) << "no particle left: the test does not cross the outflow";
  ASSERT_LT(first_removal + 10, 110U);
  for (const std::size_t k : {first_removal - 1, first_removal, first_removal + 7}) {
    EXPECT_EQ(resumed("dam_break.json", overrides, ref, k), ref.final_checksum) << "resumed at step " << k;
  }
}

// Property: the checkpoint a run writes, streamed from the simulation's own
// state with no copy of it (run_scene.cpp), is byte for byte the one
// encoded from a copy of the state, with a multigrid hierarchy in it and
// after the outflow has renumbered the particles.
TEST(Checkpoint, TheStreamedCheckpointIsTheCopiedStatesBytes) {
  SceneRun run("gate.json", kCoarseGate);
  for (int k = 0; k < 3; ++k) (void)run.sim.step();
  ASSERT_GE(run.sim.state().ppe.amg_age, 0) << "no hierarchy: the test would not cover it";
  const CheckpointOrigin origin = current_origin(run.prepared.scene);
  RunProgress progress;
  progress.next_output = 2;
  progress.series = {{0.0, "particles_0000.vtp"}};
  std::ostringstream streamed(std::ios::binary);
  encode_checkpoint(streamed, origin, progress, run.sim.state_view());
  const std::string copied = encode_checkpoint(origin, progress, run.sim.state());
  EXPECT_EQ(streamed.str().size(), copied.size());
  EXPECT_TRUE(streamed.str() == copied);
  EXPECT_NO_THROW((void)decode_checkpoint(streamed.str(), "streamed"));
}

// Property: what is not a checkpoint of ours is refused with a message that
// names the cause: another file, another format version, a truncated file,
// a flipped byte (the trailing checksum).
TEST(Checkpoint, CorruptOrForeignFilesAreRefusedByName) {
  SceneRun run("gate.json", kCoarseGate);
  (void)run.sim.step();
  const std::string good = encode_checkpoint(current_origin(run.prepared.scene), {}, run.sim.state());
  const auto refused_with = [](const std::string& bytes) {
    try {
      (void)decode_checkpoint(bytes, "ck.bin");
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refused_with("{\"schema\": 1}").find("ck.bin: not an isph checkpoint"), std::string::npos);
  std::string other_format = good;
  other_format[8] = 9;
  EXPECT_NE(refused_with(other_format).find("format version 9, this binary reads 2"), std::string::npos)
      << refused_with(other_format);
  EXPECT_NE(refused_with(good.substr(0, good.size() / 2)).find("checksum does not match"), std::string::npos);
  std::string flipped = good;
  flipped[good.size() / 2] = static_cast<char>(flipped[good.size() / 2] ^ 1);
  EXPECT_NE(refused_with(flipped).find("checksum does not match"), std::string::npos);
  EXPECT_EQ(refused_with(good), "accepted");
}

// Property: FNV-1a is the published function (its test vectors), and the
// particle checksum sees one bit of any of its nine fields.
TEST(Checkpoint, ChecksumIsFnv1aOverEveryField) {
  EXPECT_EQ(fnv1a64("", 0), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a", 1), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar", 6), 0x85944171f73967e8ULL);
  EXPECT_EQ(hex64(0xaf63dc4c8601ec8cULL), "0xaf63dc4c8601ec8c");
  SceneRun run("gate.json", kCoarseGate);
  const ParticleSet& base = run.sim.particles();
  const std::uint64_t h = particle_checksum(base);
  const std::size_t i = base.size() / 2;
  for (int field = 0; field < 9; ++field) {
    ParticleSet s = base;
    std::vector<Real>* reals[] = {&s.x, &s.y, &s.vx, &s.vy, &s.p, &s.rho, &s.m};
    if (field < 7) {
      std::uint64_t bits;
      std::memcpy(&bits, &(*reals[field])[i], sizeof bits);
      bits ^= 1;  // the last bit of the mantissa
      std::memcpy(&(*reals[field])[i], &bits, sizeof bits);
    } else if (field == 7) {
      s.kind[i] = s.kind[i] == ParticleKind::Fluid ? ParticleKind::Wall : ParticleKind::Fluid;
    } else {
      s.free_surface[i] ^= 1;
    }
    EXPECT_NE(particle_checksum(s), h) << "field " << field << " of " << kParticleChecksumFields;
  }
}

}  // namespace
}  // namespace isph
