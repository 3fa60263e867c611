/**
# Speed against accuracy: the gate against the physical flow

Not an artefact of the paper: what each configuration costs and how far its
free surface is from the flow the paper describes, against dx.

The reference is the VOF solution of the *physical* geometry
(verification/vof/reference/gate_physical_*: `vof_case --geometry
physical`, the walls and the water where the scene's dimensions put them,
independent of dx), the finest mesh committed; the VOF's own mesh
convergence is reported beside it. An ISPH run's error therefore includes
its lattice's geometric error (at dx = 3.5 mm the tank 4 mm longer, the
water 2.2 mm higher at t = 0), which must vanish as dx -> 0; the fitted order of
convergence says whether it does.

Points (reproduce/sweeps/accuracy_gate.json): five ISPH configurations (the
paper's projection 1 and 2, projection 1 with Eq. (28), projection 1 with
the PPE solved to 1e-3 instead of 1e-6, and the E-13 configuration) at
dx = 3.5, 2.5, 1.75, 1.25 mm, the step at the paper's Courant number (C =
0.41, dt proportional to dx); and the weakly compressible baseline
(paper/chapters/wcsph.md) at 3.5 and 2.5 mm only (its step is the acoustic
one, 16 times smaller; the finer spacings on demand). Each point runs alone on one OpenMP thread,
so its wall time is its cost; the machine and load are written beside
the numbers. Error: the RMS difference of the surface profiles (the
measure of Table 2, profile_rms_difference) at 0.04, 0.10 and 0.14 s, and
their mean. OUT/speed_accuracy/points.csv (one row a point),
orders.csv (the fit per configuration), vof_mesh.csv.
Quick mode (--quick): dx = 3.5 and 2.5 mm, to 0.04 s.
*/
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "io/output.hpp"
#include "isph/diagnostics/flow_diagnostics.hpp"
#include "reproduce.hpp"
#include "scene/plan.hpp"
#include "scene/sweep.hpp"

namespace isph::reproduce {
namespace {

// Least squares of log e = log a + p log dx: the order p, over the points given.
double fitted_order(const std::vector<std::pair<double, double>>& dx_error) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const auto& [dx, e] : dx_error) {
    if (!(e > 0) || !std::isfinite(e)) continue;
    const double x = std::log(dx), y = std::log(e);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++n;
  }
  if (n < 2) return NAN;
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

struct Point {
  std::string method, dx_label;
  double dx = 0, wall = 0, us = 0, particles = 0, steps = 0;
  std::vector<double> rms;  // per compared time [m]
  double mean_rms = NAN;
  bool completed = false;
};

void speed_accuracy(Context& ctx) {
  const fs::path dir = ctx.target_dir("speed_accuracy");
  const fs::path sweeps = ctx.scenes.parent_path() / "sweeps";
  const fs::path refs = ctx.vof;
  // The finest committed physical reference.
  const std::string ref_name = finest_physical_gate_reference(refs);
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
    vof_remark << (conv.size() >= 2 ? " observed order " + fixed(fitted_order(conv), 2) : std::string(" (one mesh only)"))
               << ".";
  }

  const double end = times.back();
  std::vector<std::string> extra = {"numerics.end_time=" + fixed(end, 2)};
  if (ctx.quick) extra.push_back("numerics.output_times=[0,0.04]");
  SweepSpec spec = load_sweep(sweeps / "accuracy_gate.json", extra);
  {
    // Quick: the two coarser spacings only. Full: the weakly compressible
    // configuration too at those two only: at 1.75 and 1.25 mm its acoustic
    // step makes it 1-3 minutes a point, beyond make reproduce's budget
    // (`isph sweep reproduce/sweeps/accuracy_gate.json` runs them on demand).
    std::vector<SweepPoint> kept;
    for (const SweepPoint& p : spec.points) {
      const bool wcsph = std::find(p.overrides.begin(), p.overrides.end(), "method.scheme=weakly_compressible") !=
                         p.overrides.end();
      if (p.position[1] <= 1 || (!ctx.quick && !wcsph)) kept.push_back(p);
    }
    spec.points = kept;
  }
  std::printf("  sweep accuracy_gate.json: %zu points, one at a time on one thread\n", spec.points.size());
  std::fflush(stdout);
  SweepOptions options;
  options.jobs = 1;
  options.progress = true;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const nlohmann::json sweep = run_sweep(spec, ctx.out / "sweeps" / spec.name, options);
  omp_set_num_threads(threads);

