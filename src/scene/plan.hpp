/**
# Model no more than a scene needs: the plan from the measured chart

A scene may say how exact it must be: `accuracy.surface_rms` (m), the mean
RMS difference of its free surface from the physical flow (the VOF of the
physical geometry) at the chart's output times, and/or `accuracy.discharge`
(relative), the error of its discharge under the gate against the VOF's,
both means over the run's last 0.04 s; a point meets the scene when it
meets every target given. `isph plan SCENE` then
reads the speed-accuracy chart the reproduction measured and committed
(`reproduce/output/speed_accuracy/chart.json`, target `speed_accuracy`) and
names the cheapest measured configuration that met the target on the
chart's scene, with its measured cost and error, and the ways the asked
scene differs from the measured one (a plan for another geometry is an
extrapolation, and says so). No measured point good enough: exit 2, naming
the target and the best the chart has.

The chart holds wall times on one thread on the machine it names: they
rank the configurations, and predict another machine's cost only up to
that machine's speed.
*/
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace isph {

/// A chart file that this binary cannot read, or a target it cannot meet.
class PlanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kChartSchema = 1;

/// Two measured points whose wall times differ by less than this fraction
/// cost the same as far as the chart knows: a single run's wall time moves
/// by up to that much on this shared machine (the dam break of the
/// performance target, the same binary three times in one script:
/// 3.44-4.31 s; the gate at 3.5 mm and C = 0.817 in four reproductions:
/// 0.39-0.48 s, and in one of them projections 1 and 2 of it 23 % apart,
/// in the others 1-2 %). Between such points the plan takes the more exact,
/// so that the noise of one reproduction does not pick the configuration.
inline constexpr double kCostNoise = 0.25;

struct Plan {
  std::string method;                  ///< the configuration's label in the chart
  std::vector<std::string> overrides;  ///< --set arguments that make it from the chart's scene
  double dx = 0, wall_s = 0, us_per_particle_step = 0, rms = 0;
  double discharge_error = NAN;        ///< (Q - Q_VOF) / Q_VOF of the point (NaN: not measured)
  double target = 0;                   ///< accuracy.surface_rms [m] (0: none)
  double discharge_target = 0;         ///< accuracy.discharge (0: none)
  /// Keys where the asked scene differs from the chart's: those that shape
  /// the flow, and the configuration keys the chosen point does not set.
  std::vector<std::string> differences;
  std::string machine;
  std::size_t met = 0, measured = 0;   ///< points that met the target, of all
  /// The cheapest point that met the target, when the plan took a more exact
  /// one within kCostNoise of its cost (else empty).
  std::string cheapest_method;
  double cheapest_wall_s = 0, cheapest_rms = 0;
};

/// The cheapest point of `chart` whose mean surface RMS is at most the
/// scene's accuracy.surface_rms and whose |discharge error| is at most its
/// accuracy.discharge, of the targets given (of the points within
/// kCostNoise of the cheapest one's wall time, the most exact in the
/// surface; in the discharge if that is the only target). Throws PlanError naming the key or the
/// chart (`chart_name`) when there is no target, the chart's schema is not
/// this binary's, or no point meets it.
[[nodiscard]] Plan plan_from_chart(const Scene& scene, const nlohmann::json& chart, const std::string& chart_name);

}  // namespace isph
