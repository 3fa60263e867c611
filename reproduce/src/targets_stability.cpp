/**
# Stability: where the methods fail, and how

Not an artefact of the paper, but a test of three of its claims (that
projection 1 is unstable where particles become anisotropic and projection
2 is not, that the paper's dt = 1 ms at dx = 3.5 mm is a sensible step, and,
once the WCSPH baseline exists, that weakly compressible SPH fails at gates)
and of a fact it does not state (that a tank at rest overturns, E-13).

Each cell of a map is one run of a sweep (src/scene/sweep.hpp; the sweep
files are in reproduce/sweeps/) with every measured failure detector of
src/isph/diagnostics/failure_detectors.hpp set to stop the run
(`detectors.action = stop`): the value of a cell is the time to the first
failure in units of sqrt(H / g) = 0.1237 s (H = 0.15 m), capped by the
run's end, and its name is the detector that stopped it.

1. *The tank at rest* (stability_tank.json): the paper's configuration and
   the one that holds the tank (E-13), both projections; H/dx = 21, 30, 43;
   C = U dt / h = 0.1 ... 1.6 with U = sqrt(2 g H); the fluid jittered by
   0.001 dx; to 10 units. OUT/stability/tank_map.csv.
2. *The jitter* at the paper's point (stability_tank_jitter.json): 0 to
   0.03 dx. OUT/stability/tank_jitter.csv. And *one knob at a time* there
   (stability_tank_knobs.json): h/dx = 1.0 and 1.5, beta = 0.95, Eq. (28),
   shifting after Lind and after Xu. OUT/stability/tank_knobs.csv.
3. *The gate* (stability_gate.json): both projections as the paper has
   them, dx = 3.5, 2.5, 1.75 mm, C = 0.2, 0.4, 0.8, to the paper's 0.14 s.
   OUT/stability/gate_map.csv.
4. *The weakly compressible baseline on the gate*
   (stability_gate_wcsph.json): dx = 3.5 and 2.5 mm, the acoustic number
   C_a = 0.125, 0.25, 0.5. OUT/stability/gate_wcsph.csv.
5. *The weakly compressible tank at rest* (stability_tank_wcsph.json,
   H/dx = 21 here, C_a = 0.5-1) and the ISPH's E-13 rows there (the full
   map's points at C = 0.3-0.8, seed 1), both to 20 units: the largest
   stable step of each, the claim of Violeau & Leroy (2015) that ISPH's
   best step is only about five times WCSPH's. OUT/stability/tank_wcsph.csv,
   tank_isph_21.csv.
6. *The weakly compressible gate beside the ISPH's* at the paper's dx =
   3.5 mm (the points of reproduce/sweeps/accuracy_gate.json, one at a time
   on one thread, shared with the target speed_accuracy): the jet speed
   (Fig. 6's measure), the surface RMS against the physical VOF (the
   speed-accuracy measure), the pressure noise (flow_diagnostics.hpp, the
   measure of paper/chapters/wcsph.md), the steps and the wall time.
   OUT/stability/gate_wcsph_vs_isph.csv.
The full tank map (ten Courant numbers, H/dx = 60, three seeds a cell, 20
units) and the WCSPH tank at H/dx = 43 are on demand: `isph sweep
reproduce/sweeps/stability_tank_full.json`, `isph sweep
reproduce/sweeps/stability_tank_wcsph.json`. Quick mode (--quick): the
same sweeps cut at 1 unit (tank) and 0.03 s (gate), on one job; 6 at the
quick spacing (7 mm) through the runs of the reproduction.

Every point runs on one OpenMP thread, two points at a time on two cores
(quick: one); the wall times in the CSV files are for that setting.
*/
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "io/output.hpp"
#include "isph/diagnostics/failure_detectors.hpp"
#include "isph/diagnostics/flow_diagnostics.hpp"
#include "isph/sph/kernel.hpp"
#include "reproduce.hpp"
#include "scene/sweep.hpp"

