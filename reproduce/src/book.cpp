// The shared pieces of the reproduction: CSV files, runs, the result book
// and the report (see reproduce.hpp).
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "io/output.hpp"
#include "reproduce.hpp"

namespace isph::reproduce {

const std::vector<double>& Table::operator[](const std::string& name) const {
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (names[k] == name) return columns[k];
  }
  throw std::runtime_error("no column '" + name + "' in a CSV table");
}

Table read_csv(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot read");
  Table t;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string f;
    if (t.names.empty()) {
      while (std::getline(fields, f, ',')) t.names.push_back(f);
      t.columns.resize(t.names.size());
      continue;
    }
    std::size_t k = 0;
    for (; std::getline(fields, f, ','); ++k) {
      if (k >= t.names.size()) break;
      t.columns[k].push_back(f == "nan" ? std::numeric_limits<double>::quiet_NaN() : std::stod(f));
    }
    if (k != t.names.size()) {
      throw std::runtime_error(path.string() + ":" + std::to_string(line_no) + ": expected " +
                               std::to_string(t.names.size()) + " fields");
    }
  }
  if (t.names.empty()) throw std::runtime_error(path.string() + ": no header");
  return t;
}

void write_csv(const fs::path& path, const std::string& comment, const std::vector<std::string>& names,
               const std::vector<std::vector<double>>& rows) {
  std::ostringstream o;
  o << std::setprecision(9);
  if (!comment.empty()) o << "# " << comment << '\n';
  for (std::size_t k = 0; k < names.size(); ++k) o << (k ? "," : "") << names[k];
  o << '\n';
  for (const auto& r : rows) {
    for (std::size_t k = 0; k < r.size(); ++k) {
      o << (k ? "," : "");
      if (std::isnan(r[k])) o << "nan";
      else o << r[k];
    }
    o << '\n';
  }
  fs::create_directories(path.parent_path());
  write_atomically(path, o.str());
}

namespace {
std::string tag(std::size_t k) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04zu", k);
  return buf;
}
}  // namespace

fs::path Run::particles_csv(std::size_t k) const { return dir / ("particles_" + tag(k) + ".csv"); }
fs::path Run::surface_csv(std::size_t k) const { return dir / ("surface_" + tag(k) + ".csv"); }

const Run& Context::run(const std::string& name, const std::string& scene_file,
                        const std::vector<std::string>& overrides) {
  if (const auto it = runs_.find(name); it != runs_.end()) return it->second;
  std::vector<std::string> all = base_overrides;
  all.insert(all.end(), overrides.begin(), overrides.end());
  Run r;
  r.name = name;
  r.dir = out / "runs" / name;
  fs::remove_all(r.dir);
  std::printf("  run %-26s %s", name.c_str(), scene_file.c_str());
  for (const auto& o : all) std::printf(" --set %s", o.c_str());
  std::printf("\n");
  std::fflush(stdout);
  r.outcome = run_scene((scenes / scene_file).string(), all, r.dir);
  std::ifstream rj(r.dir / "run.json");
  r.run_json = nlohmann::json::parse(rj);
  const auto& times = r.run_json["scene"]["numerics"]["output_times"];
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (fs::exists(r.surface_csv(k))) r.output_times.push_back(times[k].get<double>());
  }
  std::printf("      %s: %zu steps to t = %.3f s in %.2f s%s%s\n", r.run_json["status"].get<std::string>().c_str(),
              r.outcome.steps, r.outcome.simulated_time, r.outcome.wall_time,
              r.outcome.message.empty() ? "" : ": ", r.outcome.message.c_str());
  std::fflush(stdout);
  return runs_.emplace(name, std::move(r)).first->second;
}

fs::path Context::target_dir(const std::string& target) const {
  const fs::path d = out / target;
  fs::create_directories(d);
  return d;
}

// ---------------------------------------------------------------- the book

