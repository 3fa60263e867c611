/**
# Performance: the speed of the suite, reported beside its peers

Not an artefact of the paper (its Table 1 gives one wall time, target
`table1`): how fast the suite is against the fastest
implicit SPH, how its cost grows with N, and what the PPE tolerance buys.
Speed is only ever reported (every comparison of this target is of kind
"report"); its quick ranges check that the pipeline produced finite,
physical numbers, never a speed.

Sections 1-3 run on ONE OpenMP thread (omp_set_num_threads(1), restored
after): the peers' numbers are for one core, and one thread is also the
measurement least disturbed by another process on a shared two-core machine
(two OpenMP threads wait at every barrier for the slower core). Section 4
measures exactly that. The 1-minute load average at the start and end of the
target is written beside the numbers.

1. *The dam break of Koshizuka & Oka (1996)*, ko_dam_break.json: a 1 m x 2 m
   column in a 4 m closed tank, dx = 0.02 m, C = 0.4, to 0.5 s: the
   benchmark peers publish. Run with the defaults (GMRES + multigrid to a
   relative residual of 1e-5), with the defaults before GMRES (BiCGSTAB +
   multigrid to 1e-6, in the same target so that their ratio shares a
   machine and a load) and with BiCGSTAB + Jacobi to 1e-6: wall time
   (run.json, as Table 1), steps,
   microseconds per particle-step, PPE iterations per step, and the density
   error index of Eq. (24) in both forms (steps.csv: the continuity density
   of Eq. (20) with rho_{t+1}, and the summation density of Eq. (2)) over
   the interior, as the largest |E_d| over the run and at the end. The
   peers: SPlisHSPlasH's DFSPH 1.9 s and DualSPHysics's WCSPH 31.7 s on one
   core of this kind of machine; the suite itself took 11.2 s before its
   multigrid preconditioner.
2. *A small scaling sweep*: the tank at rest (step_scaling.hpp, the same
   measurement as verification/benchmarks/scaling_benchmark.cpp, which goes
   to 1e6 particles) at four spacings up to about 4e4 particles, 2 warm-up
   and 30 timed steps each (10 gave the largest point 1.31 and 1.82 us a
   particle-step in two reports of bit-identical code), both
   preconditioners; the least-squares
   exponent p of t_step ~ N^p. OUT/performance/scaling.csv.
3. *The PPE solver and tolerance on the gate*, gate.json with GMRES and
   with BiCGSTAB (both with the multigrid) at solver.tolerance in {1e-2,
   1e-3, 1e-4, 1e-5, 1e-6, 1e-8, 1e-10}, against BiCGSTAB at 1e-10 as the
   reference: the RMS difference of the free-surface profiles at t = 0.14 s
   (profile_rms_difference, the measure of Table 2), the relative difference
   of the mean discharge under the gate over the last 0.04 s, the largest
   interior E_d (continuity), the mean PPE iterations per step, and the wall
   time. The default tolerance (1e-5, poisson_solver.hpp) is read off this
   study. OUT/performance/tolerance.csv (gmres), tolerance_bicgstab.csv.
4. *Two threads*, the dam break with the defaults at 1 and 2 OpenMP
   threads, then both again while a thread of this program keeps a core
   busy (BusyCore: what another user's process does on a shared machine):
   the speed-up of 2 threads over 1, and each busy time over the idle
   one-thread time; at 2 threads, how many steps and PPE solves the
   measured choice of threads (thread_choice.hpp) ran on both.
   OUT/performance/threads.csv.
Quick mode (--quick): the dam break at dx = 0.05 m, the sweep at three
coarse spacings (5 timed steps), the tolerance study at the quick spacing
of every target (manifest "quick").
*/
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "isph/diagnostics/flow_diagnostics.hpp"
#include "reproduce.hpp"
#include "step_scaling.hpp"