namespace isph::reproduce {
namespace {

constexpr double kUnit = 0.12367;  // sqrt(H / g) [s] for H = 0.15 m

// Short names for the cells of the figures.
std::string short_name(const std::string& failure) {
  static const std::map<std::string, std::string> names = {
      {"blow_up", "NaN"},        {"wall_penetration", "wall"}, {"left_domain", "out"},
      {"mass_not_kept", "mass"}, {"solver_failure", "PPE"},    {"step_limit", "steps"},
      {"overspeed", "speed"},    {"clustering", "clust"},      {"density_drift", "drift"},
      {"hydrostatic_error", "p"}, {"interior_surface", "surf"}};
  const auto it = names.find(failure);
  return it == names.end() ? failure : it->second;
}

struct Cell {
  std::vector<std::size_t> at;  // position on each axis
  std::vector<std::string> labels;
  std::vector<double> values;
  bool failed = false, ran = false;
  std::string failure;
  double units = 0, wall = 0, end_units = 0;
  double time_s = 0;  // simulated time reached [s]
  std::size_t particles = 0, steps = 0;
};

std::vector<Cell> cells_of(const nlohmann::json& sweep, double end_time) {
  std::vector<Cell> cells;
  const auto& axes = sweep["axes"];
  for (const auto& p : sweep["points"]) {
    Cell c;
    for (const auto& a : axes) {
      const std::string name = a["name"];
      c.labels.push_back(p["labels"][name]);
      c.values.push_back(p["values"][name]);
      const auto& labels = a["labels"];
      c.at.push_back(static_cast<std::size_t>(
          std::find(labels.begin(), labels.end(), p["labels"][name]) - labels.begin()));
    }
    const std::string status = p["status"];
    c.ran = status == "completed" || status == "failed";
    c.failed = status == "failed";
    c.failure = p["failure"].is_string() ? p["failure"].get<std::string>() : "";
    c.time_s = p["simulated_time_s"].get<double>();
    c.units = c.time_s / kUnit;
    c.end_units = end_time / kUnit;
    c.wall = p["wall_time_s"];
    c.particles = p["particles"];
    c.steps = p["steps"];
    cells.push_back(std::move(c));
  }
  return cells;
}

// A map's CSV: one row a cell, the axes' positions and labels, the value.
void write_map(const fs::path& file, const std::string& comment, const nlohmann::json& sweep,
               const std::vector<Cell>& cells) {
  std::ostringstream o;
  o << "# " << comment << '\n';
  const auto& axes = sweep["axes"];
  for (std::size_t a = 0; a < axes.size(); ++a) o << "i" << a << ',';
  for (const auto& a : axes) o << '"' << a["name"].get<std::string>() << "\",";
  o << "units,failed,failure,label,wall_s,particles,steps\n";
  for (const Cell& c : cells) {
    for (const std::size_t i : c.at) o << i << ',';
    for (const double v : c.values) o << v << ',';
    o << (c.ran ? fixed(c.units, 3) : "nan") << ',' << (c.failed ? 1 : 0) << ',' << (c.failure.empty() ? "-" : c.failure)
      << ',' << (c.failed ? short_name(c.failure) + " " + fixed(c.units, 1) : c.ran ? "held" : "not run") << ','
      << fixed(c.wall, 2) << ',' << c.particles << ',' << c.steps << '\n';
  }
  write_atomically(file, o.str());
}

// gnuplot tics of one axis: set xtics ("0.1" 0, "0.2" 1, ...).
std::string tics(const char* which, const nlohmann::json& axis) {
  std::ostringstream o;
  o << "set " << which << " (";
  for (std::size_t k = 0; k < axis["labels"].size(); ++k) {
    o << (k ? ", " : "") << '"' << axis["labels"][k].get<std::string>() << "\" " << k;
  }
  o << ")\n";
  return o.str();
}

// gnuplot: n_methods and the array method_names of an axis's labels.
std::string method_array(const nlohmann::json& axis) {
  std::ostringstream o;
  const auto& labels = axis["labels"];
  o << "n_methods = " << labels.size() << "\narray method_names[" << labels.size() << "] = [";
  for (std::size_t k = 0; k < labels.size(); ++k) o << (k ? ", " : "") << '"' << labels[k].get<std::string>() << '"';
  o << "]\n";
  return o.str();
}

const Cell* find(const std::vector<Cell>& cells, const std::vector<std::string>& labels) {
  for (const Cell& c : cells) {
    if (c.labels == labels) return &c;
  }
  return nullptr;
}

// The largest step of a map's row that held: over the cells of the rows
// `rows` (labels[0], or every cell when `rows` is empty) at the resolution
// label `resolution` (labels[at_resolution]), the largest value of the step
// axis (values[at_step]) at which every row held, and the next value of the
// axis above it (at which one failed). dt is each cell's mean step, time
// reached / steps (the ISPH's is fixed; the WCSPH's follows c0 + max|v|).
struct LargestStable {
  double value = NAN, dt = NAN;            // largest held
  double next_value = NAN, next_dt = NAN;  // the next one, failed (NaN: none above)
};
LargestStable largest_stable(const std::vector<Cell>& cells, const std::vector<std::string>& rows,
                             std::size_t at_resolution, const std::string& resolution, std::size_t at_step) {
  std::map<double, std::pair<bool, double>> by_value;  // value -> (every row held, mean dt)
  for (const Cell& c : cells) {
    if (c.labels[at_resolution] != resolution || !c.ran) continue;
    if (!rows.empty() && std::find(rows.begin(), rows.end(), c.labels[0]) == rows.end()) continue;
    const double dt = c.steps > 0 ? c.time_s / static_cast<double>(c.steps) : NAN;
    const auto it = by_value.try_emplace(c.values[at_step], true, dt).first;
    it->second.first = it->second.first && !c.failed;
    if (c.failed) it->second.second = std::min(it->second.second, dt);
  }
  LargestStable out;
  for (auto it = by_value.rbegin(); it != by_value.rend(); ++it) {
    if (!it->second.first) continue;
    out.value = it->first;
    out.dt = it->second.second;
    if (it != by_value.rbegin()) {
      const auto above = std::prev(it);
      out.next_value = above->first;
      out.next_dt = above->second.second;
    }
    break;
  }
  return out;
}

// What the gate comparison reads of one run (its run.json and outputs).
struct GateRun {
  std::string label;
  fs::path dir;
  nlohmann::json run_json;
  bool completed = false;
  double wall = NAN, steps = 0, particles = 0, end = 0, load = NAN;
  std::vector<double> rms, jet, noise;  // at each compared time
  double mean_rms = NAN;
};

// 5. The weakly compressible tank at rest: its largest stable step beside
// the ISPH's at the same H/dx, both over 20 units of sqrt(H/g), the full
// map's duration (the reduced map's 10 units hold the ISPH at C = 0.8, which
// fails at 14-19 units: a stability compared over 10 units would flatter it).
void tank_wcsph(Context& ctx, const SweepOptions& options, const std::string& setting) {
  const fs::path dir = ctx.target_dir("stability");
  const fs::path sweeps = ctx.scenes.parent_path() / "sweeps";
  const double end = ctx.quick ? kUnit : 20 * kUnit;
  const std::vector<std::string> extra = {"numerics.end_time=" + fixed(end, 5)};
  // The ISPH: the full map's points of the E-13 rows at H/dx = 21, seed 1,
  // around its limit (C = 0.3-0.8); the full map has the rest on demand.
  SweepSpec ispec = load_sweep(sweeps / "stability_tank_full.json", extra);
  std::vector<SweepPoint> ikept;
  for (const SweepPoint& p : ispec.points) {
    const double c = ispec.axes[2].points[p.position[2]].value;
    if (p.position[0] >= 2 && p.position[1] == 0 && p.position[3] == 0 && c >= 0.3 - 1e-9 && c <= 0.8 + 1e-9) {
      ikept.push_back(p);
    }
  }
  ispec.points = ikept;
  // The WCSPH: H/dx = 21, C_a >= 0.5 (43, and C_a = 0.35, on demand: the
  // sweep file runs all of it).
  SweepSpec wspec = load_sweep(sweeps / "stability_tank_wcsph.json", extra);
  std::vector<SweepPoint> wkept;
  for (const SweepPoint& p : wspec.points) {
    if (p.position[0] == 0 && wspec.axes[1].points[p.position[1]].value >= 0.5 - 1e-9) wkept.push_back(p);
  }
  wspec.points = wkept;
  std::printf("  sweeps stability_tank_full.json, stability_tank_wcsph.json: %zu + %zu points (H/dx = 21)\n",
              ispec.points.size(), wspec.points.size());
  std::fflush(stdout);
  const nlohmann::json isw = run_sweep(ispec, ctx.out / "sweeps" / ispec.name, options);
  const nlohmann::json wsw = run_sweep(wspec, ctx.out / "sweeps" / wspec.name, options);
  const std::vector<Cell> icells = cells_of(isw, end), wcells = cells_of(wsw, end);
  const std::string span = " to " + fixed(end / kUnit, 0) + " units";
  write_map(dir / "tank_isph_21.csv", "tank at rest, E-13, H/dx = 21, seed 1" + span + "; " + setting + "; " +
                                          sweep_load_range(isw), isw, icells);
  write_map(dir / "tank_wcsph.csv", "tank at rest, weakly compressible, H/dx = 21" + span +
                                        ": time to the first failure [sqrt(H/g)] against C_a; " + setting + "; " +
                                        sweep_load_range(wsw), wsw, wcells);

  // Both E-13 rows must hold (their step is the same).
  const LargestStable isph = largest_stable(icells, {}, 1, "21", 2);
  const LargestStable wcsph = largest_stable(wcells, {}, 0, "21", 1);
  const double ratio = isph.dt / wcsph.dt;
  ctx.book->record("stability", "tank_isph_over_wcsph_step_21", ratio);
  ctx.book->record("stability", "tank_wcsph_largest_acoustic_courant_21", wcsph.value);
  std::ostringstream o;
  o << "Tank at rest, the largest stable step at H/dx = 21 over " << fixed(end / kUnit, 0)
    << " units (" << setting << "; " << sweep_load_range(wsw) << "). ISPH, E-13 (stability_tank_full.json, seed 1):";
  for (const Cell& c : icells) {
    o << " " << c.labels[0] << " C " << c.labels[2] << " " << (c.failed ? short_name(c.failure) + " " + fixed(c.units, 2) : "held")
      << ",";
  }
  o.seekp(-1, std::ios::cur);
  o << ". WCSPH, c0 = 10 sqrt(2 g H) (stability_tank_wcsph.json):";
  for (const Cell& c : wcells) {
    o << " C_a " << c.labels[1] << " " << (c.failed ? short_name(c.failure) + " " + fixed(c.units, 2) : "held") << " ("
      << c.steps << " steps),";
  }
  o.seekp(-1, std::ios::cur);
  o << ". Largest held: ISPH C = " << fixed(isph.value, 2) << ", dt = " << fixed(1e3 * isph.dt, 3) << " ms; WCSPH C_a = "
    << fixed(wcsph.value, 2) << ", dt = " << fixed(1e3 * wcsph.dt, 4) << " ms (mean). Ratio ISPH / WCSPH "
    << fixed(ratio, 2);
  // The grids bracket each limit: it lies between the largest value held
  // and the next one, which failed.
  const double lo = isph.dt / wcsph.next_dt, hi = isph.next_dt / wcsph.dt;
  o << "; the grids bracket it in (" << (std::isfinite(lo) ? fixed(lo, 1) : std::string("-")) << ", "
    << (std::isfinite(hi) ? fixed(hi, 1) : std::string("-"))
    << ") (the largest held ISPH step over the first failed WCSPH one, and the other way round; - where a grid held "
       "to its end). Violeau & Leroy (2015) state about 5. As Courant numbers: ISPH's "
    << fixed(isph.value, 2) << " on the free-fall speed U = sqrt(2 g H), WCSPH's " << fixed(wcsph.value, 2)
    << " on c0 + max|v|.";
  ctx.book->remark("stability", o.str());
}

// 6. The weakly compressible gate beside the ISPH's at the paper's dx: the
// jet, the surface against the physical flow, the pressure noise, the cost.
void gate_wcsph_beside_isph(Context& ctx) {
  const fs::path dir = ctx.target_dir("stability");
  const std::vector<std::string> labels = {"projection 1, paper", "WCSPH"};
  const std::vector<double> times = {0.04, 0.10, 0.14};
  std::vector<GateRun> runs;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);  // a cost: each run alone on one thread
  if (!ctx.quick) {
    // The points of the speed-accuracy chart at 3.5 mm, into its own sweep
    // folder: whichever target runs first runs them, the other reads them.
    SweepSpec spec = load_sweep(ctx.scenes.parent_path() / "sweeps" / "accuracy_gate.json", {"numerics.end_time=0.14"});
    std::vector<SweepPoint> kept;
    for (const SweepPoint& p : spec.points) {
      const std::string& m = spec.axes[0].points[p.position[0]].label;
      if (p.position[1] == 0 && std::find(labels.begin(), labels.end(), m) != labels.end()) kept.push_back(p);
    }
    spec.points = kept;
    SweepOptions one;
    one.jobs = 1;
    one.progress = true;
    one.summary = "sweep_stability_points";  // not the whole chart's sweep.json
    std::printf("  sweep accuracy_gate.json: %zu points at 3.5 mm, one at a time on one thread\n", spec.points.size());
    std::fflush(stdout);
    const nlohmann::json sw = run_sweep(spec, ctx.out / "sweeps" / spec.name, one);
    for (const auto& e : sw["points"]) {
      GateRun r;
      r.label = e["labels"]["method"];
      r.dir = ctx.out / "sweeps" / spec.name / e["dir"].get<std::string>();
      runs.push_back(r);
    }
  } else {
    // Quick: the same two configurations at the quick spacing (7 mm).
    const std::vector<std::string> common = {"numerics.courant=0.41", "numerics.end_time=0.14",
                                             "numerics.output_times=[0,0.04,0.10,0.14]"};
    for (const std::string& m : labels) {
      std::vector<std::string> o = common;
      if (m == "WCSPH") o.push_back("method.scheme=weakly_compressible");
      GateRun r;
      r.label = m;
      r.dir = ctx.run(m == "WCSPH" ? "stability_gate_wcsph" : "stability_gate_p1", "gate.json", o).dir;
      runs.push_back(r);
    }
  }
  omp_set_num_threads(threads);