namespace {
const nlohmann::json* find_target(const nlohmann::json& manifest, const std::string& id) {
  for (const auto& t : manifest["targets"]) {
    if (t["id"] == id) return &t;
  }
  return nullptr;
}
bool declares(const nlohmann::json& target, const std::string& comparison) {
  for (const auto& c : target["comparisons"]) {
    if (c["id"] == comparison) return true;
  }
  return false;
}
// The verdict of one value against [min, max] (either may be absent).
std::string verdict(const nlohmann::json& c, double v, const char* min_key, const char* max_key,
                    const char* inside, const char* outside) {
  const bool has_min = c.contains(min_key), has_max = c.contains(max_key);
  if (!has_min && !has_max) return "reported";
  if (std::isnan(v)) return outside;
  if (has_min && v < c[min_key].get<double>()) return outside;
  if (has_max && v > c[max_key].get<double>()) return outside;
  return inside;
}
}  // namespace

void ResultBook::record(const std::string& target, const std::string& comparison, double value) {
  const nlohmann::json* t = find_target(manifest_, target);
  if (t == nullptr || !declares(*t, comparison)) {
    throw std::logic_error("manifest.json declares no comparison '" + comparison + "' for target '" + target + "'");
  }
  values_[target][comparison] = value;
  std::printf("      %-10s %-28s = %.6g\n", target.c_str(), comparison.c_str(), value);
}

void ResultBook::remark(const std::string& target, const std::string& text) { remarks_[target].push_back(text); }
void ResultBook::timing(const std::string& target, double seconds) { seconds_[target] = seconds; }

nlohmann::json ResultBook::results(bool quick) const {
  nlohmann::json out = manifest_;
  for (auto& t : out["targets"]) {
    const std::string id = t["id"];
    const auto vit = values_.find(id);
    for (auto& c : t["comparisons"]) {
      const std::string cid = c["id"];
      if (vit == values_.end() || !vit->second.contains(cid)) {
        c["verdict"] = "not computed";
        continue;
      }
      const double v = vit->second.at(cid);
      c["ours"] = std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v);
      c["verdict"] = verdict(c, v, "min", "max", "met", "not met");
      if (quick) c["quick_verdict"] = verdict(c, v, "quick_min", "quick_max", "in range", "out of range");
    }
    if (const auto r = remarks_.find(id); r != remarks_.end()) t["remarks"] = r->second;
    if (const auto s = seconds_.find(id); s != seconds_.end()) t["seconds"] = s->second;
  }
  return out;
}

std::vector<std::string> ResultBook::problems(bool quick) const {
  std::vector<std::string> p;
  const nlohmann::json r = results(quick);
  for (const auto& t : r["targets"]) {
    if (!t.contains("seconds")) continue;  // not run (--only)
    for (const auto& c : t["comparisons"]) {
      const std::string where = t["id"].get<std::string>() + "." + c["id"].get<std::string>();
      if (c["verdict"] == "not computed") p.push_back(where + ": not computed");
      if (quick && c.contains("quick_verdict") && c["quick_verdict"] == "out of range") {
        std::ostringstream o;
        o << where << " = " << c["ours"] << " outside the quick range [" << c.value("quick_min", -HUGE_VAL)
          << ", " << c.value("quick_max", HUGE_VAL) << "] (" << c.value("quick_reason", std::string()) << ")";
        p.push_back(o.str());
      }
    }
  }
  return p;
}

// ---------------------------------------------------------------- the report

namespace {

std::string number(const nlohmann::json& v) {
  if (v.is_null()) return "-";
  if (v.is_string()) return v.get<std::string>();
  if (!v.is_number()) return v.dump();
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v.get<double>());
  return buf;
}

std::string tolerance(const nlohmann::json& c) {
  const bool lo = c.contains("min"), hi = c.contains("max");
  // (appended piecewise: GCC 12 warns falsely on "literal" + std::string)
  std::string t;
  if (lo && hi) {
    t.append("[").append(number(c["min"])).append(", ").append(number(c["max"])).append("]");
  } else if (hi) {
    t.append("<= ").append(number(c["max"]));
  } else if (lo) {
    t.append(">= ").append(number(c["min"]));
  } else {
    t = "-";
  }
  return t;
}

// A bound met is not a match: the report says "bound" wherever the limit is
// one-sided or a window around no number of the paper's.
std::string verdict_mark(const nlohmann::json& c) {
  const std::string v = c.value("verdict", std::string());
  const bool bound = c.value("kind", std::string()) == "bound";
  if (v == "met") return bound ? "bound met" : "met";
  if (v == "not met") return bound ? "**bound not met**" : "**not met**";
  return v;
}

