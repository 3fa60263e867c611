// The shared pieces of the speed-accuracy charts (speed_accuracy_points.hpp).
#include "speed_accuracy_points.hpp"

#include <omp.h>

#include <cstdio>

namespace isph::reproduce {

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


// The surface of a run at its k-th compared time (surface_000k.csv).
fs::path surface_of(const Point& p, std::size_t k) {
  char b[48];  // room for any size_t: no truncation warning
  std::snprintf(b, sizeof b, "surface_%04zu.csv", k + 1);
  return p.dir / b;
}

// The columns of a profile with x0 <= x <= x1.
SurfaceProfile columns(const SurfaceProfile& s, double x0, double x1) {
  SurfaceProfile out;
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    if (s.x[k] < x0 || s.x[k] > x1) continue;
    out.x.push_back(s.x[k]);
    out.y.push_back(s.y[k]);
  }
  return out;
}

// One point of a sweep summary (sweep.json): its cost, its status and, if it
// completed, the RMS of its surface at each time against `reference(t)`.
Point measure(const nlohmann::json& e, const fs::path& sweep_dir, const std::vector<double>& times,
              const std::function<fs::path(double)>& reference) {
  Point p;
  p.method = e["labels"].value("method", std::string());
  p.dx = e["values"].contains("dx") ? e["values"]["dx"].get<double>()
                                    : e["dx"].get<double>();  // the axis's, or the scene's
  p.dx_label = e["labels"].contains("dx") ? e["labels"]["dx"].get<std::string>() : fixed(1000 * p.dx, 1) + " mm";
  p.status = e["status"];
  p.failure = e["failure"].is_string() ? e["failure"].get<std::string>() : "";
  p.completed = p.status == "completed";
  p.dir = sweep_dir / e["dir"].get<std::string>();
  p.wall = e["wall_time_s"];
  p.reached = e["simulated_time_s"];
  p.particles = e["particles"].get<double>();
  p.steps = e["steps"].get<double>();
  p.us = p.particles > 0 && p.steps > 0 ? 1e6 * p.wall / (p.particles * p.steps) : NAN;
  double sum = 0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const fs::path run = surface_of(p, i);
    const double rms =
        p.completed && fs::exists(run)
            ? profile_rms_difference(read_surface_csv(run.string()), read_surface_csv(reference(times[i]).string()))
            : NAN;
    p.rms.push_back(rms);
    sum += rms;
  }
  p.mean_rms = sum / static_cast<double>(times.size());
  return p;
}

// Run a sweep's points one at a time on one thread (each wall time a cost).
nlohmann::json run_alone(const SweepSpec& spec, const fs::path& out) {
  std::printf("  sweep %s.json: %zu points, one at a time on one thread\n", spec.name.c_str(), spec.points.size());
  std::fflush(stdout);
  SweepOptions options;
  options.jobs = 1;
  options.progress = true;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  nlohmann::json sweep = run_sweep(spec, out / "sweeps" / spec.name, options);
  omp_set_num_threads(threads);
  return sweep;
}

std::string alone_setting(const Context& ctx, const nlohmann::json& sweep) {
  return "1 OpenMP thread, one point at a time; " + ctx.machine + "; " + sweep_load_range(sweep);
}

std::string outcome(const Point& p) {
  if (p.completed) return std::isfinite(p.mean_rms) ? fixed(1000 * p.mean_rms, 2) + " mm" : std::string("no surface");
  return p.status + (p.failure.empty() ? std::string() : ": " + p.failure + " at " + fixed(p.reached, 3) + " s");
}

}  // namespace isph::reproduce