  const std::string ref = finest_physical_reference(ctx.vof, "gate");
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    GateRun& r = runs[k];
    std::ifstream in(r.dir / "run.json");
    r.run_json = nlohmann::json::parse(in);
    r.completed = r.run_json["status"] == "completed";
    r.wall = r.run_json["wall_time_s"];
    r.steps = r.run_json["steps"];
    r.particles = r.run_json["particles"]["initial"];
    r.end = r.run_json["simulated_time_s"];
    if (r.run_json["load_average_1min_at_start"].is_number()) r.load = r.run_json["load_average_1min_at_start"];
    const nlohmann::json& sc = r.run_json["scene"];
    const double dx = sc["numerics"]["dx"], L = sc["geometry"]["tank_length"], H = sc["geometry"]["depth"];
    const double a = sc["gate"]["opening"], rho0 = sc["physics"]["rho0"], g = std::abs(sc["physics"]["gravity"].get<double>());
    const CubicSplineKernel2D kernel(sc["numerics"]["h_over_dx"].get<double>() * dx);
    const double x_down = gate_downstream_face(L, sc["gate"]["thickness"], dx);
    double sum = 0;
    for (std::size_t i = 0; i < times.size(); ++i) {
      char b[48];
      std::snprintf(b, sizeof b, "surface_%04zu.csv", i + 1);
      const fs::path surface = r.dir / b;
      std::snprintf(b, sizeof b, "particles_%04zu.csv", i + 1);
      const fs::path particles = r.dir / b;
      const bool there = r.completed && fs::exists(surface) && fs::exists(particles);
      const SurfaceProfile s = there ? read_surface_csv(surface.string()) : SurfaceProfile{};
      r.rms.push_back(there ? profile_rms_difference(s, read_surface_csv(vof_reference_surface(ctx.vof, ref, times[i]).string()))
                            : NAN);
      sum += r.rms.back();
      r.jet.push_back(there ? jet_reading(fluid_of(particles), upstream_level(s, L), x_down, a).ratio : NAN);
      r.noise.push_back(there ? pressure_noise(particles_of(particles), kernel, rho0 * g * H) : NAN);
    }
    r.mean_rms = sum / static_cast<double>(times.size());
    std::vector<double> row = {static_cast<double>(k), dx, r.particles, r.steps, r.end / r.steps, r.wall};
    for (const double v : r.rms) row.push_back(v);
    row.push_back(r.mean_rms);
    for (const double v : r.jet) row.push_back(v);
    for (const double v : r.noise) row.push_back(v);
    rows.push_back(row);
  }
  std::ostringstream cmt;
  cmt << "gate, " << labels[0] << " (0) and " << labels[1] << " (1) at dx = " << (ctx.quick ? "7 mm (quick)" : "3.5 mm")
      << ": surface RMS against " << ref << ", jet speed / Bernoulli, pressure noise / (rho0 g H) at 0.04, 0.10, 0.14 s; "
      << "1 OpenMP thread, one run at a time; " << ctx.machine;
  std::vector<std::string> names = {"method", "dx", "particles", "steps", "mean_dt", "wall_s"};
  for (const char* q : {"rms", "jet", "noise"}) {
    for (const double t : times) names.push_back(std::string(q) + "_" + fixed(t, 2));
    if (std::string(q) == "rms") names.push_back("rms_mean");
  }
  write_csv(dir / "gate_wcsph_vs_isph.csv", cmt.str(), names, rows);

