#include "scene/sweep.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <sstream>
#include <thread>

#include "io/output.hpp"
#include "isph/diagnostics/failure_detectors.hpp"
#include "scene/checkpoint.hpp"
#include "scene/run_scene.hpp"
#include "scene/scene.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace isph {

namespace {

json read_json_file(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw SweepError(file.string() + ": cannot read");
  try {
    return json::parse(in, nullptr, true, true);
  } catch (const json::exception& e) {
    throw SweepError(file.string() + ": not valid JSON: " + e.what());
  }
}

std::vector<std::string> string_list(const json& v, const std::string& where) {
  if (!v.is_array()) throw SweepError(where + ": must be a list of \"key=value\" strings");
  std::vector<std::string> out;
  for (const auto& e : v) {
    if (!e.is_string() || e.get<std::string>().find('=') == std::string::npos) {
      throw SweepError(where + ": every entry must be a \"key=value\" string");
    }
    out.push_back(e.get<std::string>());
  }
  return out;
}

std::string number_text(double v) {
  std::ostringstream o;
  o << std::setprecision(12) << v;
  return o.str();
}

std::string point_name(const SweepSpec& s, const SweepPoint& p) {
  std::string n = "point " + std::to_string(p.index) + " (";
  for (std::size_t a = 0; a < s.axes.size(); ++a) {
    n += (a ? ", " : "") + s.axes[a].name + " = " + s.axes[a].points[p.position[a]].label;
  }
  return n + ")";
}

}  // namespace

SweepSpec load_sweep(const fs::path& file, const std::vector<std::string>& extra) {
  const json j = read_json_file(file);
  const std::string where = file.string();
  if (!j.is_object()) throw SweepError(where + ": must be a JSON object");
  static const std::vector<std::string> known = {"schema", "name", "about", "scene", "set", "axes"};
  for (const auto& [k, v] : j.items()) {
    if (std::find(known.begin(), known.end(), k) == known.end()) {
      throw SweepError(where + ": unknown key \"" + k + "\" (known: schema, name, about, scene, set, axes)");
    }
  }
  if (!j.contains("schema") || j["schema"] != 1) throw SweepError(where + ": \"schema\": 1 is required");
  if (!j.contains("scene") || !j["scene"].is_string()) throw SweepError(where + ": \"scene\" (a file name) is required");
  SweepSpec s;
  s.file = file;
  s.name = j.value("name", file.stem().string());
  s.about = j.value("about", "");
  s.scene = (file.parent_path() / j["scene"].get<std::string>()).lexically_normal();
  if (j.contains("set")) s.set = string_list(j["set"], where + ": \"set\"");
  for (const auto& e : extra) s.set.push_back(e);
  if (!j.contains("axes") || !j["axes"].is_array() || j["axes"].empty()) {
    throw SweepError(where + ": \"axes\" must be a non-empty list");
  }
  for (const auto& a : j["axes"]) {
    SweepAxis axis;
    if (!a.is_object() || !a.contains("name") || !a["name"].is_string()) {
      throw SweepError(where + ": every axis needs a \"name\"");
    }
    axis.name = a["name"];
    const std::string at = where + ": axis \"" + axis.name + "\"";
    if (a.contains("key") == a.contains("points")) throw SweepError(at + ": give either \"key\" and \"values\" or \"points\"");
    if (a.contains("key")) {
      if (!a["key"].is_string() || !a.contains("values") || !a["values"].is_array() || a["values"].empty()) {
        throw SweepError(at + ": \"key\" needs a non-empty list \"values\"");
      }
      axis.key = a["key"];
      const json& values = a["values"];
      const json labels = a.value("labels", json::array());
      if (!labels.empty() && labels.size() != values.size()) throw SweepError(at + ": \"labels\" must match \"values\"");
      for (std::size_t k = 0; k < values.size(); ++k) {
        if (!values[k].is_number()) throw SweepError(at + ": every value must be a number");
        SweepAxisPoint p;
        p.value = values[k].get<double>();
        p.label = labels.empty() ? number_text(p.value) : labels[k].get<std::string>();
        p.set = {axis.key + "=" + values[k].dump()};  // as written: an integer stays one
        axis.points.push_back(std::move(p));
      }
    } else {
      if (!a["points"].is_array() || a["points"].empty()) throw SweepError(at + ": \"points\" must be a non-empty list");
      for (std::size_t k = 0; k < a["points"].size(); ++k) {
        const json& e = a["points"][k];
        if (!e.is_object() || !e.contains("label") || !e["label"].is_string() || !e.contains("set")) {
          throw SweepError(at + ": every point needs a \"label\" and a \"set\" list");
        }
        axis.points.push_back({e["label"], static_cast<double>(k), string_list(e["set"], at + " point " + std::to_string(k))});
      }
    }
    s.axes.push_back(std::move(axis));
  }
  // The product of the axes, the last varying fastest.
  std::vector<std::size_t> pos(s.axes.size(), 0);
  for (std::size_t index = 0;; ++index) {
    SweepPoint p;
    p.index = index;
    p.position = pos;
    p.overrides = s.set;
    for (std::size_t a = 0; a < s.axes.size(); ++a) {
      for (const auto& o : s.axes[a].points[pos[a]].set) p.overrides.push_back(o);
    }
    s.points.push_back(std::move(p));
    std::size_t a = s.axes.size();
    while (a > 0 && ++pos[a - 1] == s.axes[a - 1].points.size()) pos[--a] = 0;
    if (a == 0) break;
  }
  for (SweepPoint& p : s.points) {
    try {
      p.id = hex64(scene_hash(load_scene(s.scene.string(), p.overrides))).substr(2);
    } catch (const SceneError& e) {
      throw SweepError(where + ": " + point_name(s, p) + ": " + e.what());
    }
  }
  return s;
}