  std::vector<Point> points;
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < spec.points.size(); ++k) {
    const nlohmann::json& e = sweep["points"][k];
    Point p;
    p.method = e["labels"]["method"];
    p.dx_label = e["labels"]["dx"];
    p.dx = e["values"]["dx"];
    p.completed = e["status"] == "completed";
    p.wall = e["wall_time_s"];
    p.particles = e["particles"].get<double>();
    p.steps = e["steps"].get<double>();
    p.us = p.particles > 0 && p.steps > 0 ? 1e6 * p.wall / (p.particles * p.steps) : NAN;
    double sum = 0;
    for (std::size_t i = 0; i < times.size(); ++i) {
      char b[48];  // room for any size_t: no truncation warning
      std::snprintf(b, sizeof b, "surface_%04zu.csv", i + 1);
      const fs::path run = ctx.out / "sweeps" / spec.name / e["dir"].get<std::string>() / b;
      const double rms = p.completed && fs::exists(run)
                             ? profile_rms_difference(read_surface_csv(run.string()),
                                                      read_surface_csv(ref_file(ref_name, times[i]).string()))
                             : NAN;
      p.rms.push_back(rms);
      sum += rms;
    }
    p.mean_rms = sum / static_cast<double>(times.size());
    std::vector<double> row = {static_cast<double>(spec.points[k].position[0]), p.dx, p.particles, p.steps, p.wall,
                               p.us};
    for (const double r : p.rms) row.push_back(r);
    row.push_back(p.mean_rms);
    rows.push_back(row);
    points.push_back(std::move(p));
  }
  std::ostringstream setting;
  setting << "1 OpenMP thread, one point at a time; " << ctx.machine << "; " << sweep_load_range(sweep);
  std::vector<std::string> names = {"method", "dx", "particles", "steps", "wall_s", "us_per_particle_step"};
  for (const double t : times) names.push_back("rms_" + fixed(t, 2));
  names.push_back("rms_mean");
  write_csv(dir / "points.csv", setting.str(), names, rows);

  // The order of convergence of each configuration, and the Pareto front.
  const std::vector<std::string> methods = sweep["axes"][0]["labels"];
  const std::vector<std::string> ids = {"p1_paper", "p2_paper", "p1_lee2008", "p1_tol1e-3", "p1_e13", "wcsph"};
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
      remark << ' ' << p.dx_label << ' ' << (std::isfinite(p.mean_rms) ? fixed(1000 * p.mean_rms, 2) + " mm" : "failed")
             << " (" << fixed(p.wall, 2) << " s)";
    }
    const double order = fitted_order(fit);
    order_rows.push_back({static_cast<double>(m), order});
    remark << ", p = " << fixed(order, 2) << "; ";
    if (m < ids.size()) {
      ctx.book->record("speed_accuracy", ids[m] + "_order", order);
      const Point* paper_dx = at[methods[m]]["3.5 mm"];
      ctx.book->record("speed_accuracy", ids[m] + "_rms_3.5mm_mm", paper_dx ? 1000 * paper_dx->mean_rms : NAN);
    }
  }
  write_csv(dir / "orders.csv", "fitted order of the mean surface RMS against dx, per configuration",
            {"method", "order"}, order_rows);
  std::vector<const Point*> front;
  for (const Point& p : points) {
    if (!std::isfinite(p.mean_rms)) continue;
    bool dominated = false;
    for (const Point& q : points) {
      if (&q == &p || !std::isfinite(q.mean_rms)) continue;
      if (q.wall <= p.wall && q.mean_rms <= p.mean_rms && (q.wall < p.wall || q.mean_rms < p.mean_rms)) dominated = true;
    }
    if (!dominated) front.push_back(&p);
  }
  std::sort(front.begin(), front.end(), [](const Point* a, const Point* b) { return a->wall < b->wall; });
  remark << "Pareto front (cheapest first):";
  for (const Point* p : front) {
    remark << " " << p->method << " at " << p->dx_label << " (" << fixed(p->wall, 2) << " s, " << fixed(1000 * p->mean_rms, 2)
           << " mm);";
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

  // The chart `isph plan` reads (src/scene/plan.hpp): every point with the
  // overrides that make it from the scene, its cost and its error.
  nlohmann::json chart;
  chart["schema"] = kChartSchema;
  chart["about"] = "speed-accuracy chart of the gate (reproduce target speed_accuracy): mean surface RMS against the "
                   "physical VOF (" + ref_name + ") at the times listed, wall time on one thread";
  chart["scene"] = spec.scene.filename().string();
  chart["scene_values"] = load_scene(spec.scene.string(), {}).values;
  chart["times"] = times;
  chart["machine"] = setting.str();
  chart["quick"] = ctx.quick;
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t k = 0; k < spec.points.size(); ++k) {
    std::vector<std::string> sets;
    for (const std::string& o : spec.points[k].overrides) {
      if (o.rfind("numerics.end_time=", 0) == 0 || o.rfind("numerics.output_times=", 0) == 0) continue;
      sets.push_back(o);
    }
    const Point& p = points[k];
    list.push_back({{"method", p.method}, {"dx", p.dx}, {"overrides", sets}, {"wall_s", p.wall},
                    {"us_per_particle_step", p.us}, {"rms", p.rms},
                    {"rms_mean", std::isfinite(p.mean_rms) ? nlohmann::json(p.mean_rms) : nlohmann::json()}});
  }
  chart["points"] = list;
  write_atomically(dir / "chart.json", chart.dump(1) + "\n");
}

}  // namespace

std::vector<Target> speed_accuracy_targets() { return {{"speed_accuracy", speed_accuracy}}; }

}  // namespace isph::reproduce