  const GateRun& I = runs[0];
  const GateRun& W = runs[1];
  ctx.book->record("stability", "gate_wcsph_jet_ratio_0.10", W.jet[1]);
  ctx.book->record("stability", "gate_wcsph_jet_ratio_0.14", W.jet[2]);
  ctx.book->record("stability", "gate_p1_jet_ratio_0.14", I.jet[2]);
  ctx.book->record("stability", "gate_wcsph_rms_mm", 1000 * W.mean_rms);
  ctx.book->record("stability", "gate_p1_rms_mm", 1000 * I.mean_rms);
  ctx.book->record("stability", "gate_wcsph_over_p1_rms", W.mean_rms / I.mean_rms);
  ctx.book->record("stability", "gate_wcsph_noise_0.14", W.noise[2]);
  ctx.book->record("stability", "gate_p1_noise_0.14", I.noise[2]);
  ctx.book->record("stability", "gate_wcsph_over_p1_noise_0.14", W.noise[2] / I.noise[2]);
  ctx.book->record("stability", "gate_p1_over_wcsph_step", (I.end / I.steps) / (W.end / W.steps));
  ctx.book->record("stability", "gate_wcsph_over_p1_wall", W.wall / I.wall);
  std::ostringstream o;
  o << "The weakly compressible gate beside the ISPH's at dx = " << (ctx.quick ? "7 mm (quick)" : "3.5 mm")
    << (ctx.quick ? " (the quick runs" : " (the speed-accuracy chart's points")
    << "; each run alone on 1 OpenMP thread, " << ctx.machine << "):";
  for (const GateRun* r : {&I, &W}) {
    o << " " << r->label << ": " << r->run_json["status"].get<std::string>() << ", " << r->steps << " steps (mean dt "
      << fixed(1e3 * r->end / r->steps, 4) << " ms), " << fixed(r->wall, 2) << " s wall (load "
      << (std::isfinite(r->load) ? fixed(r->load, 2) : std::string("-")) << " at its start), " << r->particles
      << " particles; surface RMS against " << ref << " at 0.04 / 0.10 / 0.14 s " << fixed(1000 * r->rms[0], 2) << " / "
      << fixed(1000 * r->rms[1], 2) << " / " << fixed(1000 * r->rms[2], 2) << " mm; jet speed / Bernoulli "
      << fixed(r->jet[0], 3) << " / " << fixed(r->jet[1], 3) << " / " << fixed(r->jet[2], 3)
      << "; pressure noise / (rho0 g H) " << fixed(r->noise[0], 4) << " / " << fixed(r->noise[1], 4) << " / "
      << fixed(r->noise[2], 4) << ".";
  }
  ctx.book->remark("stability", o.str());
}

