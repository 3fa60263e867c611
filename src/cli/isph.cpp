// isph: run a scene, or tell what a run of it would cost.
//
//   isph run SCENE --out DIR [--set key=value ...] [--quiet] [--resume]
//   isph info SCENE [--set key=value ...]
//   isph sweep SWEEP --out DIR [--set key=value ...] [--jobs N] [--list | --collect]
//   isph plan SCENE [--chart FILE] [--set key=value ...]
//   isph keys
//   isph --version
//
// Exit codes: 0 done; 1 usage; 2 bad input (scene, overrides, output
// directory), before any step; 3 the run failed (NaN, PPE, walls), the
// outputs written until then kept; 130 interrupted (Ctrl-C or SIGTERM),
// the current state written and resumable with --resume. A sweep exits 0
// when every point ran (a point's failed run is a result, in sweep.json),
// 2 for a bad sweep file or point, 130 interrupted.
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli/openmp_wait.hpp"
#include "isph/projections/scheme_weakly_compressible.hpp"
#include "scene/run_scene.hpp"
#include "scene/plan.hpp"
#include "scene/sweep.hpp"


namespace fs = std::filesystem;
using namespace isph;

namespace {

volatile std::sig_atomic_t g_interrupted = 0;  // the signal's number, once one came
extern "C" void on_interrupt(int number) { g_interrupted = number; }

const char* kUsage =
    "usage:\n"
    "  isph run SCENE --out DIR [--set key=value ...] [--quiet] [--resume]\n"
    "      run the scene; write particles (VTK .vtp + .pvd), steps.csv, surface profiles,\n"
    "      the resolved scene.json, run.json and checkpoint.bin into DIR; --resume continues\n"
    "      an interrupted run in DIR from its checkpoint (same scene and binary), bit-identically\n"
    "  isph info SCENE [--set key=value ...]\n"
    "      particle counts, time step, expected Courant number, steps, memory; runs nothing\n"
    "  isph sweep SWEEP --out DIR [--set key=value ...] [--jobs N] [--list | --collect]\n"
    "      run every point of a sweep file (src/scene/sweep.hpp) not already in DIR/points/,\n"
    "      then write DIR/sweep.json and DIR/sweep.csv; --list prints each point's isph run\n"
    "      command instead (for xargs -P or a job array); --collect only writes the summary\n"
    "  isph plan SCENE [--chart FILE] [--set key=value ...]\n"
    "      the cheapest measured configuration that meets the scene's accuracy.surface_rms,\n"
    "      from the speed-accuracy chart of the reproduction (src/scene/plan.hpp)\n"
    "  isph keys\n"
    "      every scene key with its default, unit, range and meaning\n"
    "  isph --version\n"
    "exit codes: 0 done, 1 usage, 2 bad input, 3 run failed, 130 interrupted\n";

struct Args {
  std::string command, scene, out, chart;
  std::vector<std::string> sets;
  bool quiet = false, help = false, version = false, resume = false, list = false, collect = false;
  unsigned jobs = 1;
};

bool parse_args(int argc, char** argv, Args& a, std::string& error) {
  if (argc < 2) {
    error = "no command";
    return false;
  }
  a.command = argv[1];
  if (a.command == "--version" || a.command == "version") {
    a.version = true;
    return true;
  }
  if (a.command == "--help" || a.command == "-h" || a.command == "help") {
    a.help = true;
    return true;
  }
  for (int k = 2; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == "--help" || arg == "-h") {
      a.help = true;
    } else if (arg == "--quiet" || arg == "-q") {
      a.quiet = true;
    } else if (arg == "--resume") {
      a.resume = true;
    } else if (arg == "--list") {
      a.list = true;
    } else if (arg == "--collect") {
      a.collect = true;
    } else if (arg == "--jobs" || arg == "-j") {
      if (k + 1 >= argc) {
        error = arg + " needs a value";
        return false;
      }
      const std::string v = argv[++k];
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (end == v.c_str() || *end != '\0' || n < 1 || n > 256) {
        error = arg + ": " + v + " is not a number of jobs from 1 to 256";
        return false;
      }
      a.jobs = static_cast<unsigned>(n);
    } else if (arg == "--out" || arg == "--set" || arg == "--chart") {
      if (k + 1 >= argc) {
        error = arg + " needs a value";
        return false;
      }
      (arg == "--out" ? a.out : arg == "--chart" ? a.chart : (a.sets.emplace_back(), a.sets.back())) = argv[++k];
    } else if (arg.rfind("--", 0) == 0) {
      error = "unknown option " + arg;
      return false;
    } else if (a.scene.empty()) {
      a.scene = arg;
    } else {
      error = "unexpected argument " + arg;
      return false;
    }
  }
  return true;
}

