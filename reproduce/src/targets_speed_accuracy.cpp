/**
# Speed against accuracy: the gate against the physical flow

Not an artefact of the paper: what each configuration costs and how far its
free surface is from the flow the paper describes, against dx and against
the time step.

The reference is the VOF solution of the *physical* geometry
(verification/vof/reference/gate_physical_*: `vof_case --geometry
physical`, the walls and the water where the scene's dimensions put them,
independent of dx), the finest mesh committed; the VOF's own mesh
convergence is reported beside it. An ISPH run's error therefore includes
its lattice's geometric error (at dx = 3.5 mm the tank 4 mm longer, the
water 2.2 mm higher at t = 0), which must vanish as dx -> 0; the fitted order of
convergence says whether it does.

1. *Against dx* (reproduce/sweeps/accuracy_gate.json): nine ISPH
   configurations (the paper's projection 1 and 2, projection 1 with Eq.
   (28), projection 1 with the PPE solved to 1e-3, the E-13 configuration,
   three that change projection 1's free surface alone: the
   position-divergence criterion, P = 0 on air ghosts, and on ghosts
   extrapolated half a spacing out; and projection 1 with the solid faces
   half a spacing from the wall particles, walls.face = half_spacing,
   errata E-25) at dx = 3.5, 2.5, 1.75, 1.25 mm, the step at the paper's
   Courant number (C = 0.41, dt proportional to dx); and the weakly
   compressible baseline (paper/chapters/wcsph.md). In make reproduce the
   baseline runs at 3.5 and 2.5 mm only (its step is the acoustic one, 16
   times smaller), the three free-surface configurations at 3.5, 2.5 and
   1.75 mm, and the half-spacing faces from 2.5 mm (at 3.5 mm the plate is
   4 spacings, which that reading refuses); `isph sweep` runs the rest.
   OUT/speed_accuracy/points.csv (one row a point), orders.csv (the fit per
   configuration), vof_mesh.csv.
2. *Against the time step* (accuracy_gate_dt_3.5mm.json,
   accuracy_gate_dt_2.5mm.json): both projections as the paper has them at
   ten steps dt = 0.02 s / n, C = U dt / h = 0.1 ... 2 (U = sqrt(2 g H),
   h = 1.2 dx: numerics.courant's definition), steps that divide the
   output times so that every surface is compared at its time (a run
   writes its outputs at the step nearest them); dt = 1 ms, C = 0.408, is
   the paper's at 3.5 mm. Projection 1 at 3.5 and 2.5 mm and projection 2
   at 3.5 mm here (projection 2 at 2.5 mm on demand). The failure detectors
   only record, as in 1: a point fails when its run cannot go on (run.json's
   failure), and is shown as failed, its surface not compared. A point is
   *acceptable* when it reaches 0.14 s with a mean RMS within X = 10 % of
   the best of its line (method and dx); the largest acceptable C is the
   last acceptable one scanning upward from the best point, before the
   first that is not. The suite's claim, that the paper's step is near
   the cheapest stable one at 3.5 mm, is a bound on that step over 1 ms
   (manifest.json gives X and the bound, and why). Beside the error against
   the VOF: the step's own error, each surface against its line's smallest
   step (same lattice, so the geometric error cancels), and the upstream
   level against the VOF's at the last time. OUT/speed_accuracy/courant.csv
   and courant_lines.gp (the lines' names, for the figure).
3. *The orifice* of Fig. 10 (accuracy_orifice.json): projection 1 at the
   four spacings, C = 0.41, its surface at 0.14 s against the finest VOF
   of the physical orifice (orifice_physical_*), and, as a diagnostic,
   against orifice_1.25mm, the VOF of the 3.5 mm lattice's geometry that
   Fig. 10 is compared with (errata E-18). OUT/speed_accuracy/orifice.csv.
4. and 5. *The dry-bed dam break and the tank at rest*:
   targets_speed_accuracy_scenes.cpp.

Each point runs alone on one OpenMP thread, so its wall time is its cost;
the machine and load are written beside the numbers. Error: the RMS
difference of the surface profiles (the measure of Table 2,
profile_rms_difference) at 0.04, 0.10 and 0.14 s, and their mean.
Quick mode (--quick): 1 at dx = 3.5 and 2.5 mm to 0.04 s (the half-spacing
faces at 2.5 and 1.75 mm); 2 at C = 0.2,
0.41, 0.82, 1.63 to 0.04 s; 3 at 3.5 and 2.5 mm (to 0.14 s: the only time
of the orifice's reference).
*/
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "io/output.hpp"
#include "isph/diagnostics/flow_diagnostics.hpp"
#include "reproduce.hpp"
#include "scene/plan.hpp"
#include "scene/sweep.hpp"
#include "speed_accuracy_points.hpp"