fs::path point_dir(const fs::path& out, const SweepPoint& p) { return out / "points" / p.id; }

bool point_cached(const fs::path& out, const SweepPoint& p) {
  const fs::path file = point_dir(out, p) / "run.json";
  std::ifstream in(file);
  if (!in) return false;
  try {
    const json r = json::parse(in);
    const std::string status = r.value("status", "");
    return (status == "completed" || status == "failed") &&
           r.value("binary_fnv1a64", "") == hex64(running_binary_hash()) &&
           r["scene_hash"].value("fnv1a64", "") == "0x" + p.id;
  } catch (const json::exception&) {
    return false;  // a run.json cut short: run the point again
  }
}

json collect_sweep(const SweepSpec& spec, const fs::path& out, const std::string& summary) {
  json points = json::array();
  std::ostringstream csv;
  csv << "index,id";
  for (const auto& a : spec.axes) csv << ',' << a.name;
  csv << ",status,failure,failure_t,simulated_time_s,steps,wall_time_s,particles";
  for (const FailureKind k : kMeasuredFailures) csv << ",first_" << to_string(k) << "_t";
  csv << '\n';
  for (const SweepPoint& p : spec.points) {
    json e;
    e["index"] = p.index;
    e["id"] = p.id;
    e["overrides"] = p.overrides;
    json labels = json::object(), values = json::object();
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      labels[spec.axes[a].name] = spec.axes[a].points[p.position[a]].label;
      values[spec.axes[a].name] = spec.axes[a].points[p.position[a]].value;
    }
    e["labels"] = labels;
    e["values"] = values;
    e["dir"] = (fs::path("points") / p.id).string();
    json r;
    {
      std::ifstream in(point_dir(out, p) / "run.json");
      if (in) {
        try {
          r = json::parse(in);
        } catch (const json::exception&) {
          r = json();
        }
      }
    }
    e["status"] = r.is_object() ? r.value("status", "missing") : "missing";
    e["current"] = point_cached(out, p);  // false: missing, interrupted, or of another scene or binary
    e["failure"] = r.is_object() && r.contains("failure") ? r["failure"] : json();
    e["message"] = r.is_object() ? r.value("message", "") : "";
    e["simulated_time_s"] = r.is_object() ? r.value("simulated_time_s", 0.0) : 0.0;
    e["steps"] = r.is_object() ? r.value("steps", 0) : 0;
    e["wall_time_s"] = r.is_object() ? r.value("wall_time_s", 0.0) : 0.0;
    e["particles"] = r.is_object() && r.contains("particles") ? r["particles"].value("initial", 0) : 0;
    e["load_at_start"] = r.is_object() && r.contains("load_average_1min_at_start") ? r["load_average_1min_at_start"] : json();
    e["dt"] = r.is_object() && r.contains("scene") ? r["scene"]["numerics"].value("dt", 0.0) : 0.0;
    e["dx"] = r.is_object() && r.contains("scene") ? r["scene"]["numerics"].value("dx", 0.0) : 0.0;
    e["first_trip"] = r.is_object() && r.contains("detectors") ? r["detectors"]["first_trip"] : json();
    points.push_back(e);
    csv << p.index << ',' << p.id;
    for (std::size_t a = 0; a < spec.axes.size(); ++a) csv << ',' << std::setprecision(12) << spec.axes[a].points[p.position[a]].value;
    const bool failed = e["status"] == "failed";
    csv << ',' << e["status"].get<std::string>() << ',' << (e["failure"].is_string() ? e["failure"].get<std::string>() : "")
        << ',' << (failed ? number_text(e["simulated_time_s"].get<double>()) : "nan") << ','
        << number_text(e["simulated_time_s"].get<double>()) << ',' << e["steps"].get<std::size_t>() << ','
        << number_text(e["wall_time_s"].get<double>()) << ',' << e["particles"].get<std::size_t>();
    for (const FailureKind k : kMeasuredFailures) {
      const json& f = e["first_trip"].is_object() ? e["first_trip"][to_string(k)] : json();
      csv << ',' << (f.is_object() ? number_text(f.value("t", 0.0)) : "nan");
    }
    csv << '\n';
  }
  json sweep = {{"name", spec.name},
                {"about", spec.about},
                {"file", spec.file.filename().string()},
                {"scene", spec.scene.filename().string()},
                {"set", spec.set},
                {"binary_fnv1a64", hex64(running_binary_hash())},
                {"points", points}};
  json axes = json::array();
  for (const auto& a : spec.axes) {
    json labels = json::array(), values = json::array();
    for (const auto& p : a.points) {
      labels.push_back(p.label);
      values.push_back(p.value);
    }
    axes.push_back({{"name", a.name}, {"key", a.key}, {"labels", labels}, {"values", values}});
  }
  sweep["axes"] = axes;
  fs::create_directories(out);
  write_atomically(out / (summary + ".json"), sweep.dump(1) + "\n");
  write_atomically(out / (summary + ".csv"), csv.str());
  return sweep;
}