// Above this many particles `info` reports the estimate from the geometry
// instead of laying the particles to count them (laying 2e5 takes about
// 0.05 s; 2e7 would take seconds and gigabytes), so that it answers any
// scene at once.
constexpr double kLayToCountBelow = 2.0e5;

int info(const Args& a) {
  const Scene scene = load_scene(a.scene, a.sets);
  const SceneSetup s = build_setup(scene);  // refuses a scene that would not fit in memory
  const ResourceEstimate need = estimate_resources(s);
  const double dt = s.params.time.dt_fixed, dx = s.params.dx;
  // The fastest speed to expect: the dam-break front, 2 sqrt(g h).
  const double v = 2.0 * std::sqrt(std::abs(s.params.fluid.g.y) * scene.number("geometry.depth"));
  std::printf("scene %s (%s)\n", a.scene.c_str(), scene.text("name").c_str());
  double particles = need.particles;
  const bool wcsph = s.params.scheme == Scheme::WeaklyCompressible;
  double c0 = wcsph ? wcsph_sound_speed_estimate(s) : 0.0;
  if (need.particles < kLayToCountBelow) {
    const PreparedScene p = prepare_scene(a.scene, a.sets);
    particles = static_cast<double>(p.particles.size());
    if (wcsph) c0 = resolve_sound_speed(s.params.wcsph, s.params.fluid, p.particles);  // what the run uses
    std::printf("particles: %zu fluid, %zu wall, %zu dummy, %zu in all\n", p.fluid, p.wall, p.dummy,
                p.particles.size());
  } else {
    std::printf("particles: at most %.4g in all (from the geometry; not laid, to answer at once)\n",
                need.particles);
  }
  {
    // Where the water is between the solids' faces (walls.face, errata E-25).
    const LatticeGeometry& g = s.geometry;
    const SolidFace face = solid_face_from_name(scene.text("walls.face"));
    const double inset = face == SolidFace::HalfSpacing ? 0.5 * dx : 0.0;  // face beyond the wall line
    const NodeBox& w = g.water.front();
    const double x0 = g.origin.x + (w.a0 - 1) * dx + inset, x1 = g.origin.x + (w.a1 + 1) * dx - inset;
    const double top = g.origin.y + (w.b1 + 0.5) * dx, bed = g.origin.y + inset;
    std::printf("solid faces: %s; the water at t = 0 from x = %.5g to %.5g m (%.5g m; the scene: %g m), "
                "%.5g m deep (the scene: %g m)\n",
                to_string(face), x0, x1, x1 - x0, scene.number("geometry.tank_length"), top - bed,
                scene.number("geometry.depth"));
  }
  if (domain_lay_from_name(scene.text("domain.lay")) == DomainLay::Reach) {
    // What domain.lay = reach left out, and why (src/scene/domain_reach.hpp).
    const DomainReach& r = s.reach;
    std::printf("domain: laid by reach: the water moves at most 2 sqrt(g H) = %.3g m/s (Ritter's front) x %g s = "
                "%.3g m from ", r.speed, s.end_time, r.distance);
    if (s.is_gate) std::printf("its edge (x = %.4g m) and ", r.water_edge);
    std::printf("its surface (y = %.4g m)", r.water_top);
    if (!r.cut()) {
      std::printf("; the scene's solids end within it: nothing left out\n");
    } else {
      std::vector<std::string> as_written = a.sets;
      as_written.emplace_back("domain.lay=scene");
      double left_out = 0;
      if (need.particles < kLayToCountBelow) {
        left_out = static_cast<double>(prepare_scene(a.scene, as_written).particles.size()) - particles;
      } else {
        left_out = particle_count_bound(build_setup(load_scene(a.scene, as_written)).geometry) -
                   particle_count_bound(s.geometry);
      }
      std::printf(";\n  left out: %s%.0f wall and dummy particles:", need.particles < kLayToCountBelow ? "" : "about ",
                  left_out);
      if (r.laid_bed_end < r.scene_bed_end) {
        std::printf(" the bed past x = %.4g m (the scene's ends at %.4g m)%s", r.laid_bed_end, r.scene_bed_end,
                    r.end_wall_left_out ? " and its end wall" : "");
      }
      if (r.laid_top < r.scene_top) {
        std::printf("%s the solids above y = %.4g m (the scene's rise to %.4g m)", r.laid_bed_end < r.scene_bed_end ? ";" : "",
                    r.laid_top, r.scene_top);
      }
      std::printf(";\n  a fluid particle %s fails the run (domain.lay = scene lays it all)\n",
                  reach_bound_text(r.x, r.y).c_str());
    }
  }
  std::printf("dx = %g m, h = %g m, dt = %g s%s\n", dx, s.params.h(), dt,
              wcsph                   ? " (cap; the explicit limits below)"
              : s.params.time.adaptive ? " (cap; CFL-adaptive)"
                                       : " (fixed)");
  std::printf("expected Courant number %.2f (for 2 sqrt(g h) = %.2f m/s)\n", v * dt / dx, v);
  std::printf("steps to t = %g s: %.0f%s; output times:", s.end_time, need.steps,
              s.params.time.adaptive || wcsph ? " or more" : "");
  for (const double t : s.output_times) std::printf(" %g", t);
  const double limit = memory_limit_mib(scene);
  std::printf("\nmemory: about %.0f MiB (limit %.0f MiB, run.memory_limit_mib)\n", run_memory_mib(particles),
              limit);
  if (wcsph) {
    const double dt_a = s.params.wcsph.acoustic_courant * s.params.h() / c0;
    std::printf("method: weakly compressible (Tait gamma %g, c0 = %g m/s%s), artificial viscosity alpha %g, "
                "delta %g; acoustic step at rest %.3g s (dt = min of it, the viscous and force limits and %g s)\n",
                s.params.wcsph.gamma, c0, s.params.wcsph.sound_speed ? "" : " = 10 sqrt(2 g H)",
                s.params.wcsph.artificial_viscosity, s.params.wcsph.delta, dt_a, dt);
    return 0;
  }
  std::printf("method: %s projection, %s Laplacian, %s free surface (beta %g), P = 0 %s, surface gradient x %g\n",
              s.params.projection.c_str(), to_string(s.params.ppe.laplacian),
              to_string(s.params.free_surface.criterion), s.params.free_surface.beta,
              to_string(s.params.ppe.free_surface_pressure), s.params.surface_gradient_factor);
  return 0;
}