namespace isph::reproduce {
namespace {

// A point is acceptable within 10 % of the best RMS of its line (manifest.json, courant_*: set before the sweep ran).
constexpr double kAcceptable = 0.10;
// The configuration with the solid faces half a spacing from the wall particles (errata E-25).
constexpr const char kFacesLabel[] = "projection 1, half-spacing faces";
constexpr double kPaperCourant = 0.41;  // dt = 1 ms at dx = 3.5 mm (accuracy_gate.json; 1.004 ms)
// The step sweep's point of the paper's Courant number: dt = 1 ms exactly at
// 3.5 mm, C = 0.408 (accuracy_gate_dt_*.json: its steps divide the outputs).
bool at_paper_courant(double c) { return std::abs(c / kPaperCourant - 1) < 0.01; }

// The discharge under the gate, its mean over the last `window` of the run
// (t1 - window < t <= t1): the window of the tolerance study (0.04 s,
// targets_performance.cpp; 0.02 s in the quick run, which ends at 0.04 s,
// when the flow under the lip has only just formed). The run's from its
// steps (discharge_gate through the plate's middle, each step weighted by
// its dt); the VOF's from its discharge.csv (through the physical plate's
// middle), the trapezoid of its samples in the window.
double run_discharge(const fs::path& run_dir, double t1, double window) {
  // Read by hand: the weakly compressible scheme's steps.csv ends in a
  // column of names (dt_limit), which read_csv does not take.
  std::ifstream in(run_dir / "steps.csv");
  if (!in) return NAN;
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::istringstream h(line);
    for (std::string f; std::getline(h, f, ',');) names.push_back(f);
  }
  const auto column = [&](const char* name) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  const std::size_t it = column("t"), idt = column("dt"), iq = column("discharge_gate");
  if (it == names.size() || idt == names.size() || iq == names.size()) return NAN;
  double sum = 0, span = 0;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::vector<std::string> f;
    for (std::string v; std::getline(row, v, ',');) f.push_back(v);
    if (f.size() <= std::max({it, idt, iq})) continue;
    const double t = std::stod(f[it]), dt = std::stod(f[idt]), q = std::stod(f[iq]);
    if (t <= t1 - window + 1e-9 || t > t1 + 1e-6) continue;
    sum += dt * q;
    span += dt;
  }
  return span > 0 ? sum / span : NAN;
}
double vof_discharge(const fs::path& discharge_csv, double t1, double window) {
  if (!fs::exists(discharge_csv)) return NAN;
  const Table v = read_csv(discharge_csv);
  double sum = 0, span = 0;
  for (std::size_t i = 0; i + 1 < v.rows(); ++i) {
    const double a = v["t"][i], b = v["t"][i + 1];
    if (a < t1 - window - 1e-9 || b > t1 + 1e-9) continue;
    sum += 0.5 * (v["q"][i] + v["q"][i + 1]) * (b - a);
    span += b - a;
  }
  return span > 0 ? sum / span : NAN;
}

// One line of the step sweep (a method at one dx), C ascending: its best
// point, the largest acceptable C (from the best point upward, the last
// acceptable one before the first that is not) and the largest C below
// the first failure (from the smallest upward).
struct StepLine {
  std::string method, dx_label;
  std::vector<Point*> points;  // C ascending
  const Point* best = nullptr;
  const Point* largest_ok = nullptr;
  const Point* largest_completed = nullptr;
  const Point* first_failed = nullptr;
  const Point* at_paper = nullptr;
};
StepLine step_line(std::vector<Point*> pts) {
  StepLine l;
  std::sort(pts.begin(), pts.end(), [](const Point* a, const Point* b) { return a->courant < b->courant; });
  l.points = pts;
  if (pts.empty()) return l;
  l.method = pts.front()->method;
  l.dx_label = pts.front()->dx_label;
  std::size_t b = pts.size();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (pts[k]->completed && std::isfinite(pts[k]->mean_rms) &&
        (b == pts.size() || pts[k]->mean_rms < pts[b]->mean_rms))
      b = k;
    if (at_paper_courant(pts[k]->courant)) l.at_paper = pts[k];
  }
  for (const Point* p : pts) {
    if (!p->completed) {
      l.first_failed = p;
      break;
    }
    l.largest_completed = p;
  }
  if (b == pts.size()) return l;
  l.best = pts[b];
  for (std::size_t k = b; k < pts.size(); ++k) {
    const Point* p = pts[k];
    if (!p->completed || !(p->mean_rms <= (1 + kAcceptable) * l.best->mean_rms)) break;
    l.largest_ok = p;
  }
  return l;
}