json run_sweep(const SweepSpec& spec, const fs::path& out, const SweepOptions& options) {
  fs::create_directories(out / "points");
  std::vector<const SweepPoint*> todo;
  for (const SweepPoint& p : spec.points) {
    if (!point_cached(out, p)) todo.push_back(&p);
  }
  if (options.progress) {
    std::fprintf(stderr, "sweep %s: %zu points, %zu cached, %zu to run\n", spec.name.c_str(), spec.points.size(),
                 spec.points.size() - todo.size(), todo.size());
  }
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex print;
  auto worker = [&](bool one_thread) {
    if (one_thread) omp_set_num_threads(1);  // this thread's OpenMP teams only
    for (std::size_t k; (k = next++) < todo.size();) {
      if (options.interrupted != nullptr && *options.interrupted != 0) return;
      const SweepPoint& p = *todo[k];
      RunOptions ro;
      ro.interrupted = options.interrupted;
      std::string status;
      try {
        const RunOutcome r = run_scene(spec.scene.string(), p.overrides, point_dir(out, p), ro);
        status = r.status == RunOutcome::Status::Completed ? "completed" : r.message;
      } catch (const std::exception& e) {
        status = std::string("error: ") + e.what();
        std::ofstream(point_dir(out, p) / "error.txt") << e.what() << '\n';
      }
      const std::size_t n = ++done;
      if (options.progress) {
        const std::lock_guard<std::mutex> lock(print);
        std::fprintf(stderr, "[%zu/%zu] %s: %s\n", n, todo.size(), point_name(spec, p).c_str(), status.c_str());
      }
    }
  };
  const unsigned jobs = std::max(1U, options.jobs);
  if (jobs == 1) {
    worker(false);
  } else {
    std::vector<std::thread> pool;
    for (unsigned j = 0; j < jobs; ++j) pool.emplace_back(worker, true);
    for (auto& t : pool) t.join();
  }
  return collect_sweep(spec, out, options.summary);
}

std::string sweep_commands(const SweepSpec& spec, const fs::path& out, const std::string& isph) {
  auto quote = [](const std::string& s) {
    std::string q = "'";
    for (const char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  std::ostringstream o;
  for (const SweepPoint& p : spec.points) {
    o << isph << " run " << quote(spec.scene.string());
    for (const auto& s : p.overrides) o << " --set " << quote(s);
    o << " --out " << quote(point_dir(out, p).string()) << " --quiet\n";
  }
  return o.str();
}

}  // namespace isph