int run(const Args& a) {
  if (a.out.empty()) throw SceneError("--out DIR is required");
  // SIGTERM (a batch system's, or kill's, stop) as Ctrl-C: finish the step,
  // write the state, exit 130.
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  RunOptions options;
  options.resume = a.resume;
  options.progress = !a.quiet && isatty(STDERR_FILENO);
  options.interrupted = &g_interrupted;
  const RunOutcome r = run_scene(a.scene, a.sets, a.out, options);
  if (r.status == RunOutcome::Status::Failed) {
    std::fprintf(stderr, "isph: run failed: %s\nisph: the outputs written before are in %s\n", r.message.c_str(),
                 a.out.c_str());
  } else if (r.status == RunOutcome::Status::Interrupted) {
    std::fprintf(stderr, "isph: %s; state written to %s (add --resume to the same command to continue)\n",
                 r.message.c_str(), a.out.c_str());
  }
  return r.exit_code();
}

#ifndef ISPH_SOURCE_DIR
#define ISPH_SOURCE_DIR "."
#endif

int plan(const Args& a) {
  const Scene scene = load_scene(a.scene, a.sets);
  const std::string chart_file =
      a.chart.empty() ? std::string(ISPH_SOURCE_DIR) + "/reproduce/output/speed_accuracy/chart.json" : a.chart;
  std::ifstream in(chart_file);
  if (!in) throw PlanError(chart_file + ": no chart (make it: cmake --build build --target reproduce, or give --chart)");
  nlohmann::json chart;
  try {
    chart = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw PlanError(chart_file + ": not valid JSON: " + e.what());
  }
  const Plan p = plan_from_chart(scene, chart, chart_file);
  std::printf("plan for %s:", a.scene.c_str());
  if (p.target > 0) {
    std::printf(" accuracy.surface_rms = %.3g mm (mean surface RMS from the physical flow at t =", 1000 * p.target);
    for (const auto& t : chart["times"]) std::printf(" %g", t.get<double>());
    std::printf(" s)%s", p.discharge_target > 0 ? ";" : "");
  }
  if (p.discharge_target > 0) {
    std::printf(" accuracy.discharge = %.3g %% (discharge under the gate against the physical flow's, last 0.04 s)",
                100 * p.discharge_target);
  }
  std::printf("\nplanned: %s at dx = %.3g mm: %.3g mm", p.method.c_str(), 1000 * p.dx, 1000 * p.rms);
  if (std::isfinite(p.discharge_error)) std::printf(", discharge %+.2g %%", 100 * p.discharge_error);
  std::printf(" in %.3g s, %.3g us per particle-step\n", p.wall_s, p.us_per_particle_step);
  if (!p.cheapest_method.empty()) {
    std::printf("  (the cheapest, %s, %.3g mm in %.3g s, is within %.0f %% of its cost, the noise of one run: the more "
                "exact is taken)\n",
                p.cheapest_method.c_str(), 1000 * p.cheapest_rms, p.cheapest_wall_s, 100 * kCostNoise);
  }
  std::printf("  (%zu of %zu measured configurations meet the target; measured on %s scene, %s)\n", p.met, p.measured,
              chart.value("scene", "?").c_str(), p.machine.c_str());
  std::printf("run it: isph run %s", a.scene.c_str());
  for (const auto& s : p.overrides) std::printf(" --set %s", s.c_str());
  std::printf("\n");
  if (p.differences.empty()) {
    std::printf("the scene is the measured one in every key that shapes the flow\n");
  } else {
    std::printf("the scene differs from the measured one (the plan is an extrapolation) in:\n");
    for (const auto& d : p.differences) std::printf("  %s\n", d.c_str());
  }
  return 0;
}