// 2. The time step: both projections against C (accuracy_gate_dt_*.json,
// one file a spacing: their steps divide the output times).
std::vector<Point> step_chart(Context& ctx, const fs::path& dir, const std::string& ref_name,
                              const std::vector<double>& times, std::vector<SweepPoint>& swept) {
  const fs::path sweeps = ctx.scenes.parent_path() / "sweeps";
  std::vector<std::string> extra = {"numerics.end_time=" + fixed(times.back(), 2)};
  if (ctx.quick) extra.push_back("numerics.output_times=[0,0.04]");
  std::vector<Point> points;
  std::vector<std::string> loads;
  for (const char* file : {"accuracy_gate_dt_3.5mm.json", "accuracy_gate_dt_2.5mm.json"}) {
    SweepSpec spec = load_sweep(sweeps / file, extra);
    const bool finer = std::string(file) == "accuracy_gate_dt_2.5mm.json";
    {
      // Here: both projections at 3.5 mm, projection 1 at 2.5 mm (the rest
      // on demand); quick: the same lines at C = 0.2, 0.41, 0.82, 1.63.
      std::vector<SweepPoint> kept;
      for (const SweepPoint& p : spec.points) {
        const std::size_t c = p.position[1];
        const bool on_grid = !ctx.quick || c == 1 || c == 3 || c == 5 || c == 8;
        if ((!finer || p.position[0] == 0) && on_grid) kept.push_back(p);
      }
      spec.points = kept;
    }
    const nlohmann::json sweep = run_alone(spec, ctx.out);
    loads.push_back(spec.name + ": " + sweep_load_range(sweep));
    const fs::path sweep_dir = ctx.out / "sweeps" / spec.name;
    for (std::size_t k = 0; k < spec.points.size(); ++k) {
      const nlohmann::json& e = sweep["points"][k];
      Point p = measure(e, sweep_dir, times, [&](double t) { return vof_reference_surface(ctx.vof, ref_name, t); });
      // C = U dt / h, numerics.courant's definition, from the point's scene.
      const Scene sc = load_scene(spec.scene.string(), spec.points[k].overrides);
      const double u = std::sqrt(2 * std::abs(sc.number("physics.gravity")) * sc.number("geometry.depth"));
      p.courant = sc.number("numerics.dt") * u / (sc.number("numerics.h_over_dx") * p.dx);
      points.push_back(std::move(p));
      swept.push_back(spec.points[k]);
    }
  }
  std::string load_text;
  for (const std::string& l : loads) load_text += (load_text.empty() ? "" : "; ") + l;
  // The lines, in the order of the sweep (method, then dx).
  std::vector<StepLine> lines;
  std::vector<std::pair<std::string, std::string>> order;
  for (const Point& p : points) {
    if (std::find(order.begin(), order.end(), std::make_pair(p.method, p.dx_label)) == order.end()) {
      order.emplace_back(p.method, p.dx_label);
    }
  }
  for (const auto& [m, d] : order) {
    std::vector<Point*> pts;
    for (Point& p : points) {
      if (p.method == m && p.dx_label == d) pts.push_back(&p);
    }
    lines.push_back(step_line(pts));
  }

  // The step's own error: each completed point against its line's smallest
  // step (same dx, so the lattice's geometric error cancels), and the
  // upstream level against the VOF's at the last time (the geometry's
  // excess water, and how fast the tank drains).
  const Scene gate = load_scene((ctx.scenes / "gate.json").string(), {});
  const double tank_length = gate.number("geometry.tank_length");
  const double jet_from = tank_length + gate.number("gate.thickness");
  const SurfaceProfile vof_last = read_surface_csv(vof_reference_surface(ctx.vof, ref_name, times.back()).string());
  for (StepLine& line : lines) {
    const Point* smallest = line.points.empty() || !line.points.front()->completed ? nullptr : line.points.front();
    for (Point* p : line.points) {
      if (!p->completed) continue;
      const SurfaceProfile last = read_surface_csv(surface_of(*p, times.size() - 1).string());
      p->level_offset = upstream_level(last, tank_length) - upstream_level(vof_last, tank_length);
      if (smallest == nullptr) continue;
      double sum = 0, tank = 0, jet = 0;
      for (std::size_t i = 0; i < times.size(); ++i) {
        const SurfaceProfile a = read_surface_csv(surface_of(*p, i).string());
        const SurfaceProfile b = read_surface_csv(surface_of(*smallest, i).string());
        sum += profile_rms_difference(a, b);
        tank += profile_rms_difference(columns(a, 0, tank_length), columns(b, 0, tank_length));
        jet += profile_rms_difference(columns(a, jet_from, HUGE_VAL), columns(b, jet_from, HUGE_VAL));
      }
      const auto n = static_cast<double>(times.size());
      p->step_error = sum / n;
      p->step_error_tank = tank / n;
      p->step_error_jet = jet / n;
    }
  }

  // courant.csv: one row a point; failed points get plot_y on the top edge.
  double top = 0;
  for (const Point& p : points) {
    if (std::isfinite(p.mean_rms)) top = std::max(top, p.mean_rms);
  }
  std::ostringstream o;
  o << "# 1 OpenMP thread, one point at a time; " << ctx.machine << "\n# surface RMS against " << ref_name
    << "; acceptable: completed and within " << fixed(100 * kAcceptable, 0) << " % of the line's best; the load: "
    << load_text << "\n";
  o << "line,method,dx,C,completed,reached_s,steps,mean_dt,wall_s,us_per_particle_step";
  for (const double t : times) o << ",rms_" << fixed(t, 2);
  o << ",rms_mean,best,acceptable,plot_y,step_error,step_error_tank,step_error_jet,level_offset,failure\n";
  for (std::size_t l = 0; l < lines.size(); ++l) {
    const StepLine& line = lines[l];
    for (const Point* p : line.points) {
      const bool ok = line.best != nullptr && p->completed && p->mean_rms <= (1 + kAcceptable) * line.best->mean_rms;
      const std::size_t m = p->method == "projection 2, paper" ? 1 : 0;
      o << l << ',' << m << ',' << p->dx << ',' << p->courant << ',' << (p->completed ? 1 : 0) << ',' << p->reached
        << ',' << p->steps << ',' << (p->steps > 0 ? p->reached / p->steps : NAN) << ',' << p->wall << ',' << p->us;
      for (const double r : p->rms) o << ',' << r;
      o << ',' << p->mean_rms << ',' << (line.best ? line.best->mean_rms : NAN) << ',' << (ok ? 1 : 0) << ','
        << (p->completed ? p->mean_rms : 1.3 * top) << ',' << p->step_error << ',' << p->step_error_tank << ','
        << p->step_error_jet << ',' << p->level_offset << ','
        << (p->failure.empty() ? "-" : p->failure) << '\n';
    }
  }
  write_atomically(dir / "courant.csv", o.str());
  {
    // The lines' names for the figure (plots/speed_accuracy.gp).
    std::ostringstream g;
    g << "n_lines = " << lines.size() << "\narray line_names[" << std::max<std::size_t>(lines.size(), 1) << "] = [";
    for (std::size_t l = 0; l < lines.size(); ++l) {
      g << (l ? ", " : "") << '"' << lines[l].method << ", " << lines[l].dx_label << '"';
    }
    g << "]\n";
    write_atomically(dir / "courant_lines.gp", g.str());
  }

  // The comparisons and the remark.
  const auto value = [](const Point* p) { return p != nullptr ? p->courant : NAN; };
  std::ostringstream r;
  r << "The time step (accuracy_gate_dt_3.5mm.json, accuracy_gate_dt_2.5mm.json: dt = 0.02 s / n, so that the outputs "
       "fall on steps; 1 OpenMP thread, one point at a time; "
    << ctx.machine << "; " << load_text << "): mean surface RMS against " << ref_name << " over t =";
  for (const double t : times) r << ' ' << t;
  r << " s at C = U dt / h (U = sqrt(2 g H), h = 1.2 dx; the paper's dt = 1 ms at 3.5 mm is C = 0.408), the wall "
       "time in brackets, in square brackets the step's own error (the mean RMS of the surface against the line's "
       "smallest step, same dx, in mm: the whole profile / the tank, x <= "
    << tank_length << " m / the jet, x >= " << jet_from
    << " m), the detectors recording only (a point fails when its run cannot go on). Acceptable: completed, and "
       "within "
    << fixed(100 * kAcceptable, 0) << " % of the line's best. ";
  for (const StepLine& line : lines) {
    r << line.method << " at " << line.dx_label << ":";
    for (const Point* p : line.points) {
      r << " C " << fixed(p->courant, 3) << ' ' << outcome(*p) << " (" << fixed(p->wall, 2) << " s)";
      if (p->completed && p != line.points.front()) {
        r << " [" << fixed(1000 * p->step_error, 2) << " / " << fixed(1000 * p->step_error_tank, 2) << " / "
          << fixed(1000 * p->step_error_jet, 2) << "]";
      }
      r << ',';
    }
    r.seekp(-1, std::ios::cur);
    r << "; upstream level minus the VOF's at " << times.back() << " s:";
    for (const Point* p : line.points) {
      if (p->completed)
        r << " C " << fixed(p->courant, 3) << ' ' << (p->level_offset >= 0 ? "+" : "")
          << fixed(1000 * p->level_offset, 2) << " mm,";
    }
    r.seekp(-1, std::ios::cur);
    r << "; best C " << (line.best ? fixed(line.best->courant, 3) : std::string("-")) << ", largest acceptable "
      << (line.largest_ok ? fixed(line.largest_ok->courant, 3) : std::string("none")) << ", first failed "
      << (line.first_failed ? fixed(line.first_failed->courant, 3) + " (" + line.first_failed->failure + ")"
                            : std::string("none of the grid"))
      << ". ";
    const bool p1 = line.method == "projection 1, paper", p2 = line.method == "projection 2, paper";
    if (p1 && line.dx_label == "3.5 mm") {
      ctx.book->record("speed_accuracy", "courant_p1_largest_ok_3.5mm", value(line.largest_ok));
      ctx.book->record("speed_accuracy", "courant_p1_largest_ok_over_paper_3.5mm",
                       line.at_paper ? value(line.largest_ok) / line.at_paper->courant : NAN);
      ctx.book->record("speed_accuracy", "courant_p1_largest_completed_3.5mm", value(line.largest_completed));
      const double paper_rms = line.at_paper ? line.at_paper->mean_rms : NAN;
      ctx.book->record("speed_accuracy", "courant_p1_paper_over_best_rms_3.5mm",
                       line.best ? paper_rms / line.best->mean_rms : NAN);
      ctx.book->record("speed_accuracy", "courant_p1_step_error_paper_3.5mm_mm",
                       line.at_paper ? 1000 * line.at_paper->step_error : NAN);
      ctx.book->record("speed_accuracy", "courant_p1_step_error_tank_paper_3.5mm_mm",
                       line.at_paper ? 1000 * line.at_paper->step_error_tank : NAN);
      ctx.book->record("speed_accuracy", "courant_p1_wall_paper_over_largest_ok_3.5mm",
                       line.at_paper && line.largest_ok ? line.at_paper->wall / line.largest_ok->wall : NAN);
    } else if (p1 && line.dx_label == "2.5 mm") {
      ctx.book->record("speed_accuracy", "courant_p1_largest_ok_2.5mm", value(line.largest_ok));
      ctx.book->record("speed_accuracy", "courant_p1_largest_completed_2.5mm", value(line.largest_completed));
    } else if (p2 && line.dx_label == "3.5 mm") {
      ctx.book->record("speed_accuracy", "courant_p2_largest_ok_3.5mm", value(line.largest_ok));
      ctx.book->record("speed_accuracy", "courant_p2_largest_completed_3.5mm", value(line.largest_completed));
    }
  }
  ctx.book->remark("speed_accuracy", r.str());
  return points;
}

