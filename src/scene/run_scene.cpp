#include "scene/run_scene.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>

#include "io/output.hpp"
#include "isph/diagnostics/flow_diagnostics.hpp"
#include "isph/simulation/simulation.hpp"
#include "scene/checkpoint.hpp"

#ifndef ISPH_VERSION
#define ISPH_VERSION "unknown"
#endif
#include "isph_git_revision.hpp"  // generated at each build: src/git_revision.cmake

namespace fs = std::filesystem;

namespace isph {

const char* suite_version() { return ISPH_VERSION; }
const char* suite_git_revision() { return ISPH_GIT_REVISION; }

PreparedScene prepare_scene(const std::string& path, const std::vector<std::string>& overrides) {
  PreparedScene p{load_scene(path, overrides), {}, {}, {}};
  p.setup = build_setup(p.scene);
  p.map = lay_particles(p.setup.geometry, p.setup.params.fluid, p.particles);
  jitter_fluid_positions(p.particles, p.setup.jitter * p.setup.params.dx, p.setup.seed);
  for (const auto k : p.particles.kind) {
    (k == ParticleKind::Fluid ? p.fluid : k == ParticleKind::Wall ? p.wall : p.dummy)++;
  }
  return p;
}

namespace {

// The weakly compressible scheme adds one column at the end, dt_limit
// (which limit bounded the step).
std::string steps_header(Scheme scheme) {
  return std::string("step,t,dt,courant,vmax,fluid_particles,surface_particles,ppe_unknowns,ppe_iterations,"
         "ppe_residual,ppe_atmospheric,Ed_interior_continuity,Ed_all_continuity,Ed_interior_summation,"
         "Ed_all_summation,mean_abs_interior_summation,penetrations,pushed_out,outside_domain,removed_step,"
         "removed_total,fluid_mass,mass_out,mass_balance,front_x,discharge_gate,t_search,t_density,t_ppe_assembly,t_ppe_solve,t_update,"
         "speed_ratio,closest_pair_dx,density_drift,hydrostatic_error,interior_surface,trip_overspeed,"
         "trip_clustering,trip_density_drift,trip_hydrostatic_error,trip_interior_surface") +
         (scheme == Scheme::WeaklyCompressible ? ",dt_limit\n" : "\n");
}

std::string steps_row(const StepReport& r, const Simulation& sim, double front, double q) {
  // (inside + out - initial) / initial: zero to rounding, or the run fails.
  const double balance = (r.fluid_mass + sim.mass_out() - sim.initial_fluid_mass()) / sim.initial_fluid_mass();
  std::ostringstream o;
  o << std::setprecision(9) << r.step << ',' << r.t << ',' << r.dt << ',' << r.courant << ',' << r.vmax
    << ',' << r.fluid_particles << ',' << r.surface_count << ',' << r.ppe.unknowns << ',' << r.ppe.iterations << ','
    << r.ppe.residual << ',' << r.ppe.atmospheric << ',' << r.error.interior_continuity << ',' << r.error.all_continuity << ','
    << r.error.interior_summation << ',' << r.error.all_summation << ','
    << r.error.interior_mean_abs_summation << ',' << r.penetrations << ',' << r.pushed_out << ',' << r.outside_domain << ','
    << r.removed << ',' << sim.removed_total() << ',' << r.fluid_mass << ',' << sim.mass_out() << ','
    << balance << ',' << front << ',' << q << ',' << r.timings.search
    << ',' << r.timings.density << ',' << r.timings.ppe_assembly << ',' << r.timings.ppe_solve << ','
    << r.timings.update;
  const DetectorReadings& d = r.detectors;
  o << ',' << d.speed_ratio << ',' << d.closest_pair_dx << ',' << d.density_drift << ',' << d.hydrostatic_error << ','
    << d.interior_surface;
  for (std::size_t k = 0; k < kMeasuredFailures.size(); ++k) o << ',' << (d.has(k) ? 1 : 0);
  if (sim.parameters().scheme == Scheme::WeaklyCompressible) o << ',' << to_string(r.dt_limit);
  o << '\n';
  return o.str();
}

const char* to_string(RunOutcome::Status s) {
  return s == RunOutcome::Status::Completed ? "completed"
         : s == RunOutcome::Status::Failed  ? "failed"
                                            : "interrupted";
}

// A resumed run's steps.csv: cut after the rows the checkpoint had (the
// steps that ran after it run again), then appended to.
std::ofstream reopen_steps_csv(const fs::path& file, std::uint64_t bytes) {
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  if (ec || size < bytes) {
    throw SceneError(file.string() + ": shorter than the checkpoint says it was (" + std::to_string(bytes) +
                     " bytes); cannot resume");
  }
  fs::resize_file(file, bytes, ec);
  if (ec) throw SceneError(file.string() + ": cannot cut back to the checkpoint: " + ec.message());
  std::ofstream steps(file, std::ios::app);
  if (!steps) throw SceneError(file.string() + ": cannot write");
  return steps;
}

}  // namespace

namespace {
// The 1-minute load average (NaN where /proc has none): a run's wall time is
// comparable only on a quiet machine, so run.json says how quiet it was.
double load_average_now() {
  std::ifstream in("/proc/loadavg");
  double l = NAN;
  in >> l;
  return l;
}
}  // namespace

RunOutcome run_scene(const std::string& path, const std::vector<std::string>& overrides, const fs::path& dir,
                     const RunOptions& options) {
  const double load_at_start = load_average_now();
  // Everything that can be refused is checked before the first step.
  PreparedScene p = prepare_scene(path, overrides);
  std::error_code ec;
  fs::create_directories(dir, ec);
  {
    std::ofstream probe(dir / ".isph_write_test");
    if (ec || !probe) throw SceneError(dir.string() + ": cannot create or write the output directory");
  }
  fs::remove(dir / ".isph_write_test", ec);
  // A resume is refused here, before any step, if the checkpoint is not of
  // this scene and binary (checkpoint.hpp).
  std::optional<Checkpoint> resumed;
  if (options.resume) resumed = checkpoint_to_resume(dir, p.scene);
  const CheckpointOrigin origin = current_origin(p.scene);
  write_atomically(dir / "scene.json", p.scene.nested().dump(2) + "\n");

  const SceneSetup& setup = p.setup;
  const std::size_t initial = p.particles.size();
  Simulation sim(std::move(p.particles), std::move(p.map), setup.params, flow_box_m(setup.geometry));
  const Real dx = setup.params.dx, rho0 = setup.params.fluid.rho0;
  const Real section = setup.is_gate ? 0.5 * (setup.stations.gate_upstream + setup.stations.gate_downstream) : 0.0;
  RunProgress progress;  // what a checkpoint saves besides the simulation
  auto& series = progress.series;
  auto& next_output = progress.next_output;
  // Every output file names what made it (never a path of this machine).
  const std::string provenance = "scene " + p.scene.text("name") + " (" + fs::path(path).filename().string() +
                                 (overrides.empty() ? "" : " with the overrides in run.json") +
                                 "), resolved scene fnv1a64 " + hex64(scene_hash(p.scene)) + "; isph-gate " +
                                 suite_version() + " (git " + suite_git_revision() + ")";
  auto write_state = [&](const std::string& tag, const ParticleSet& state, double time) {
    const std::string name = "particles_" + tag + ".vtp";
    // Streamed to the files: at 1e6 particles the two texts held 180 MB more than the run.
    write_atomically(dir / name, [&](std::ostream& o) { write_vtk_polydata(o, state, time, provenance); });
    write_atomically(dir / ("particles_" + tag + ".csv"),
                     [&](std::ostream& o) { write_particles_csv(o, state, time, provenance); });
    series.emplace_back(time, name);
    write_atomically(dir / "particles.pvd", pvd_series(series));
    const SurfaceProfile profile = free_surface_profile(
        state, sim.workspace().kernel(), rho0, dx,
        setup.stations.bed_end, p.scene.number("output.station_spacing"), setup.solid_x_ranges);
    write_atomically(dir / ("surface_" + tag + ".csv"), surface_csv(profile, time, provenance));
  };
  auto write_output = [&](const std::string& tag) { write_state(tag, sim.particles(), sim.time()); };
  auto tag_of = [](std::size_t k) {
    char buf[24];  // room for any size_t: no truncation warning
    std::snprintf(buf, sizeof buf, "%04zu", k);
    return std::string(buf);
  };
  // An output time is due once a step reaches it, to the rounding of a sum
  // of steps (a millionth of the largest step the run can take: the
  // explicit scheme's is its acoustic step at rest, far below numerics.dt).
  // The step that passes it is not shortened: the output is written at its
  // time from the step's two ends (state_within_step, io/output.hpp).
  double largest_step = setup.params.time.dt_fixed;
  if (setup.params.scheme == Scheme::WeaklyCompressible) {
    const WcsphParameters& w = sim.parameters().wcsph;
    largest_step = std::min(largest_step, w.acoustic_courant * setup.params.h() / w.resolved_sound_speed);
  }
  const double slack = 1e-6 * largest_step;
  auto due = [&](double t) {
    return next_output < setup.output_times.size() && t >= setup.output_times[next_output] - slack;
  };
  StepStart before;  // the state at the start of the step, for the outputs inside it
  std::ofstream steps;
  if (resumed) {
    sim.restore(std::move(resumed->simulation));
    progress = std::move(resumed->progress);
    progress.resumed_at.push_back(sim.steps());
    steps = reopen_steps_csv(dir / "steps.csv", progress.steps_csv_bytes);
    // The state at the interrupt is the checkpoint's: its files are superseded,
    // and the series is the checkpoint's again (without them).
    for (const char* stale : {"particles_interrupted.vtp", "particles_interrupted.csv", "surface_interrupted.csv",
                              "particles_failed.vtp", "particles_failed.csv", "surface_failed.csv"}) {
      fs::remove(dir / stale, ec);
    }
    write_atomically(dir / "particles.pvd", pvd_series(series));
  } else {
    if (due(0.0)) write_output(tag_of(next_output++));
    steps.open(dir / "steps.csv", std::ios::trunc);
    if (!steps) throw SceneError((dir / "steps.csv").string() + ": cannot write");
    const std::string header = steps_header(setup.params.scheme);
    steps << header << std::flush;
    progress.steps_csv_bytes = header.size();
  }
  const std::size_t first_step = sim.steps();
  const auto max_steps = p.scene.values.at("run.max_steps").get<std::size_t>();

  const auto t0 = std::chrono::steady_clock::now();
  auto last_progress = t0;
  const double earlier_wall_time = progress.wall_time;
  PhaseTimings& total = progress.timings;
  std::size_t checkpoint_step = first_step;  // the step of the checkpoint on disk
  auto write_checkpoint = [&] {
    progress.wall_time = earlier_wall_time + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_atomically(dir / kCheckpointFile,
                     [&](std::ostream& out) { encode_checkpoint(out, origin, progress, sim.state_view()); });
    checkpoint_step = sim.steps();
  };
  if (!resumed) write_checkpoint();  // step 0: a run stopped before its first output resumes from here
  RunOutcome out;
  try {
    while (sim.time() < setup.end_time - slack) {
      if (sim.steps() >= max_steps) {
        throw RunFailure(FailureKind::StepLimit, "step " + std::to_string(sim.steps()) + " (t = " + std::to_string(sim.time()) +
                         " s): run.max_steps = " + std::to_string(max_steps) +
                         " reached before numerics.end_time (the CFL step shrank)");
      }
      if (next_output < setup.output_times.size()) before.take(sim.particles(), sim.time());
      const StepReport r = sim.step();
      total += r.timings;
      for (std::size_t k = 0; k < kMeasuredFailures.size(); ++k) {
        if (r.detectors.has(k) && progress.first_trip_step[k] == 0) {
          progress.first_trip_step[k] = r.step;
          progress.first_trip_t[k] = r.t;
        }
      }
      const double front = setup.is_gate ? front_position(sim.particles(), 0.0, dx) : 0.0;
      const double q = setup.is_gate ? discharge(sim.particles(), section, dx, rho0) : 0.0;
      const std::string row = steps_row(r, sim, front, q);
      steps << row << std::flush;
      progress.steps_csv_bytes += row.size();
      if (due(sim.time())) {
        while (due(sim.time())) {
          // Passed by more than rounding: the state at the output time, on
          // the step's path; if the step moved particles otherwise (outflow,
          // push-out), its end, as close as the run came.
          const double t_out = setup.output_times[next_output];
          if (sim.time() - t_out > slack && r.removed == 0 && r.pushed_out == 0) {
            write_state(tag_of(next_output++), state_within_step(before, sim.particles(), sim.time(), t_out), t_out);
          } else {
            write_output(tag_of(next_output++));
          }
        }
        write_checkpoint();
      }
      const auto now = std::chrono::steady_clock::now();
      if (options.progress && std::chrono::duration<double>(now - last_progress).count() > 0.5) {
        const double wall = std::chrono::duration<double>(now - t0).count();
        const double rate = static_cast<double>(sim.steps() - first_step) / wall;
        const double eta = (setup.end_time - sim.time()) / r.dt / rate;
        std::fprintf(stderr, "\rt = %.4f / %.4f s  step %zu  %.1f steps/s  ETA %.0f s  PPE %d it   ",
                     sim.time(), setup.end_time, sim.steps(), rate, eta, r.ppe.iterations);
        last_progress = now;
      }
      if (options.interrupted != nullptr && *options.interrupted != 0) {
        // The checkpoint first: the interrupted state's entry in particles.pvd
        // is not part of the run a resume continues.
        if (checkpoint_step != sim.steps()) write_checkpoint();
        write_output("interrupted");
        out.status = RunOutcome::Status::Interrupted;
        out.message = std::string("interrupted by ") + (*options.interrupted == SIGTERM ? "SIGTERM" : "SIGINT") +
                      " at step " + std::to_string(sim.steps()) + ", t = " + std::to_string(sim.time()) + " s";
        break;
      }
    }
    if (out.status == RunOutcome::Status::Completed && checkpoint_step != sim.steps()) write_checkpoint();
  } catch (const RunFailure& e) {
    out.status = RunOutcome::Status::Failed;
    out.message = e.what();  // the checkpoint of the last output time stays (checkpoint.hpp)
    out.failure = to_string(e.kind());
    // The state where the failure was found, for a look in ParaView at the
    // particle the message names (after the PPE failed: the positions r* of
    // the unfinished step). Its own failure to write loses nothing else.
    try {
      write_output("failed");
    } catch (const std::exception& w) {
      out.message += std::string(" (the failed state was not written: ") + w.what() + ")";
    }
    for (std::size_t k = 0; k < kMeasuredFailures.size(); ++k) {  // a stopping detector's trip
      if (kMeasuredFailures[k] == e.kind() && progress.first_trip_step[k] == 0) {
        progress.first_trip_step[k] = sim.steps();
        progress.first_trip_t[k] = sim.time();
      }
    }
  }
  if (options.progress) std::fprintf(stderr, "\n");
  out.steps = sim.steps();
  out.simulated_time = sim.time();
  out.wall_time = earlier_wall_time + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json rj;
  rj["scene"] = p.scene.nested();
  rj["scene_file"] = path;
  rj["scene_hash"] = {{"fnv1a64", hex64(scene_hash(p.scene))}, {"of", "the resolved scene, compact JSON"}};
  rj["overrides"] = overrides;
  rj["version"] = suite_version();
  rj["git_revision"] = suite_git_revision();
  rj["binary_fnv1a64"] = hex64(running_binary_hash());
  rj["threads"] = omp_get_max_threads();
  rj["load_average_1min_at_start"] = std::isfinite(load_at_start) ? nlohmann::json(load_at_start) : nlohmann::json();
  {
    // Speed choices only, the bits the same either way (isph/sph/thread_choice.hpp).
    const auto use = sim.workspace().ppe().team_use();
    rj["thread_choice"] = {
        {"policy", thread_choice_fixed() ? "fixed (ISPH_THREAD_CHOICE)" : "measured"},
        {"steps_choosing", sim.thread_choice().pieces()},
        {"steps_on_all_threads", sim.thread_choice().pieces_on_all_threads()},
        {"ppe_solves_choosing", use.solves},
        {"ppe_solves_on_team", use.team_solves}};
  }
  rj["status"] = to_string(out.status);
  rj["message"] = out.message;
  rj["failure"] = out.failure.empty() ? nlohmann::json() : nlohmann::json(out.failure);
  {
    nlohmann::json first = nlohmann::json::object();
    for (std::size_t k = 0; k < kMeasuredFailures.size(); ++k) {
      first[to_string(kMeasuredFailures[k])] =
          progress.first_trip_step[k] == 0
              ? nlohmann::json()
              : nlohmann::json{{"step", progress.first_trip_step[k]}, {"t", progress.first_trip_t[k]}};
    }
    rj["detectors"] = {{"action", p.scene.text("detectors.action")},
                       {"reference_speed_m_s", sim.detectors().reference_speed()},
                       {"first_trip", first}};
  }
  rj["steps"] = out.steps;
  rj["simulated_time_s"] = out.simulated_time;
  rj["wall_time_s"] = out.wall_time;
  rj["timings_s"] = {{"search", total.search},           {"density", total.density},
                     {"ppe_assembly", total.ppe_assembly}, {"ppe_solve", total.ppe_solve},
                     {"update", total.update}};
  rj["particles"] = {{"initial", initial},
                     {"fluid", p.fluid},
                     {"wall", p.wall},
                     {"dummy", p.dummy},
                     {"removed", sim.removed_total()},
                     {"mass_out_kg_per_m", sim.mass_out()}};
  rj["state_checksum"] = {{"fnv1a64", hex64(particle_checksum(sim.particles()))},
                          {"fields", kParticleChecksumFields},
                          {"step", sim.steps()}};
  rj["checkpoint"] = {{"file", kCheckpointFile}, {"step", checkpoint_step}};
  rj["resumed_at_steps"] = progress.resumed_at;
  if (setup.params.scheme == Scheme::WeaklyCompressible) {
    const Real c0 = sim.parameters().wcsph.resolved_sound_speed;
    rj["wcsph"] = {{"sound_speed_m_per_s", c0},
                   {"sound_speed_from", setup.params.wcsph.sound_speed
                                            ? "wcsph.sound_speed"
                                            : "10 sqrt(2 g H), H the highest fluid particle above the lowest at the start"},
                   {"tait_B_Pa", tait_stiffness(rho0, c0, setup.params.wcsph.gamma)}};
  }
  write_atomically(dir / "run.json", rj.dump(2) + "\n");
  return out;
}

}  // namespace isph