int sweep(const Args& a, const char* argv0) {
  if (a.out.empty()) throw SceneError("--out DIR is required");
  const SweepSpec spec = load_sweep(a.scene, a.sets);
  if (a.list) {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    std::printf("%s", sweep_commands(spec, a.out, ec ? std::string(argv0) : self.string()).c_str());
    return 0;
  }
  if (a.collect) {
    (void)collect_sweep(spec, a.out);
    return 0;
  }
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  SweepOptions options;
  options.jobs = a.jobs;
  options.progress = !a.quiet;
  options.interrupted = &g_interrupted;
  const nlohmann::json s = run_sweep(spec, a.out, options);
  std::size_t failed = 0, missing = 0;
  for (const auto& p : s["points"]) {
    failed += p["status"] == "failed";
    missing += p["status"] != "failed" && p["status"] != "completed";
  }
  std::fprintf(stderr, "isph: sweep %s: %zu points, %zu runs failed (results), %zu not run; %s/sweep.json\n",
               spec.name.c_str(), s["points"].size(), failed, missing, a.out.c_str());
  return g_interrupted != 0 ? 130 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  isph::cli::use_short_openmp_spin(argv);  // threads that do not wait on a busy core
#if defined(__GLIBC__)
  // One malloc arena for every thread. By default glibc gives each thread
  // that allocates an arena of its own, and what a worker thread frees there
  // (its rows of a multigrid set-up, its share of the neighbour list) stays
  // resident: at two threads the tank of 1.15e5 particles peaked at
  // 120.5 MB against 110.7 MB at one, and at 111.5 MB with one arena
  // (/usr/bin/time -v, README "Speed"). The step allocates only between its
  // loops, so the arenas' lock costs nothing measurable.
  mallopt(M_ARENA_MAX, 1);
#endif
  Args a;
  std::string error;
  if (!parse_args(argc, argv, a, error)) {
    std::fprintf(stderr, "isph: %s\n%s", error.c_str(), kUsage);
    return 1;
  }
  if (a.help) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (a.version) {
    std::printf("isph-gate %s (git %s)\n", suite_version(), suite_git_revision());
    return 0;
  }
  try {
    if (a.command == "keys") {
      std::printf("%s", scene_key_table().c_str());
      return 0;
    }
    if (a.command != "run" && a.command != "info" && a.command != "sweep" && a.command != "plan") {
      std::fprintf(stderr, "isph: unknown command %s\n%s", a.command.c_str(), kUsage);
      return 1;
    }
    if (a.scene.empty()) {
      std::fprintf(stderr, "isph: %s needs a SCENE file\n%s", a.command.c_str(), kUsage);
      return 1;
    }
    if (a.command == "sweep") return sweep(a, argv[0]);
    if (a.command == "plan") return plan(a);
    return a.command == "info" ? info(a) : run(a);
  } catch (const PlanError& e) {
    std::fprintf(stderr, "isph: %s\n", e.what());
    return 2;
  } catch (const SweepError& e) {
    std::fprintf(stderr, "isph: %s\n", e.what());
    return 2;
  } catch (const SceneError& e) {
    std::fprintf(stderr, "isph: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "isph: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isph: %s\n", e.what());
    return 3;
  }
}