// 3. The orifice of Fig. 10 against its VOF (accuracy_orifice.json): the
// VOF of the physical orifice, and, as a diagnostic, the one of the 3.5 mm
// lattice's geometry that Fig. 10 is compared with (errata E-18).
void orifice_chart(Context& ctx, const fs::path& dir) {
  const fs::path sweeps = ctx.scenes.parent_path() / "sweeps";
  const std::string ref = finest_physical_reference(ctx.vof, "orifice");
  const std::string lattice_ref = "orifice_1.25mm";
  const std::vector<double> times = {0.14};
  SweepSpec spec = load_sweep(sweeps / "accuracy_orifice.json");
  if (ctx.quick) {
    std::vector<SweepPoint> kept;
    for (const SweepPoint& p : spec.points) {
      if (p.position[0] <= 1) kept.push_back(p);
    }
    spec.points = kept;
  }
  const nlohmann::json sweep = run_alone(spec, ctx.out);
  const fs::path sweep_dir = ctx.out / "sweeps" / spec.name;
  std::vector<Point> points;
  std::vector<double> lattice_rms;
  std::vector<std::vector<double>> rows;
  std::vector<std::pair<double, double>> fit;
  for (std::size_t k = 0; k < spec.points.size(); ++k) {
    Point p =
        measure(sweep["points"][k], sweep_dir, times, [&](double t) { return vof_reference_surface(ctx.vof, ref, t); });
    const Point against_lattice = measure(sweep["points"][k], sweep_dir, times,
                                          [&](double t) { return vof_reference_surface(ctx.vof, lattice_ref, t); });
    lattice_rms.push_back(against_lattice.mean_rms);
    rows.push_back({p.dx, p.particles, p.steps, p.wall, p.us, p.completed ? 1.0 : 0.0, p.mean_rms,
                    against_lattice.mean_rms});
    fit.emplace_back(p.dx, p.mean_rms);
    points.push_back(std::move(p));
  }
  const std::string setting = alone_setting(ctx, sweep);
  write_csv(dir / "orifice.csv", "orifice (Fig. 10), projection 1, C = 0.41: surface RMS at 0.14 s against " + ref +
                                     " (VOF of the physical geometry) and against " + lattice_ref +
                                     " (of the 3.5 mm lattice geometry, errata E-18); " + setting,
            {"dx", "particles", "steps", "wall_s", "us_per_particle_step", "completed", "rms_0.14", "rms_0.14_lattice_vof"},
            rows);
  const double order = fitted_order(fit);
  ctx.book->record("speed_accuracy", "orifice_p1_rms_3.5mm_mm", points.empty() ? NAN : 1000 * points.front().mean_rms);
  ctx.book->record("speed_accuracy", "orifice_p1_rms_finest_mm", points.empty() ? NAN : 1000 * points.back().mean_rms);
  ctx.book->record("speed_accuracy", "orifice_p1_order", order);
  ctx.book->record("speed_accuracy", "orifice_p1_lattice_vof_rms_3.5mm_mm",
                   lattice_rms.empty() ? NAN : 1000 * lattice_rms.front());
  std::ostringstream r;
  r << "The orifice (Fig. 10; accuracy_orifice.json, projection 1 as the paper has it, C = 0.41; " << setting
    << "): surface RMS at 0.14 s against " << ref << " (the physical orifice: edges at 0.055 and 0.100 m, water "
    << "to 0.15 m):";
  for (const Point& p : points) r << ' ' << p.dx_label << ' ' << outcome(p) << " (" << fixed(p.wall, 2) << " s),";
  r.seekp(-1, std::ios::cur);
  r << "; fitted order p = " << fixed(order, 2) << " over " << points.size() << " spacings. Against " << lattice_ref
    << ", the VOF of the 3.5 mm lattice's geometry that Fig. 10 is compared with (errata E-18; a diagnostic: at "
       "3.5 mm it shares the run's geometry, at finer dx it does not):";
  for (std::size_t k = 0; k < points.size(); ++k) {
    r << ' ' << points[k].dx_label << ' ' << fixed(1000 * lattice_rms[k], 2) << " mm" << (k + 1 < points.size() ? "," : ".");
  }
  ctx.book->remark("speed_accuracy", r.str());
}