void stability(Context& ctx) {
  const fs::path dir = ctx.target_dir("stability");
  const fs::path sweeps = ctx.scenes.parent_path() / "sweeps";
  SweepOptions options;
  options.jobs = ctx.quick ? 1 : std::max(1U, std::min(2U, std::thread::hardware_concurrency()));
  options.progress = true;
  const double tank_end = ctx.quick ? kUnit : 10 * kUnit, gate_end = ctx.quick ? 0.03 : 0.14;
  auto sweep = [&](const char* file, double end) {
    const SweepSpec spec = load_sweep(sweeps / file, {"numerics.end_time=" + fixed(end, 5)});
    std::printf("  sweep %s: %zu points\n", file, spec.points.size());
    std::fflush(stdout);
    return run_sweep(spec, ctx.out / "sweeps" / spec.name, options);
  };
  std::ostringstream setting;
  setting << "each point on 1 OpenMP thread, " << options.jobs << " points at a time; " << ctx.machine;

  // 1. The tank map.
  const nlohmann::json tank = sweep("stability_tank.json", tank_end);
  const std::vector<Cell> tcells = cells_of(tank, tank_end);
  const std::string base = setting.str();
  auto with_load = [&](const nlohmann::json& s) { return base + "; " + sweep_load_range(s); };
  setting << "; " << sweep_load_range(tank);
  write_map(dir / "tank_map.csv", setting.str(), tank, tcells);
  {
    std::ofstream g(dir / "tank_axes.gp");
    g << tics("xtics", tank["axes"][2]) << tics("ytics", tank["axes"][1]);
    g << method_array(tank["axes"][0]) << "cap = " << tank_end / kUnit << "\n";
  }
  const std::vector<std::string> methods = tank["axes"][0]["labels"];
  const std::vector<std::string> ids = {"p1_paper", "p2_paper", "p1_e13", "p2_e13"};
  std::ostringstream remark;
  remark << "Tank at rest (stability_tank.json; " << setting.str() << "), time to the first failure in units of "
         << "sqrt(H/g) = " << kUnit << " s, capped at " << fixed(tank_end / kUnit, 1) << ". ";
  double largest_e13 = HUGE_VAL;  // the largest C that holds at H/dx = 43 in both E-13 rows
  for (std::size_t m = 0; m < methods.size() && m < ids.size(); ++m) {
    const Cell* paper_point = find(tcells, {methods[m], "43", "0.4"});
    const double v = paper_point != nullptr && paper_point->ran ? paper_point->units : NAN;
    ctx.book->record("stability", "tank_" + ids[m] + "_units", v);
    std::size_t held = 0, total = 0;
    double largest = 0;
    std::map<std::string, int> names;
    for (const Cell& c : tcells) {
      if (c.labels[0] != methods[m]) continue;
      ++total;
      if (c.ran && !c.failed) ++held;
      if (c.failed) ++names[c.failure];
      if (c.labels[1] == "43" && c.ran && !c.failed) largest = std::max(largest, c.values[2]);
    }
    ctx.book->record("stability", "tank_" + ids[m] + "_held", static_cast<double>(held));
    if (m >= 2) largest_e13 = std::min(largest_e13, largest);
    remark << methods[m] << ": " << held << " of " << total << " cells held";
    if (paper_point != nullptr) {
      remark << ", at the paper's point (H/dx = 43, C = 0.4) "
             << (paper_point->failed ? paper_point->failure + " at " + fixed(paper_point->units, 2) : std::string("held"));
    }
    remark << "; failures:";
    for (const auto& [n, k] : names) remark << ' ' << n << " x" << k;
    remark << ". ";
  }
  ctx.book->record("stability", "tank_e13_largest_stable_courant", largest_e13 == HUGE_VAL ? NAN : largest_e13);
  remark << "The largest Courant number of the map at which both E-13 rows hold at H/dx = 43: "
         << fixed(largest_e13, 2) << " (the paper's dt = 1 ms at dx = 3.5 mm is C = 0.41).";
  ctx.book->remark("stability", remark.str());

  // 2. The jitter at the paper's point.
  const nlohmann::json jit = sweep("stability_tank_jitter.json", tank_end);
  const std::vector<Cell> jcells = cells_of(jit, tank_end);
  write_map(dir / "tank_jitter.csv", "tank at rest, H/dx = 43, C = 0.4: time to the first failure against the jitter; " +
                                         with_load(jit), jit, jcells);
  std::ostringstream jr;
  jr << "Jitter at the paper's point (stability_tank_jitter.json): ";
  for (std::size_t m = 0; m < methods.size(); ++m) {
    jr << methods[m] << ":";
    for (const Cell& c : jcells) {
      if (c.labels[0] != methods[m]) continue;
      jr << ' ' << c.labels[1] << " dx " << (c.failed ? short_name(c.failure) + " " + fixed(c.units, 2) : "held");
    }
    jr << (m + 1 < methods.size() ? "; " : ".");
  }
  ctx.book->remark("stability", jr.str());

  // The side panels: one knob at a time at the paper's point.
  const nlohmann::json kn = sweep("stability_tank_knobs.json", tank_end);
  const std::vector<Cell> kcells = cells_of(kn, tank_end);
  write_map(dir / "tank_knobs.csv", "tank at rest, H/dx = 43, C = 0.4, one knob at a time; " + with_load(kn), kn, kcells);
  std::ostringstream kr;
  kr << "One knob at a time at the paper's point (stability_tank_knobs.json; C is held, so dt scales with h): ";
  for (std::size_t m = 0; m < methods.size(); ++m) {
    kr << methods[m] << ":";
    for (const Cell& c : kcells) {
      if (c.labels[0] != methods[m]) continue;
      kr << ' ' << c.labels[1] << ' ' << (c.failed ? short_name(c.failure) + " " + fixed(c.units, 2) : "held") << ',';
    }
    kr.seekp(-1, std::ios::cur);
    kr << (m + 1 < methods.size() ? "; " : ".");
  }
  ctx.book->remark("stability", kr.str());

  // 3. The gate.
  const nlohmann::json gate = sweep("stability_gate.json", gate_end);
  const std::vector<Cell> gcells = cells_of(gate, gate_end);
  write_map(dir / "gate_map.csv", with_load(gate), gate, gcells);
  {
    std::ofstream g(dir / "gate_axes.gp");
    g << tics("xtics", gate["axes"][2]) << tics("ytics", gate["axes"][1]);
    g << method_array(gate["axes"][0]) << "cap = " << gate_end / kUnit << "\n";
  }
  const std::vector<std::string> gm = gate["axes"][0]["labels"];
  std::ostringstream gr;
  gr << "Gate (stability_gate.json, to " << gate_end << " s = " << fixed(gate_end / kUnit, 2) << " units): ";
  for (std::size_t m = 0; m < gm.size() && m < 2; ++m) {
    const Cell* paper_point = find(gcells, {gm[m], "43", "0.4"});
    const double t = paper_point != nullptr && paper_point->ran ? paper_point->units * kUnit : NAN;
    ctx.book->record("stability", std::string("gate_p") + std::to_string(m + 1) + "_time_s", t);
    gr << gm[m] << ":";
    for (const Cell& c : gcells) {
      if (c.labels[0] != gm[m]) continue;
      gr << " (H/dx " << c.labels[1] << ", C " << c.labels[2] << ") "
         << (c.failed ? short_name(c.failure) + " at " + fixed(c.units * kUnit, 3) + " s" : std::string("held"));
    }
    gr << (m == 0 ? "; " : ".");
  }
  ctx.book->remark("stability", gr.str());

  // 4. The weakly compressible baseline on the gate.
  const nlohmann::json wc = sweep("stability_gate_wcsph.json", gate_end);
  const std::vector<Cell> wcells = cells_of(wc, gate_end);
  write_map(dir / "gate_wcsph.csv", "gate, weakly compressible: time to the first failure [sqrt(H/g)]; " + with_load(wc),
            wc, wcells);
  std::ostringstream wr;
  wr << "Gate, weakly compressible (stability_gate_wcsph.json, c0 = 10 sqrt(2 g H), the acoustic step C_a h / (c0 + "
        "max|v|)):";
  for (const Cell& c : wcells) {
    wr << " (H/dx " << c.labels[0] << ", C_a " << c.labels[1] << ") "
       << (c.failed ? short_name(c.failure) + " at " + fixed(c.units * kUnit, 3) + " s" : std::string("held")) << " in "
       << c.steps << " steps, " << fixed(c.wall, 1) << " s;";
    if (c.labels[0] == "43" && c.labels[1] == "0.25") {
      ctx.book->record("stability", "gate_wcsph_time_s", c.ran ? c.units * kUnit : NAN);
    }
  }
  std::map<std::string, int> kinds;
  for (const Cell& c : wcells) ++kinds[c.failed ? c.failure : std::string("held")];
  wr << " Outcomes:";
  for (const auto& [n, k] : kinds) wr << ' ' << n << " x" << k;
  const int hard = kinds["blow_up"] + kinds["overspeed"] + kinds["wall_penetration"] + kinds["left_domain"] +
                   kinds["mass_not_kept"];
  wr << (hard == 0 ? " (none blew up, overspeeded, crossed a wall or lost water)." : ".");
  ctx.book->remark("stability", wr.str());

  tank_wcsph(ctx, options, base);
  gate_wcsph_beside_isph(ctx);
}

}  // namespace

std::vector<Target> stability_targets() { return {{"stability", stability}}; }

}  // namespace isph::reproduce