// The opening of the report: how many comparisons of each kind came out how,
// and a verdict paragraph, both counted from the results (never written by hand).
void tally_and_verdict(std::ostringstream& o, const nlohmann::json& results) {
  int met = 0, bound = 0, not_met = 0, reported = 0, not_computed = 0, not_run = 0;
  std::vector<std::string> missed, uncomputed, bounds_on_paper;
  for (const auto& t : results["targets"]) {
    const std::string artefact = t["artefact"].get<std::string>();
    if (!t.contains("seconds")) {  // not run (--only)
      ++not_run;
      continue;
    }
    for (const auto& c : t["comparisons"]) {
      const std::string v = c.value("verdict", std::string());
      const bool is_bound = c.value("kind", std::string()) == "bound";
      const std::string what = artefact + ", " + c["quantity"].get<std::string>();
      if (v == "met") {
        (is_bound ? bound : met)++;
        if (is_bound && c.contains("paper") && !c["paper"].is_null()) {
          bounds_on_paper.push_back(what + " (paper " + number(c["paper"]) + ", ours " +
                                    number(c.value("ours", nlohmann::json(nullptr))) + ", limit " + tolerance(c) + ")");
        }
      } else if (v == "not met") {
        ++not_met;
        missed.push_back(what + (is_bound ? " (a bound)" : ""));
      } else if (v == "not computed") {
        ++not_computed;
        uncomputed.push_back(what);
      } else {
        ++reported;
      }
    }
  }
  o << "| met (match, trend) | bound met | not met | reported | not computed |\n|---|---|---|---|---|\n"
    << "| " << met << " | " << bound << " | " << not_met << " | " << reported << " | " << not_computed << " |\n\n";
  const int decided = met + bound + not_met;
  o << "**Verdict.** Of the " << decided << " comparisons that carry a tolerance, " << met
    << " reproduce a number, ordering or sign the paper states (*match*, *trend*), " << bound
    << " stay inside a limit (*bound*), and " << not_met << " do not";
  if (!missed.empty()) {
    o << ":";
    for (std::size_t k = 0; k < missed.size(); ++k) o << (k ? "; " : " ") << missed[k];
  }
  if (!uncomputed.empty()) {
    o << ". Not computed (a failed analysis, not a result):";
    for (std::size_t k = 0; k < uncomputed.size(); ++k) o << (k ? "; " : " ") << uncomputed[k];
  }
  o << ". A bound met is not a match";
  if (!bounds_on_paper.empty()) {
    o << ": where the paper gives a number and we check a bound (";
    for (std::size_t k = 0; k < bounds_on_paper.size(); ++k) o << (k ? "; " : "") << bounds_on_paper[k];
    o << "), ours lies inside a limit set from the paper's number, not on it";
  }
  o << ". The other " << reported
    << " numbers are reported without a tolerance: quantities the paper does not give, and speed, which never "
       "decides. Each section below says why its tolerance is what it is and, for a miss, why it is missed.";
  if (not_run > 0) o << " " << not_run << " targets were not run in this report (`--only`).";
  o << "\n\n";
}

}  // namespace