void speed_accuracy(Context& ctx) {
  const fs::path dir = ctx.target_dir("speed_accuracy");
  const fs::path sweeps = ctx.scenes.parent_path() / "sweeps";
  const fs::path refs = ctx.vof;
  // The finest committed physical reference.
  const std::string ref_name = finest_physical_reference(refs, "gate");
  const std::vector<double> times = ctx.quick ? std::vector<double>{0.04} : std::vector<double>{0.04, 0.10, 0.14};
  auto ref_file = [&](const std::string& name, double t) { return vof_reference_surface(refs, name, t); };

  // The VOF's own mesh convergence: each mesh against the finest.
  std::ostringstream vof_remark;
  {
    std::vector<std::vector<double>> rows;
    vof_remark << "Reference: " << ref_name << " (OpenFOAM interFoam, physical geometry). Its meshes against it at "
               << "0.14 s:";
    std::vector<std::pair<double, double>> conv;
    for (const auto& [name, cell] : std::vector<std::pair<std::string, double>>{
             {"gate_physical_2.5mm", 0.0025}, {"gate_physical_1.25mm", 0.00125}}) {
      if (name == ref_name || !fs::exists(ref_file(name, 0.14))) continue;
      const double rms = profile_rms_difference(read_surface_csv(ref_file(name, 0.14).string()),
                                                read_surface_csv(ref_file(ref_name, 0.14).string()));
      rows.push_back({cell, rms});
      conv.emplace_back(cell, rms);
      vof_remark << ' ' << fixed(1000 * cell, 3) << " mm " << fixed(1000 * rms, 2) << " mm;";
      if (cell == 0.0025) ctx.book->record("speed_accuracy", "vof_2.5mm_rms_mm", 1000 * rms);
    }
    write_csv(dir / "vof_mesh.csv", "VOF meshes against " + ref_name + " at t = 0.14 s", {"cell", "rms"}, rows);
    vof_remark << (conv.size() >= 2 ? " observed order " + fixed(fitted_order(conv), 2)
                                    : std::string(" (one mesh only)"))
               << ".";
  }

  const double end = times.back();
  std::vector<std::string> extra = {"numerics.end_time=" + fixed(end, 2)};
  if (ctx.quick) extra.push_back("numerics.output_times=[0,0.04]");
  SweepSpec spec = load_sweep(sweeps / "accuracy_gate.json", extra);
  // The configurations that change projection 1's free surface alone.
  const std::vector<std::string> surface_labels = {"projection 1, position divergence", "projection 1, air ghosts",
                                                   "projection 1, extrapolated ghosts"};
  {
    // Quick: the two coarser spacings only. Full: the weakly compressible
    // configuration at those two only (at 1.75 and 1.25 mm its acoustic
    // step makes it 1-3 minutes a point), the free-surface configurations
    // to 1.75 mm (15-20 s a point at 1.25 mm): beyond make reproduce's
    // budget (`isph sweep reproduce/sweeps/accuracy_gate.json` runs them on demand).
    std::vector<SweepPoint> kept;
    for (const SweepPoint& p : spec.points) {
      const std::string& label = spec.axes[0].points[p.position[0]].label;
      const bool surface = std::find(surface_labels.begin(), surface_labels.end(), label) != surface_labels.end();
      // The half-spacing faces from 2.5 mm (at 3.5 mm the geometry refuses
      // its 4-spacing plate), to 1.75 mm in quick mode for two points.
      if (label == kFacesLabel) {
        if (p.position[1] >= 1 && p.position[1] <= (ctx.quick ? 2U : 3U)) kept.push_back(p);
        continue;
      }
      const std::size_t finest = ctx.quick || label == "WCSPH" ? 1 : surface ? 2 : 3;
      if (p.position[1] <= finest) kept.push_back(p);
    }
    spec.points = kept;
  }
  const nlohmann::json sweep = run_alone(spec, ctx.out);

  // The discharge under the gate against the VOF's, over the run's last
  // 0.04 s (run_discharge): (Q - Q_VOF) / Q_VOF, signed.
  const double q_window = ctx.quick ? 0.02 : 0.04;
  const double q_vof = vof_discharge(refs / ref_name / "discharge.csv", end, q_window);
  std::vector<Point> points;
  std::vector<double> discharge_error;  // per point, a fraction
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < spec.points.size(); ++k) {
    Point p = measure(sweep["points"][k], ctx.out / "sweeps" / spec.name, times,
                      [&](double t) { return ref_file(ref_name, t); });
    const double q = p.completed ? run_discharge(p.dir, end, q_window) : NAN;
    discharge_error.push_back(q / q_vof - 1);
    std::vector<double> row = {static_cast<double>(spec.points[k].position[0]), p.dx, p.particles, p.steps, p.wall,
                               p.us};
    for (const double r : p.rms) row.push_back(r);
    row.push_back(p.mean_rms);
    row.push_back(q);
    row.push_back(discharge_error.back());
    rows.push_back(row);
    points.push_back(std::move(p));
  }
  std::ostringstream setting;
  setting << alone_setting(ctx, sweep);
  std::vector<std::string> names = {"method", "dx", "particles", "steps", "wall_s", "us_per_particle_step"};
  for (const double t : times) names.push_back("rms_" + fixed(t, 2));
  names.insert(names.end(), {"rms_mean", "discharge", "discharge_error"});
  // (The comment line is the figure's title: the discharge's measure is in the remark and the caption.)
  write_csv(dir / "points.csv", setting.str(), names, rows);

  // The order of convergence of each configuration, and the Pareto front.
  const std::vector<std::string> methods = sweep["axes"][0]["labels"];
  const std::vector<std::string> ids = {"p1_paper", "p2_paper",  "p1_lee2008", "p1_tol1e-3", "p1_e13",
                                        "wcsph",    "p1_posdiv", "p1_airghost", "p1_ghostx",  "p1_faces"};
  std::vector<std::vector<double>> order_rows;
  std::ostringstream remark;
  remark << vof_remark.str() << " ISPH (" << setting.str() << "), mean surface RMS over t =";
  for (const double t : times) remark << ' ' << t;
  remark << " s, and the fitted order p of RMS ~ dx^p: ";
  std::map<std::string, std::map<std::string, const Point*>> at;
  for (const Point& p : points) at[p.method][p.dx_label] = &p;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    std::vector<std::pair<double, double>> fit;
    remark << methods[m] << ":";
    for (const Point& p : points) {
      if (p.method != methods[m]) continue;
      fit.emplace_back(p.dx, p.mean_rms);
      remark << ' ' << p.dx_label << ' '
             << (std::isfinite(p.mean_rms) ? fixed(1000 * p.mean_rms, 2) + " mm" : outcome(p)) << " ("
             << fixed(p.wall, 2) << " s)";
    }
    const double order = fitted_order(fit);
    order_rows.push_back({static_cast<double>(m), order});
    remark << ", p = " << fixed(order, 2) << "; ";
    if (m < ids.size()) {
      ctx.book->record("speed_accuracy", ids[m] + "_order", order);
      const Point* paper_dx = at[methods[m]]["3.5 mm"];
      if (methods[m] != kFacesLabel)
        ctx.book->record("speed_accuracy", ids[m] + "_rms_3.5mm_mm", paper_dx ? 1000 * paper_dx->mean_rms : NAN);
      if (methods[m] == kFacesLabel) {
        // Against the wall-line faces at the same spacing: what E-25's choice costs or gains.
        const Point* faces = at[methods[m]]["2.5 mm"];
        const Point* lines = at[methods[0]]["2.5 mm"];
        ctx.book->record("speed_accuracy", ids[m] + "_rms_2.5mm_mm", faces ? 1000 * faces->mean_rms : NAN);
        ctx.book->record("speed_accuracy", ids[m] + "_over_p1_rms_2.5mm",
                         faces && lines ? faces->mean_rms / lines->mean_rms : NAN);
      }
      if (std::find(surface_labels.begin(), surface_labels.end(), methods[m]) != surface_labels.end()) {
        const Point* next_dx = at[methods[m]]["2.5 mm"];
        ctx.book->record("speed_accuracy", ids[m] + "_rms_2.5mm_mm", next_dx ? 1000 * next_dx->mean_rms : NAN);
      }
    }
  }
  write_csv(dir / "orders.csv", "fitted order of the mean surface RMS against dx, per configuration",
            {"method", "order"}, order_rows);
  {
    // The discharge: each configuration's error at each dx, the order of
    // |error| for the paper's configuration.
    std::ostringstream q;
    q << "Discharge under the gate, mean over the last " << fixed(q_window, 2) << " s of the run, against "
      << ref_name << "'s " << fixed(1000 * q_vof, 3) << " l/s per metre (the trapezoid of its discharge.csv), "
      << "(Q - Q_VOF) / Q_VOF:";
    std::map<std::string, std::map<std::string, double>> err;
    for (std::size_t m = 0; m < methods.size(); ++m) {
      std::vector<std::pair<double, double>> fit;
      q << ' ' << methods[m] << ':';
      for (std::size_t k = 0; k < points.size(); ++k) {
        if (points[k].method != methods[m]) continue;
        err[methods[m]][points[k].dx_label] = discharge_error[k];
        fit.emplace_back(points[k].dx, std::abs(discharge_error[k]));
        q << ' ' << points[k].dx_label << ' '
          << (std::isfinite(discharge_error[k]) ? fixed(100 * discharge_error[k], 2) + " %" : outcome(points[k]));
      }
      if (m == 0) {
        const double order = fitted_order(fit);
        ctx.book->record("speed_accuracy", "p1_paper_discharge_order", order);
        q << " (order of |error| " << fixed(order, 2) << ")";
      }
      q << ';';
    }
    auto error_at = [&](const std::string& method, const std::string& dx) -> double {
      const auto m = err.find(method);
      if (m == err.end()) return NAN;
      const auto d = m->second.find(dx);
      return d == m->second.end() ? NAN : 100 * d->second;
    };
    ctx.book->record("speed_accuracy", "p1_paper_discharge_3.5mm_pct", error_at(methods[0], "3.5 mm"));
    ctx.book->record("speed_accuracy", "p1_paper_discharge_2.5mm_pct", error_at(methods[0], "2.5 mm"));
    if (methods.size() >= 2) {
      ctx.book->record("speed_accuracy", "p2_paper_discharge_3.5mm_pct", error_at(methods[1], "3.5 mm"));
    }
    ctx.book->record("speed_accuracy", "p1_faces_discharge_2.5mm_pct", error_at(kFacesLabel, "2.5 mm"));
    ctx.book->remark("speed_accuracy", q.str());
  }
  // The cost of a step as the gate is scaled up (the paper's configuration,
  // its completed points): the least-squares exponent q of t_step ~ N^q,
  // with t_step the wall time over the steps (the steps grow as 1/dx at a
  // fixed Courant number, N as 1/dx^2).
  std::vector<std::pair<double, double>> step_cost;
  for (const Point& p : points) {
    if (p.method == methods[0] && p.completed && p.steps > 0) step_cost.emplace_back(p.particles, p.wall / p.steps);
  }
  const double step_exponent = fitted_order(step_cost);
  ctx.book->record("speed_accuracy", "p1_paper_step_cost_exponent", step_exponent);
  remark << "Time per step of " << methods[0] << " against N: t_step ~ N^" << fixed(step_exponent, 2) << " over";
  for (const auto& [n, t] : step_cost) remark << ' ' << fixed(n, 0) << " (" << fixed(1000 * t, 1) << " ms)";
  remark << ". ";
  std::vector<const Point*> front;
  for (const Point& p : points) {
    if (!std::isfinite(p.mean_rms)) continue;
    bool dominated = false;
    for (const Point& q : points) {
      if (&q == &p || !std::isfinite(q.mean_rms)) continue;
      if (q.wall <= p.wall && q.mean_rms <= p.mean_rms && (q.wall < p.wall || q.mean_rms < p.mean_rms))
        dominated = true;
    }
    if (!dominated) front.push_back(&p);
  }
  std::sort(front.begin(), front.end(), [](const Point* a, const Point* b) { return a->wall < b->wall; });
  remark << "Pareto front (cheapest first):";
  for (const Point* p : front) {
    remark << " " << p->method << " at " << p->dx_label << " (" << fixed(p->wall, 2) << " s, "
           << fixed(1000 * p->mean_rms, 2) << " mm);";
  }
  // The claims: the two projections alike; Eq. (27) against Eq. (28).
  const auto ratio = [&](const std::string& a, const std::string& b) {
    const Point* pa = at[a]["3.5 mm"];
    const Point* pb = at[b]["3.5 mm"];
    return pa != nullptr && pb != nullptr ? pa->mean_rms / pb->mean_rms : NAN;
  };
  if (methods.size() >= 3) {
    ctx.book->record("speed_accuracy", "p2_over_p1_rms_3.5mm", ratio(methods[1], methods[0]));
    ctx.book->record("speed_accuracy", "lee2008_over_shaolo2003_rms_3.5mm", ratio(methods[2], methods[0]));
  }
  ctx.book->remark("speed_accuracy", remark.str());

  std::vector<SweepPoint> step_points;
  const std::vector<Point> steps = step_chart(ctx, dir, ref_name, times, step_points);
  orifice_chart(ctx, dir);
  dam_break_chart(ctx, dir);
  tank_chart(ctx, dir);

  // The chart `isph plan` reads (src/scene/plan.hpp): every point of the
  // gate with the overrides that make it from the scene, its cost and its
  // error (a failed point with no error), and the step sweep's points.
  nlohmann::json chart;
  chart["schema"] = kChartSchema;
  chart["about"] = "speed-accuracy chart of the gate (reproduce target speed_accuracy): mean surface RMS against the "
                   "physical VOF (" + ref_name + ") at the times listed, the discharge under the gate against the "
                   "VOF's over the run's last " + fixed(q_window, 2) + " s ((Q - Q_VOF) / Q_VOF), wall time on one thread";
  chart["scene"] = spec.scene.filename().string();
  chart["scene_values"] = load_scene(spec.scene.string(), {}).values;
  chart["times"] = times;
  chart["machine"] = setting.str();
  chart["quick"] = ctx.quick;
  nlohmann::json list = nlohmann::json::array();
  const auto add = [&](const SweepPoint& sp, const Point& p, const std::string& method, double q_error) {
    std::vector<std::string> sets;
    for (const std::string& o : sp.overrides) {
      if (o.rfind("numerics.end_time=", 0) == 0 || o.rfind("numerics.output_times=", 0) == 0) continue;
      sets.push_back(o);
    }
    list.push_back({{"method", method}, {"dx", p.dx}, {"overrides", sets}, {"status", p.status}, {"wall_s", p.wall},
                    {"us_per_particle_step", p.us}, {"rms", p.rms},
                    {"rms_mean", std::isfinite(p.mean_rms) ? nlohmann::json(p.mean_rms) : nlohmann::json()},
                    {"discharge_error", std::isfinite(q_error) ? nlohmann::json(q_error) : nlohmann::json()}});
  };
  for (std::size_t k = 0; k < spec.points.size(); ++k) {
    add(spec.points[k], points[k], points[k].method, discharge_error[k]);
  }
  for (std::size_t k = 0; k < step_points.size(); ++k) {
    const double q = steps[k].completed ? run_discharge(steps[k].dir, end, q_window) : NAN;
    add(step_points[k], steps[k], steps[k].method + ", C = " + fixed(steps[k].courant, 3), q / q_vof - 1);
  }
  chart["points"] = list;
  write_atomically(dir / "chart.json", chart.dump(1) + "\n");
}

}  // namespace

std::vector<Target> speed_accuracy_targets() { return {{"speed_accuracy", speed_accuracy}}; }

}  // namespace isph::reproduce