namespace isph::reproduce {
namespace {

// The peers' wall times for the dam break on one core of this machine kind.
constexpr double kDfsphSeconds = 1.9;         // SPlisHSPlasH, DFSPH
constexpr double kDualSphysicsSeconds = 31.7;  // DualSPHysics, WCSPH
constexpr double kBaselineSeconds = 11.2;     // this suite before the multigrid preconditioner

std::string tolerance_tag(double tol) {
  char b[16];
  std::snprintf(b, sizeof b, "%.0e", tol);  // 1e-02
  std::string s = b;
  // "1e-02" -> "1e-2" (the ids of the manifest)
  const auto e = s.find("e-0");
  if (e != std::string::npos) s.erase(e + 2, 1);
  return s;
}

// Keeps one core busy while it lives, as another user's process on a shared
// machine would: a thread of its own (not of OpenMP's team) doing arithmetic
// without a pause until it is stopped.
class BusyCore {
 public:
  BusyCore()
      : thread_([this] {
          volatile double x = 1.0;
          while (!stop_.load(std::memory_order_relaxed)) {
            for (int k = 0; k < 100000; ++k) x = x * 1.0000001 + 1e-9;
          }
        }) {}
  ~BusyCore() {
    stop_.store(true);
    thread_.join();
  }
  BusyCore(const BusyCore&) = delete;
  BusyCore& operator=(const BusyCore&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// ------------------------------------------------------------ 1. the dam break

void dam_break(Context& ctx) {
  std::ostringstream remark;
  // Quick: a coarse column (20 x 40 fluid particles); the runner's quick
  // overrides come first, the coarse spacing after them wins.
  const std::vector<std::string> quick_spacing =
      ctx.quick ? std::vector<std::string>{"numerics.dx=0.05"} : std::vector<std::string>{};
  // amg: the defaults (GMRES + multigrid at 1e-5); previous: the defaults
  // before GMRES (BiCGSTAB + multigrid at 1e-6), measured in the same run so
  // that the ratio of the two is not a comparison across machines or loads;
  // jacobi: BiCGSTAB + the diagonal at 1e-6.
  struct Configuration {
    std::string name;
    std::vector<std::string> sets;
  };
  const Configuration configurations[] = {
      {"amg", {}},
      {"previous", {"solver.krylov=bicgstab", "solver.tolerance=1e-6"}},
      {"jacobi", {"solver.krylov=bicgstab", "solver.tolerance=1e-6", "solver.preconditioner=jacobi"}}};
  double wall[3] = {NAN, NAN, NAN};
  int k = 0;
  for (const Configuration& c : configurations) {
    const std::string& solver = c.name;
    std::vector<std::string> sets = quick_spacing;
    sets.insert(sets.end(), c.sets.begin(), c.sets.end());
    const Run& r = ctx.run("performance_ko_" + solver, "ko_dam_break.json", sets);
    const auto& j = r.run_json;
    const double n = j["particles"]["initial"].get<double>();
    const double steps = j["steps"].get<double>();
    const double seconds = j["wall_time_s"].get<double>();
    const Table s = read_csv(r.dir / "steps.csv");
    double continuity_max = 0, summation_max = 0, iterations = 0;
    for (std::size_t i = 0; i < s.rows(); ++i) {
      continuity_max = std::max(continuity_max, std::abs(s["Ed_interior_continuity"][i]));
      summation_max = std::max(summation_max, std::abs(s["Ed_interior_summation"][i]));
      iterations += s["ppe_iterations"][i];
    }
    const bool completed = r.outcome.status == RunOutcome::Status::Completed && s.rows() > 0;
    const std::string id = "ko_" + solver + "_";
    if (k == 0) {
      ctx.book->record("performance", "ko_points_all", n);
      ctx.book->record("performance", "ko_points_fluid", j["particles"]["fluid"].get<double>());
    }
    ctx.book->record("performance", id + "reached_time", r.outcome.simulated_time);
    ctx.book->record("performance", id + "wall_time_s", completed ? seconds : NAN);
    ctx.book->record("performance", id + "steps", steps);
    ctx.book->record("performance", id + "us_per_particle_step", completed ? 1e6 * seconds / (n * steps) : NAN);
    ctx.book->record("performance", id + "ppe_iterations", s.rows() ? iterations / static_cast<double>(s.rows()) : NAN);
    ctx.book->record("performance", id + "Ed_continuity_max", s.rows() ? continuity_max : NAN);
    ctx.book->record("performance", id + "Ed_continuity_end",
                     s.rows() ? std::abs(s["Ed_interior_continuity"].back()) : NAN);
    ctx.book->record("performance", id + "Ed_summation_max", s.rows() ? summation_max : NAN);
    ctx.book->record("performance", id + "Ed_summation_end",
                     s.rows() ? std::abs(s["Ed_interior_summation"].back()) : NAN);
    if (!completed) remark << "The dam break with " << solver << " did not complete: " << r.outcome.message << ". ";
    wall[k++] = seconds;
  }
  remark << "Dam break (Koshizuka & Oka, ko_dam_break.json" << (ctx.quick ? ", quick: dx = 0.05 m" : "")
         << ") on one thread, wall time to 0.5 s including its outputs: " << fixed(wall[0], 2)
         << " s with the defaults (gmres + amg, 1e-5), " << fixed(wall[1], 2)
         << " s with the previous defaults (bicgstab + amg, 1e-6: the defaults take "
         << fixed(wall[0] / wall[1], 2) << " of its time, in the same run), " << fixed(wall[2], 2)
         << " s with bicgstab + jacobi at 1e-6; beside SPlisHSPlasH DFSPH " << kDfsphSeconds
         << " s and DualSPHysics WCSPH " << kDualSphysicsSeconds
         << " s on one core of this machine kind, and the suite's " << kBaselineSeconds
         << " s before its multigrid preconditioner (amg: " << fixed(wall[0] / kDfsphSeconds, 1) << " x DFSPH's time, "
         << fixed(wall[0] / kDualSphysicsSeconds, 2) << " x DualSPHysics's, " << fixed(wall[0] / kBaselineSeconds, 2)
         << " x the baseline).";
  ctx.book->remark("performance", remark.str());
}

// ------------------------------------------------------------ 2. the scaling sweep

void scaling_sweep(Context& ctx, const fs::path& dir) {
  std::ostringstream remark;
  // Spacings for about 2.3e3, 5e3, 1.4e4, 3.7e4 particles (quick: 6e2 ... 2.3e3).
  const std::vector<Real> spacings =
      ctx.quick ? std::vector<Real>{0.007, 0.005, 0.0035} : std::vector<Real>{0.0035, 0.0022, 0.0013, 0.0008};
  const int warmup = 2, timed = ctx.quick ? 5 : 30;
  std::vector<std::vector<double>> rows;
  const std::pair<const char*, PpePreconditioner> solvers[] = {{"jacobi", PpePreconditioner::Diagonal},
                                                               {"amg", PpePreconditioner::Multigrid}};
  int code = 0;
  for (const auto& [name, preconditioner] : solvers) {
    std::vector<std::pair<double, double>> n_and_wall;
    double largest_n = 0, largest_us = NAN;
    std::printf("  scaling sweep, tank at rest, %s:", name);
    for (const Real dx : spacings) {
      scaling::LaidScene l = scaling::tank_at_rest(dx, preconditioner);
      Simulation sim(std::move(l.particles), std::move(l.map), l.params, l.flow_box);
      double n = NAN;
      scaling::StepCost c;
      try {
        c = scaling::measure_steps(sim, warmup, timed);
        n = static_cast<double>(c.particles);
      } catch (const RunFailure& e) {
        remark << "The scaling sweep's tank at dx = " << dx << " m with " << name << " failed: " << e.what() << ". ";
        continue;
      }
      const auto& t = c.phase_seconds;
      rows.push_back({static_cast<double>(code), n, static_cast<double>(c.fluid), dx, t.search, t.density,
                      t.ppe_assembly, t.ppe_solve, t.update, c.wall_seconds, c.ppe_iterations,
                      c.us_per_particle_step()});
      n_and_wall.emplace_back(n, c.wall_seconds);
      if (n > largest_n) {
        largest_n = n;
        largest_us = c.us_per_particle_step();
      }
      std::printf(" N=%.0f %.4f s/step %.1f it;", n, c.wall_seconds, c.ppe_iterations);
    }
    std::printf("\n");
    const scaling::PowerLaw f = scaling::fit_power_law(n_and_wall);
    ctx.book->record("performance", std::string("scaling_exponent_") + name, f.exponent);
    ctx.book->record("performance", std::string("scaling_us_per_particle_step_") + name, largest_us);
    remark << "Tank at rest, " << name << ": t_step ~ N^" << fixed(f.exponent, 2) << " over N = " << f.n_min
           << " ... " << f.n_max << " (" << f.points << " spacings). ";
    ++code;
  }
  std::ostringstream machine;
  machine << "tank at rest (solver 0 jacobi, 1 amg), " << timed << " timed steps after " << warmup << " warm-up; 1 thread; "
          << ctx.machine << "; load " << fixed(load_average_1min(), 2);
  write_csv(dir / "scaling.csv", machine.str(),
            {"solver", "particles", "fluid", "dx", "t_search", "t_density", "t_ppe_assembly", "t_ppe_solve",
             "t_update", "t_wall", "ppe_iterations", "us_per_particle_step"},
            rows);
  remark << "Each point: " << warmup << " warm-up steps, then " << timed << " timed; wall time around Simulation::step.";
  ctx.book->remark("performance", remark.str());
}

// ------------------------------------------------------------ 3. the PPE tolerance

void tolerance_study(Context& ctx, const fs::path& dir) {
  const double reference = 1e-10;
  const std::vector<double> tolerances = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-8, reference};
  const double t_compare = 0.14;
  const double discharge_window = 0.04;  // the mean discharge over the last 0.04 s of the run
  auto run_at = [&](const std::string& krylov, double tol) -> const Run& {
    return ctx.run("performance_gate_" + krylov + "_tol_" + tolerance_tag(tol), "gate.json",
                   {"solver.krylov=" + krylov, "solver.tolerance=" + tolerance_tag(tol),
                    "numerics.output_times=[0,0.14]"});
  };
  auto surface_at = [&](const Run& r) -> std::optional<SurfaceProfile> {
    for (std::size_t k = 0; k < r.output_times.size(); ++k) {
      if (std::abs(r.output_times[k] - t_compare) < 5e-4) return read_surface_csv(r.surface_csv(k).string());
    }
    return std::nullopt;
  };
  struct Summary {
    double iterations = NAN, discharge = NAN, ed_continuity = NAN;
  };
  auto summary = [&](const Run& r) {
    const Table s = read_csv(r.dir / "steps.csv");
    Summary out;
    if (!s.rows()) return out;
    double sum = 0, q = 0, ed = 0;
    std::size_t in_window = 0;
    const double t_end = s["t"].back();
    for (std::size_t i = 0; i < s.rows(); ++i) {
      sum += s["ppe_iterations"][i];
      ed = std::max(ed, std::abs(s["Ed_interior_continuity"][i]));
      if (s["t"][i] > t_end - discharge_window) {
        q += s["discharge_gate"][i];
        ++in_window;
      }
    }
    out.iterations = sum / static_cast<double>(s.rows());
    out.discharge = in_window ? q / static_cast<double>(in_window) : NAN;
    out.ed_continuity = ed;
    return out;
  };
  // One reference for both methods: BiCGSTAB at 1e-10, the suite's solver
  // before GMRES was its default.
  const Run& ref = run_at("bicgstab", reference);
  const auto ref_surface = surface_at(ref);
  const Summary ref_summary = summary(ref);
  for (const std::string krylov : {"gmres", "bicgstab"}) {
    std::ostringstream remark;  // one paragraph per method
    std::vector<std::vector<double>> rows;
    const std::string prefix = krylov == "gmres" ? "tol_" : "tol_bicgstab_";
    for (const double tol : tolerances) {
      const Run& r = run_at(krylov, tol);
      const auto surface = surface_at(r);
      const bool is_reference = krylov == "bicgstab" && tol == reference;
      const double rms = is_reference ? NAN
                         : (surface && ref_surface) ? profile_rms_difference(*surface, *ref_surface)
                                                    : NAN;
      const Summary m = summary(r);
      const double discharge = is_reference ? NAN : std::abs(m.discharge - ref_summary.discharge) / ref_summary.discharge;
      const double wall = r.run_json["wall_time_s"].get<double>();
      rows.push_back({tol, rms, discharge, m.ed_continuity, m.iterations, wall, static_cast<double>(r.outcome.steps)});
      const std::string tag = tolerance_tag(tol);
      if (!is_reference) ctx.book->record("performance", prefix + "rms_" + tag, rms);
      ctx.book->record("performance", prefix + "iterations_" + tag, m.iterations);
      if (krylov == "gmres") {
        ctx.book->record("performance", "tol_discharge_" + tag, discharge);
        ctx.book->record("performance", "tol_Ed_continuity_max_" + tag, m.ed_continuity);
      }
    }
    write_csv(dir / (krylov == "gmres" ? "tolerance.csv" : "tolerance_bicgstab.csv"),
              "gate.json, " + krylov + " + amg: PPE relative tolerance against the surface RMS difference [m] at t = 0.14 s "
              "and the relative difference of the mean discharge under the gate over the last 0.04 s, both from the "
              "bicgstab 1e-10 run (nan: the reference itself), the largest interior |E_d| of Eq. (24) (continuity), "
              "mean PPE iterations per step, wall time [s]; 1 thread; " + ctx.machine + "; load " +
                  fixed(load_average_1min(), 2),
              {"tolerance", "surface_rms_vs_1e-10", "discharge_vs_1e-10", "Ed_continuity_max", "ppe_iterations",
               "wall_time_s", "steps"},
              rows);
    remark << "PPE tolerance on the gate with " << krylov
           << " (wall time of the run, mean iterations per step, surface RMS difference at 0.14 s and relative "
              "discharge difference from the bicgstab 1e-10 run):";
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const auto& row = rows[k];
      remark << (k ? "; " : " ") << tolerance_tag(row[0]) << ": " << fixed(row[5], 2) << " s, " << fixed(row[4], 1)
             << " it"
             << (std::isnan(row[1]) ? " (the reference)"
                                    : ", " + three_digits(row[1]) + " m, discharge " + three_digits(row[2]));
    }
    remark << ".";
    ctx.book->remark("performance", remark.str());
  }
}

// ------------------------------------------------------------ 4. two threads

void threads_study(Context& ctx, const fs::path& dir) {
  std::ostringstream remark;
  const std::vector<std::string> quick_spacing =
      ctx.quick ? std::vector<std::string>{"numerics.dx=0.05"} : std::vector<std::string>{};
  struct Configuration {
    std::string name;
    int threads;
    bool busy;
  };
  // The one-thread run with the defaults is the dam break of section 1; it
  // is run again here, beside the others, so that every ratio below is of
  // runs made one after the other in this target.
  const Configuration configurations[] = {
      {"threads1", 1, false}, {"threads2", 2, false}, {"threads1_busy", 1, true}, {"threads2_busy", 2, true}};
  const unsigned cores = std::thread::hardware_concurrency();
  double wall[4] = {NAN, NAN, NAN, NAN};
  double load[4] = {NAN, NAN, NAN, NAN};
  std::vector<std::vector<double>> rows;
  std::ostringstream choices;  // what the measured choice of threads did at 2 threads
  int k = 0;
  for (const Configuration& c : configurations) {
    const Threads threads(c.threads);
    std::optional<BusyCore> busy;
    if (c.busy) busy.emplace();
    load[k] = load_average_1min();
    const Run& r = ctx.run("performance_ko_" + c.name, "ko_dam_break.json", quick_spacing);
    const bool completed = r.outcome.status == RunOutcome::Status::Completed;
    wall[k] = completed ? r.run_json["wall_time_s"].get<double>() : NAN;
    if (!completed) remark << "The dam break (" << c.name << ") did not complete: " << r.outcome.message << ". ";
    if (c.threads > 1 && r.run_json.contains("thread_choice")) {  // isph/sph/thread_choice.hpp
      const nlohmann::json& tc = r.run_json["thread_choice"];
      choices << (choices.tellp() > 0 ? "; " : "") << (c.busy ? "busy" : "idle") << ": "
              << tc.value("steps_on_all_threads", 0L) << " of " << tc.value("steps_choosing", 0L)
              << " steps on both threads, " << tc.value("ppe_solves_on_team", 0L) << " of "
              << tc.value("ppe_solves_choosing", 0L) << " PPE solves on the team";
    }
    rows.push_back({static_cast<double>(c.threads), c.busy ? 1.0 : 0.0, wall[k], load[k]});
    ++k;
  }
  ctx.book->record("performance", "ko_threads_speedup", wall[0] / wall[1]);
  ctx.book->record("performance", "ko_busy_core_one_thread", wall[2] / wall[0]);
  ctx.book->record("performance", "ko_busy_core_two_threads", wall[3] / wall[0]);
  write_csv(dir / "threads.csv",
            "ko_dam_break.json" + std::string(ctx.quick ? " (quick: dx = 0.05 m)" : "") +
                ", defaults: OpenMP threads, whether another thread kept a core busy (1) or not (0), wall time "
                "[s], 1-minute load average before the run; " + ctx.machine + ", " + std::to_string(cores) +
                " hardware threads",
            {"threads", "other_core_busy", "wall_time_s", "load_average_1min"}, rows);
  remark << "Threads (the dam break with the defaults" << (ctx.quick ? ", quick: dx = 0.05 m" : "") << ", " << cores
         << " hardware threads): 1 thread " << fixed(wall[0], 2) << " s, 2 threads " << fixed(wall[1], 2)
         << " s (speed-up " << fixed(wall[0] / wall[1], 2) << "); with another thread of this program keeping a core "
         << "busy throughout: 1 thread " << fixed(wall[2], 2) << " s, 2 threads " << fixed(wall[3], 2)
         << " s (" << fixed(wall[3] / wall[0], 2) << " x the idle one-thread time). 1-minute load average before "
         << "each run: " << fixed(load[0], 2) << ", " << fixed(load[1], 2) << ", " << fixed(load[2], 2) << ", "
         << fixed(load[3], 2) << " (a load above the threads in use means someone else's process shared the cores "
         << "too, and the two-thread times are then upper bounds). At 2 threads each step, and each PPE solve of "
         << "1024 unknowns or more, ran on both threads or on one, as the last ones measured cheaper "
         << "(src/isph/sph/thread_choice.hpp; the same bits either way): " << choices.str() << ".";
  ctx.book->remark("performance", remark.str());
}

void performance(Context& ctx) {
  const fs::path dir = ctx.target_dir("performance");
  const double load_start = load_average_1min();
  {
    const Threads one_thread(1);
    dam_break(ctx);
    scaling_sweep(ctx, dir);
    tolerance_study(ctx, dir);
  }
  threads_study(ctx, dir);
  const double load_end = load_average_1min();
  std::ostringstream remark;
  remark << "Sections 1-3 on 1 OpenMP thread (set by the target), section 4 at 1 and 2; " << ctx.machine
         << "; 1-minute load average "
         << fixed(load_start, 2) << " at the start of the target and " << fixed(load_end, 2)
         << " at its end (a load above 1 on 2 cores means another process shared the cores: the times are then "
            "upper bounds).";
  ctx.book->remark("performance", remark.str());
}

}  // namespace

std::vector<Target> performance_targets() { return {{"performance", performance}}; }

}  // namespace isph::reproduce