std::string report_markdown(const nlohmann::json& results, const fs::path& out) {
  std::ostringstream o;
  const auto& run = results["run"];
  o << "# Reproduction report: Ghadampour et al., *Comparison of two projection methods in SPH for "
       "modeling flow under a gate*\n\n"
    << "Generated by `make reproduce` (reproduce/README.md) from `reproduce/manifest.json` and the runs it "
       "made; every number below was computed in that run, every figure drawn from the CSV files beside it in `"
    << out.filename().string() << "/`. The tally and the verdict are counted from the results.\n\n";
  tally_and_verdict(o, results);
  o << "| | |\n|---|---|\n"
    << "| machine | " << run.value("cpu", std::string()) << ", " << run.value("cores", 0) << " cores, "
    << run.value("threads", 0) << " OpenMP threads; load average " << number(run.value("load_average_at_start", nlohmann::json(nullptr)))
    << " when the run started (timings are comparable only on a quiet machine) |\n"
    << "| date (UTC) | " << run.value("date", std::string()) << " |\n"
    << "| suite | isph-gate " << run.value("version", std::string()) << ", git " << run.value("git", std::string())
    << " (the tree the run was made from; a report committed with `reproduce-bless` lands in the commit after it) |\n"
    << "| mode | " << (run.value("quick", false) ? "quick (coarse, ctest)" : "full") << " |\n"
    << "| wall time | " << number(run["wall_time_s"]) << " s in all |\n\n";

  o << "## Summary: the paper's numbers beside ours\n\n"
    << "| artefact | quantity | paper | ours | comparison | tolerance | verdict |\n|---|---|---|---|---|---|---|\n";
  for (const auto& t : results["targets"]) {
    for (const auto& c : t["comparisons"]) {
      o << "| " << t["artefact"].get<std::string>() << " | " << c["quantity"].get<std::string>() << " ["
        << c.value("unit", std::string("-")) << "] | " << number(c.value("paper", nlohmann::json(nullptr)))
        << " | " << number(c.value("ours", nlohmann::json(nullptr))) << " | " << c["kind"].get<std::string>()
        << " | " << tolerance(c) << " | " << verdict_mark(c) << " |\n";
    }
  }
  o << "\nKinds of comparison: *match* (ours within the tolerance of the paper's number), *bound* (ours "
       "inside a limit, which is not a match even where the limit comes from a number of the paper's; its verdict "
       "reads \"bound met\"), *trend* (the sign or ordering the paper states), *report* (a number the paper does "
       "not give, or one that must not decide: speed).\n";

  for (const auto& t : results["targets"]) {
    o << "\n## " << t["artefact"].get<std::string>() << ": " << t["title"].get<std::string>() << "\n\n";
    o << t.value("what", std::string()) << "\n\n";
    {
      if (t.contains("scenes") && !t["scenes"].empty()) {
        o << "Scenes:";
        for (const auto& s : t["scenes"]) o << " `reproduce/scenes/" << s.get<std::string>() << "`";
        o << ". ";
      }
      o << "Target `" << t["id"].get<std::string>() << "`";
      if (t.contains("seconds")) o << ", " << number(t["seconds"]) << " s";
      o << ".\n\n";
    }
    for (const auto& f : t.value("figures", nlohmann::json::array())) {
      const std::string file = f["file"];
      const fs::path png = out / t["id"].get<std::string>() / file;
      if (fs::exists(png)) {
        o << "![" << f["caption"].get<std::string>() << "](" << out.filename().string() << "/"
          << t["id"].get<std::string>() << "/" << file << ")\n\n*" << f["caption"].get<std::string>() << "*\n\n";
      } else {
        o << "*Figure `" << file << "` not drawn (gnuplot or Graphviz missing); its data are in `"
          << out.filename().string() << "/" << t["id"].get<std::string>() << "/`.* " << f["caption"].get<std::string>()
          << "\n\n";
      }
    }
    for (const auto& c : t["comparisons"]) {
      o << "- **" << c["quantity"].get<std::string>() << "**: paper " << number(c.value("paper", nlohmann::json(nullptr)))
        << ", ours " << number(c.value("ours", nlohmann::json(nullptr))) << " " << c.value("unit", std::string())
        << " (" << c["kind"].get<std::string>() << ", " << tolerance(c) << ": "
        << verdict_mark(c) << "). " << c.value("reason", std::string());
      if (c.value("verdict", std::string()) == "not met" && c.contains("note_if_not_met")) {
        o << " *Why not:* " << c["note_if_not_met"].get<std::string>();
      }
      o << "\n";
    }
    for (const auto& r : t.value("remarks", nlohmann::json::array())) o << "\n" << r.get<std::string>() << "\n";
    if (t.contains("notes")) o << "\n" << t["notes"].get<std::string>() << "\n";
  }
  return o.str();
}

std::string fixed(double v, int digits) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string three_digits(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

double load_average_1min() {
  std::ifstream in("/proc/loadavg");
  double l = NAN;
  in >> l;
  return l;
}

std::string sweep_load_range(const nlohmann::json& sweep) {
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const auto& p : sweep["points"]) {
    if (!p.contains("load_at_start") || !p["load_at_start"].is_number()) continue;
    lo = std::min(lo, p["load_at_start"].get<double>());
    hi = std::max(hi, p["load_at_start"].get<double>());
  }
  if (lo > hi) return "load not recorded";
  return "load " + fixed(lo, 2) + "-" + fixed(hi, 2) + " when its points started";
}

}  // namespace isph::reproduce
