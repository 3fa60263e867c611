#include "scene/plan.hpp"

#include <cmath>
#include <sstream>

namespace isph {

namespace {

std::string mm(double metres) {
  std::ostringstream o;
  o.precision(3);
  o << 1000 * metres << " mm";
  return o.str();
}

// A number of a chart point, NaN when absent or null (a failed run).
double number_or_nan(const nlohmann::json& p, const char* key) {
  return p.contains(key) && p[key].is_number() ? p[key].get<double>() : NAN;
}

}  // namespace

Plan plan_from_chart(const Scene& scene, const nlohmann::json& chart, const std::string& chart_name) {
  const double target = scene.number("accuracy.surface_rms");
  const double q_target = scene.number("accuracy.discharge");
  if (!(target > 0) && !(q_target > 0)) {
    throw PlanError(scene.source + ": accuracy.surface_rms: the scene states no accuracy target (0); give the "
                    "mean surface RMS it may differ from the physical flow, in metres (or accuracy.discharge, the "
                    "relative error of its discharge under the gate)");
  }
  if (q_target > 0 && (scene.text("geometry.kind") != "gate" || !scene.flag("gate.present") ||
                       scene.flag("gate.orifice"))) {
    throw PlanError(scene.source + ": accuracy.discharge: the scene has no flow under a gate to measure it by "
                    "(the chart's discharge is that under the lip of the gate of §6.1)");
  }
  if (!chart.is_object() || chart.value("schema", 0) != kChartSchema || !chart.contains("points") ||
      !chart["points"].is_array() || !chart.contains("scene_values") || !chart["scene_values"].is_object()) {
    throw PlanError(chart_name + ": not a speed-accuracy chart of schema " + std::to_string(kChartSchema) +
                    " (regenerate it: cmake --build build --target reproduce)");
  }
  Plan plan;
  plan.target = target;
  plan.discharge_target = q_target;
  plan.machine = chart.value("machine", "");
  // Where the asked scene differs from the measured one, in the keys that
  // shape the flow (the method, numerics and output keys are what a plan sets).
  for (const auto& [key, value] : chart["scene_values"].items()) {
    const bool shape = key.rfind("geometry.", 0) == 0 || key.rfind("gate.", 0) == 0 ||
                       key.rfind("channel.", 0) == 0 || key.rfind("physics.", 0) == 0 || key.rfind("walls.", 0) == 0;
    if (!shape || !scene.values.contains(key)) continue;
    if (scene.values.at(key) != value) {
      plan.differences.push_back(key + " = " + scene.values.at(key).dump() + " (measured: " + value.dump() + ")");
    }
  }
  // A point is measured for the targets given when it has each of their
  // numbers; it meets them when each is within its target. "Exact" is the
  // surface RMS, or the discharge error when that is the only target.
  const bool by_rms = target > 0, by_q = q_target > 0;
  auto measured = [&](const nlohmann::json& p) {
    return std::isfinite(number_or_nan(p, "wall_s")) && (!by_rms || std::isfinite(number_or_nan(p, "rms_mean"))) &&
           (!by_q || std::isfinite(number_or_nan(p, "discharge_error")));
  };
  auto meets = [&](const nlohmann::json& p) {
    return (!by_rms || number_or_nan(p, "rms_mean") <= target) &&
           (!by_q || std::abs(number_or_nan(p, "discharge_error")) <= q_target);
  };
  auto error_of = [&](const nlohmann::json& p) {
    return by_rms ? number_or_nan(p, "rms_mean") : std::abs(number_or_nan(p, "discharge_error"));
  };
  const nlohmann::json* best = nullptr;
  const nlohmann::json* closest = nullptr;
  for (const auto& p : chart["points"]) {
    if (!measured(p)) continue;
    ++plan.measured;
    if (closest == nullptr || error_of(p) < error_of(*closest)) closest = &p;
    if (!meets(p)) continue;
    ++plan.met;
    if (best == nullptr || p["wall_s"].get<double>() < (*best)["wall_s"].get<double>()) best = &p;
  }
  // Within the noise of the cheapest one's cost, the most exact (kCostNoise).
  if (best != nullptr) {
    const nlohmann::json* cheapest = best;
    const double ceiling = (1 + kCostNoise) * (*cheapest)["wall_s"].get<double>();
    for (const auto& p : chart["points"]) {
      if (!measured(p) || !meets(p) || p["wall_s"].get<double>() > ceiling) continue;
      if (error_of(p) < error_of(*best)) best = &p;
    }
    if (best != cheapest) {
      plan.cheapest_method = (*cheapest)["method"];
      plan.cheapest_wall_s = (*cheapest)["wall_s"];
      plan.cheapest_rms = number_or_nan(*cheapest, "rms_mean");
    }
  }
  if (best == nullptr) {
    std::ostringstream o;
    o << scene.source << ": ";
    if (by_rms) o << "accuracy.surface_rms = " << mm(target) << (by_q ? " and " : "");
    if (by_q) o << "accuracy.discharge = " << 100 * q_target << " %";
    o << ": no measured configuration of " << chart_name << " meets " << (by_rms && by_q ? "both" : "it");
    if (closest != nullptr) {
      o << "; the most exact is " << (*closest)["method"].get<std::string>() << " at dx = " << mm((*closest)["dx"].get<double>())
        << " with ";
      if (by_rms) o << mm((*closest)["rms_mean"].get<double>());
      if (by_rms && by_q) o << " and ";
      if (by_q) o << "a discharge error of " << 100 * number_or_nan(*closest, "discharge_error") << " %";
    }
    if (by_q && plan.measured == 0) o << " (the chart holds no discharge: regenerate it)";
    throw PlanError(o.str());
  }
  plan.method = (*best)["method"];
  plan.overrides = (*best)["overrides"].get<std::vector<std::string>>();
  // The configuration keys (method, shifting, scheme, solver, numerics) are
  // the plan's to set; one the asked scene sets otherwise than the measured
  // scene, and the plan's point does not set, would stay in the run the
  // plan prints: then the point's error and cost are not that run's.
  for (const auto& [key, value] : chart["scene_values"].items()) {
    const bool configuration = key.rfind("method.", 0) == 0 || key.rfind("shifting.", 0) == 0 ||
                               key.rfind("wcsph.", 0) == 0 || key.rfind("solver.", 0) == 0 ||
                               key.rfind("numerics.", 0) == 0;
    if (!configuration || key == "numerics.output_times" || !scene.values.contains(key)) continue;
    bool set_by_plan = false;
    for (const std::string& o : plan.overrides) set_by_plan = set_by_plan || o.rfind(key + "=", 0) == 0;
    // numerics.dt follows from numerics.courant where the point sets that.
    if (key == "numerics.dt") {
      for (const std::string& o : plan.overrides) set_by_plan = set_by_plan || o.rfind("numerics.courant=", 0) == 0;
    }
    if (!set_by_plan && scene.values.at(key) != value) {
      plan.differences.push_back(key + " = " + scene.values.at(key).dump() + " (measured: " + value.dump() +
                                 "; the plan does not set it, so the run keeps it)");
    }
  }
  plan.dx = (*best)["dx"];
  plan.wall_s = (*best)["wall_s"];
  plan.us_per_particle_step = number_or_nan(*best, "us_per_particle_step");
  plan.rms = number_or_nan(*best, "rms_mean");
  plan.discharge_error = number_or_nan(*best, "discharge_error");
  return plan;
}

}  // namespace isph
