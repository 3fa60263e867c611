/**
# Speed against accuracy: the points of a chart

The pieces the charts of the target `speed_accuracy` share
(targets_speed_accuracy.cpp: the gate, its time step and the orifice;
targets_speed_accuracy_scenes.cpp: the dam break and the tank at rest): a
sweep run one point at a time on one thread, so that each wall time is a
cost; each point read back from the sweep's summary with its surface error
against a reference; the least-squares order of convergence.
*/
#pragma once

#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "isph/diagnostics/flow_diagnostics.hpp"
#include "reproduce.hpp"
#include "scene/sweep.hpp"

namespace isph::reproduce {

/// Least squares of log e = log a + p log dx: the order p over the points
/// given (non-positive or non-finite errors left out; NaN with fewer than 2).
[[nodiscard]] double fitted_order(const std::vector<std::pair<double, double>>& dx_error);

/// One point of a chart.
struct Point {
  std::string method, dx_label, status, failure;
  double dx = 0, wall = 0, us = 0, particles = 0, steps = 0, reached = 0;
  fs::path dir;  // the run's folder
  // The step sweep only: C = U dt / h; the mean RMS of the surface against
  // its line's smallest step [m], over the whole profile, the tank (x below
  // the gate's upstream face) and the jet (past its downstream face); the
  // upstream level minus the VOF's at the last time [m].
  double courant = NAN, step_error = NAN, step_error_tank = NAN, step_error_jet = NAN, level_offset = NAN;
  std::vector<double> rms;  // per compared time [m]
  double mean_rms = NAN;
  bool completed = false;
};

/// The surface of a run at its k-th compared time (surface_000k.csv, k from 0).
[[nodiscard]] fs::path surface_of(const Point& p, std::size_t k);

/// The columns of a profile with x0 <= x <= x1.
[[nodiscard]] SurfaceProfile columns(const SurfaceProfile& s, double x0, double x1);

/// One point of a sweep summary (sweep.json): its cost, its status and, if it
/// completed, the RMS of its surface at each time against `reference(t)`.
[[nodiscard]] Point measure(const nlohmann::json& e, const fs::path& sweep_dir, const std::vector<double>& times,
                            const std::function<fs::path(double)>& reference);

/// Run a sweep's points one at a time on one OpenMP thread (each wall time a
/// cost) into OUT/sweeps/NAME; the summary (sweep.json).
[[nodiscard]] nlohmann::json run_alone(const SweepSpec& spec, const fs::path& out);

/// How a sweep run by run_alone was timed: one thread, the machine, the load.
[[nodiscard]] std::string alone_setting(const Context& ctx, const nlohmann::json& sweep);

/// A point's error in mm, or why it has none.
[[nodiscard]] std::string outcome(const Point& p);

/// The charts of targets_speed_accuracy_scenes.cpp, written into `dir`
/// (OUT/speed_accuracy): the dry-bed dam break against the VOF of its
/// physical geometry, and the tank at rest against the hydrostatic pressure.
void dam_break_chart(Context& ctx, const fs::path& dir);
void tank_chart(Context& ctx, const fs::path& dir);

}  // namespace isph::reproduce
