// Tests of the command line (src/cli/isph.cpp) as a user meets it: the
// binary is run on the shipped scenes and on broken inputs, and its exit
// code, messages and output files are checked.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
const fs::path kRoot = ISPH_SOURCE_DIR;
const std::string kIsph = ISPH_BINARY;

struct Result {
  int code;
  std::string output;  // stdout and stderr
};

Result run(const std::string& args) {
  const std::string cmd = kIsph + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (pipe != nullptr && fgets(buf, sizeof buf, pipe) != nullptr) out += buf;
  const int status = pipe != nullptr ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string scene(const char* name) { return (kRoot / "reproduce/scenes" / name).string(); }

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("isph_cli_test_" + name);
  fs::remove_all(d);
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A coarse, short variant of a scene: dx = 7 mm, 20 ms.
const std::string kCoarse =
    " --set numerics.dx=0.007 --set gate.opening=0.028 --set gate.thickness=0.028"
    " --set numerics.end_time=0.02 --set numerics.output_times=[0,0.01,0.02] --set output.station_spacing=0.007";

// Property: every shipped scene loads, and `isph info` reports its particles.
// Property: the binary names the revision of the tree it was built from
// (every output file's provenance and run.json carry it): read at each
// build, not when cmake configured the build directory (src/git_revision.cmake).
// A commit made after the build fails it until the next build; without git
// (an unpacked archive) there is nothing to compare with.
TEST(CommandLine, VersionNamesTheRevisionItWasBuiltFrom) {
  FILE* pipe = popen(("git -C " + kRoot.string() + " rev-parse --short HEAD 2>/dev/null").c_str(), "r");
  char buf[64] = {0};
  const bool read_it = pipe != nullptr && fgets(buf, sizeof buf, pipe) != nullptr;
  if (pipe != nullptr) pclose(pipe);
  std::string head(buf);
  while (!head.empty() && (head.back() == '\n' || head.back() == '\r')) head.pop_back();
  if (!read_it || head.empty()) GTEST_SKIP() << "no git revision for " << kRoot;
  const Result r = run("--version");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("(git " + head + ")"), std::string::npos) << r.output << " vs HEAD " << head;
}

TEST(CommandLine, EveryShippedSceneLoads) {
  for (const char* name : {"gate.json", "orifice.json", "gate_wall.json", "dam_break.json", "hydrostatic_tank.json"}) {
    const Result r = run("info " + scene(name));
    EXPECT_EQ(r.code, 0) << name << "\n" << r.output;
    EXPECT_NE(r.output.find("fluid"), std::string::npos) << r.output;
  }
}

// Property: each kind of bad input is refused with exit code 2 before any
// step, by a message that names the key (and line, from the file).
TEST(CommandLine, BadInputIsRefusedNamingTheKey) {
  const fs::path dir = fresh_dir("bad");
  const std::map<std::string, std::string> cases = {
      {"--set gate.openin=0.03", "gate.openin: unknown key"},
      {"--set detectors.hydrostatic_after_steps=20",
       "detectors.hydrostatic_after_steps: unknown key: replaced by detectors.hydrostatic_after_time, in seconds"},
      {"--set gate.opening=\\\"wide\\\"", "gate.opening: must be a positive number"},
      {"--set numerics.dx=-0.001", "numerics.dx: must be positive"},
      {"--set gate.opening=0.2", "gate.opening: is not below the water depth"},
      {"--set gate.top=0.12", "gate.top: must be above the water depth"},
      {"--set gate.orifice=true --set gate.orifice_bottom=0.003", "gate.orifice_bottom: the orifice overlaps the bed"},
      {"--set numerics.dx=0.015 --set gate.thickness=0.07", "numerics.dx: too coarse: fewer than 3 particles across the gate opening"},
      {"--set numerics.output_times=[0,0.5]", "numerics.output_times: time 0.5"},
      {"--set method.projection=pcisph", "method.projection: unknown projection 'pcisph'"},
      // c0 = 0 once meant "the default 10 sqrt(2 g H)"; only an absent key does now.
      {"--set method.scheme=weakly_compressible --set wcsph.sound_speed=0", "wcsph.sound_speed: must be positive and at most 10000 (0 given)"},
      {"--set method.scheme=weakly_compressible --set wcsph.sound_speed=-17", "wcsph.sound_speed: must be positive"},
      {"--set method.scheme=weakly_compressible --set wcsph.delta=-0.1", "wcsph.delta: must be at least 0"},
  };
  for (const auto& [args, message] : cases) {
    const Result r = run("run " + scene("gate.json") + " --out " + dir.string() + " " + args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(dir / "steps.csv")) << "a step ran for " << args;
  }
}

// Property: errors inside a scene file name the file, the line and the key;
// a missing schema and a syntax error are refused too.
TEST(CommandLine, SceneFileErrorsNameTheLine) {
  const fs::path dir = fresh_dir("file");
  fs::create_directories(dir);
  const fs::path bad = dir / "bad.json";
  std::ofstream(bad) << "{\n  \"schema\": 1,\n  // a comment\n  \"gate\": {\"opening\": 0.035,\n   \"thikness\": 0.02}\n}\n";
  Result r = run("info " + bad.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("bad.json:5: gate.thikness: unknown key"), std::string::npos) << r.output;
  std::ofstream(bad) << "{\"gate\": {\"opening\": 0.03}}";
  r = run("info " + bad.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("schema: missing"), std::string::npos) << r.output;
  std::ofstream(bad) << "{\"schema\": 1,\n \"gate\": {\"opening\": }}";
  r = run("info " + bad.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("bad.json:2: not valid JSON"), std::string::npos) << r.output;
}

// Property: an output directory that cannot be written is refused with exit 2.
TEST(CommandLine, UnwritableOutputDirectoryIsRefused) {
  const Result r = run("run " + scene("gate.json") + " --out /proc/isph_cannot_write_here");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("cannot create or write"), std::string::npos) << r.output;
}

// Property (end to end): a short coarse gate run writes VTK files that parse
// back (one point per particle, all arrays present), a series file, CSVs with
// the documented columns, the resolved scene and run.json; fluid particles
// left plus removed equal the initial count at every step.
TEST(CommandLine, ShortGateRunWritesValidOutputs) {
  const fs::path dir = fresh_dir("gate");
  const Result r = run("run " + scene("gate.json") + " --out " + dir.string() + kCoarse + " --quiet");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"particles_0000.vtp", "particles_0001.vtp", "particles_0002.vtp", "particles.pvd",
                        "steps.csv", "surface_0002.csv", "scene.json", "run.json"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  const nlohmann::json run_json = nlohmann::json::parse(read(dir / "run.json"));
  EXPECT_EQ(run_json["status"], "completed");
  EXPECT_EQ(run_json["steps"], 20);
  const std::size_t initial = run_json["particles"]["initial"];
  const std::string vtp = read(dir / "particles_0002.vtp");
  EXPECT_NE(vtp.find("NumberOfPoints=\"" + std::to_string(initial) + "\""), std::string::npos);
  for (const char* array : {"Name=\"velocity\"", "Name=\"pressure\"", "Name=\"density\"", "Name=\"kind\"",
                            "Name=\"free_surface\"", "</VTKFile>"}) {
    EXPECT_NE(vtp.find(array), std::string::npos) << array;
  }
  EXPECT_NE(read(dir / "particles.pvd").find("file=\"particles_0002.vtp\""), std::string::npos);
  // The CSV twin of the VTK file: a comment, the header, one row per particle.
  {
    std::istringstream csv(read(dir / "particles_0002.csv"));
    std::string provenance, comment, head, row;
    std::getline(csv, provenance);
    std::getline(csv, comment);
    std::getline(csv, head);
    // The file names what made it: the scene, the resolved scene's hash (the
    // one run.json records), the tool and its version; no path of this machine.
    const std::string hash = nlohmann::json::parse(read(dir / "run.json"))["scene_hash"]["fnv1a64"].get<std::string>();
    EXPECT_EQ(provenance.rfind("# scene gate (gate.json", 0), 0U) << provenance;
    EXPECT_NE(provenance.find(hash), std::string::npos) << provenance << " vs " << hash;
    EXPECT_NE(provenance.find("isph-gate "), std::string::npos) << provenance;
    EXPECT_EQ(provenance.find('/'), std::string::npos) << provenance;
    EXPECT_NE(read(dir / "particles_0002.vtp").find("<!-- " + provenance.substr(2)), std::string::npos);
    EXPECT_EQ(read(dir / "surface_0002.csv").rfind(provenance + "\n", 0), 0U);
    EXPECT_EQ(head, "x,y,vx,vy,p,rho,kind,free_surface");
    std::size_t rows_csv = 0;
    while (std::getline(csv, row)) ++rows_csv;
    EXPECT_EQ(rows_csv, initial);
  }
  const nlohmann::json resolved = nlohmann::json::parse(read(dir / "scene.json"));
  EXPECT_DOUBLE_EQ(resolved["numerics"]["dx"].get<double>(), 0.007);

  std::istringstream steps(read(dir / "steps.csv"));
  std::string header, line;
  std::getline(steps, header);
  EXPECT_EQ(header.rfind("step,t,dt,courant,vmax,fluid_particles,surface_particles,ppe_unknowns,ppe_iterations", 0), 0U);
  const auto column = [&](const std::string& name) {
    std::istringstream h(header);
    int k = 0;
    for (std::string c; std::getline(h, c, ','); ++k) {
      if (c == name) return k;
    }
    return -1;
  };
  const int c_fluid = column("fluid_particles"), c_removed = column("removed_total");
  ASSERT_GE(c_fluid, 0);
  ASSERT_GE(c_removed, 0);
  const std::size_t fluid0 = 21 * 21;  // 0.15 m / 7 mm, squared
  int rows = 0;
  while (std::getline(steps, line)) {
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    EXPECT_EQ(std::stoul(f[static_cast<std::size_t>(c_fluid)]) + std::stoul(f[static_cast<std::size_t>(c_removed)]), fluid0);
    ++rows;
  }
  EXPECT_EQ(rows, 20);
  EXPECT_NE(read(dir / "surface_0002.csv").find("\n# free-surface"), std::string::npos);
}

// Property: the outputs are written at the output times, not at the step
// nearest them, and without changing the steps (io/output.hpp,
// state_within_step): a step of 0.7 ms does not divide the 10 ms between
// outputs, yet the surfaces and particles are "at t = 0.01" and "0.02 s",
// every step is 0.7 ms, the run ends at the first step past the end time,
// and each particle written at 0.01 s lies on the straight line between its
// positions at the two ends of the step that passed 0.01 s (those the run
// writes with the same step, ending at 0.0098 and 0.0105 s: outputs there).
TEST(CommandLine, OutputsAreAtTheirTimesWhenTheStepDoesNotDivideThem) {
  const fs::path dir = fresh_dir("output_times");
  const fs::path ends = fresh_dir("output_times_ends");
  const std::string coarse_07 = kCoarse + " --set numerics.dt=0.0007 --quiet";
  ASSERT_EQ(run("run " + scene("gate.json") + " --out " + dir.string() + coarse_07).code, 0);
  ASSERT_EQ(run("run " + scene("gate.json") + " --out " + ends.string() + coarse_07 +
                " --set numerics.output_times=[0,0.0098,0.0105]").code, 0);
  const auto time_of = [](const std::string& text) {
    const std::size_t at = text.find(" at t = ");
    return at == std::string::npos ? NAN : std::stod(text.substr(at + 8));
  };
  EXPECT_NEAR(time_of(read(dir / "surface_0001.csv")), 0.01, 1e-12);  // printed to 9 digits
  EXPECT_NEAR(time_of(read(dir / "surface_0002.csv")), 0.02, 1e-12);
  EXPECT_NEAR(time_of(read(ends / "surface_0001.csv")), 0.0098, 1e-12);  // step 14 ends there: no interpolation
  std::istringstream steps(read(dir / "steps.csv"));
  std::string line;
  std::getline(steps, line);
  std::size_t rows = 0;
  double t_last = 0;
  while (std::getline(steps, line)) {
    std::istringstream ls(line);
    std::string step, t, dt;
    std::getline(ls, step, ',');
    std::getline(ls, t, ',');
    std::getline(ls, dt, ',');
    t_last = std::stod(t);
    EXPECT_NEAR(std::stod(dt), 0.7e-3, 1e-15) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 29U);  // 29 x 0.7 ms = 20.3 ms, the first step at or past 20 ms
  EXPECT_NEAR(t_last, 0.0203, 1e-12);
  // Positions: rows "x,y,vx,vy,p,rho,kind,free_surface" after two comments and the header.
  const auto positions = [](const std::string& text) {
    std::istringstream csv(text);
    std::string row;
    for (int k = 0; k < 3; ++k) std::getline(csv, row);
    std::vector<std::pair<double, double>> xy;
    while (std::getline(csv, row)) {
      std::istringstream r(row);
      std::string x, y;
      std::getline(r, x, ',');
      std::getline(r, y, ',');
      xy.emplace_back(std::stod(x), std::stod(y));
    }
    return xy;
  };
  const auto mid = positions(read(dir / "particles_0001.csv"));
  const auto a = positions(read(ends / "particles_0001.csv")), b = positions(read(ends / "particles_0002.csv"));
  ASSERT_EQ(mid.size(), a.size());
  ASSERT_EQ(mid.size(), b.size());
  const double theta = (0.01 - 0.0098) / 0.0007;  // 2/7 of the way
  double moved = 0;
  for (std::size_t i = 0; i < mid.size(); ++i) {
    // The CSV prints 9 significant digits: 1e-9 m is its rounding.
    EXPECT_NEAR(mid[i].first, a[i].first + theta * (b[i].first - a[i].first), 2e-9) << i;
    EXPECT_NEAR(mid[i].second, a[i].second + theta * (b[i].second - a[i].second), 2e-9) << i;
    moved = std::max(moved, std::abs(b[i].second - a[i].second));
  }
  EXPECT_GT(moved, 1e-6);  // the step moved particles: the check is not of a state at rest
}

// Property: particles that leave through the outflow are removed and
// counted, and the mass out is reported: a dam break on a short bed.
TEST(CommandLine, OutflowRemovesAndCountsParticles) {
  const fs::path dir = fresh_dir("outflow");
  const Result r = run("run " + scene("dam_break.json") + " --out " + dir.string() +
                       " --set numerics.dx=0.007 --set channel.length=0.05 --set numerics.end_time=0.12"
                       " --set numerics.output_times=[0,0.12] --set output.station_spacing=0.007 --quiet");
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json run_json = nlohmann::json::parse(read(dir / "run.json"));
  const std::size_t removed = run_json["particles"]["removed"];
  EXPECT_GT(removed, 0U);
  const double m = 1000.0 * 0.007 * 0.007;
  EXPECT_NEAR(run_json["particles"]["mass_out_kg_per_m"].get<double>(), m * static_cast<double>(removed), 1e-9);
  // Every step: fluid in the domain + removed so far = the initial fluid.
  std::istringstream steps(read(dir / "steps.csv"));
  std::string line;
  std::getline(steps, line);
  std::size_t fluid_column = 0, removed_column = 0;  // by name: columns may be added
  {
    std::istringstream hs(line);
    std::size_t k = 0;
    for (std::string c; std::getline(hs, c, ','); ++k) {
      if (c == "fluid_particles") fluid_column = k;
      if (c == "removed_total") removed_column = k;
    }
  }
  ASSERT_GT(fluid_column, 0U) << line;
  ASSERT_GT(removed_column, 0U) << line;
  std::size_t last_removed = 0;
  while (std::getline(steps, line)) {
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    const std::size_t fluid = std::stoul(f[fluid_column]), removed_total = std::stoul(f[removed_column]);
    EXPECT_EQ(fluid + removed_total, 21U * 21U) << line;
    last_removed = removed_total;
  }
  EXPECT_EQ(last_removed, removed);
}

// Property: a deliberately unstable run (dt 50 times too large) ends with
// exit code 3 and a named cause, and the outputs written before stay valid.
TEST(CommandLine, UnstableRunFailsWithExitCode3) {
  const fs::path dir = fresh_dir("unstable");
  const Result r = run("run " + scene("gate.json") + " --out " + dir.string() + kCoarse +
                       " --set numerics.dt=0.01 --set numerics.end_time=0.5 --set numerics.output_times=[0,0.5] --quiet");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("run failed: step"), std::string::npos) << r.output;
  EXPECT_NE(read(dir / "particles_0000.vtp").find("</VTKFile>"), std::string::npos);
  const nlohmann::json run_json = nlohmann::json::parse(read(dir / "run.json"));
  EXPECT_EQ(run_json["status"], "failed");
  EXPECT_TRUE(run_json["failure"].is_string());  // named (failure_detectors.hpp)
  EXPECT_FALSE(fs::exists(dir / "particles_0000.vtp.tmp"));
  // The state where the failure was found, to look at, and in the series.
  EXPECT_NE(read(dir / "particles_failed.vtp").find("</VTKFile>"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "particles_failed.csv"));
  EXPECT_NE(read(dir / "particles.pvd").find("particles_failed.vtp"), std::string::npos);
}

// Property: a measured failure detector records its first trip by name and
// lets the run go on (detectors.action = record, the default), or stops it
// with exit 3 and the failure's name in run.json (stop). A density-drift
// limit of 1e-9 trips on the first step of the tank (at dx = 7 mm its
// interior density moves by 2e-7 in that step: 200 times the limit).
TEST(CommandLine, FailureDetectorsRecordOrStopByName) {
  const std::string tank = scene("hydrostatic_tank.json") +
                           " --set numerics.dx=0.007 --set numerics.end_time=0.005 --set numerics.output_times=[0]"
                           " --set detectors.density_drift=1e-9 --set detectors.at_rest=true --quiet";
  const fs::path rec = fresh_dir("detector_record");
  const Result a = run("run " + tank + " --out " + rec.string());
  EXPECT_EQ(a.code, 0) << a.output;
  const nlohmann::json ra = nlohmann::json::parse(read(rec / "run.json"));
  EXPECT_EQ(ra["status"], "completed");
  EXPECT_TRUE(ra["failure"].is_null());
  EXPECT_EQ(ra["detectors"]["first_trip"]["density_drift"]["step"], 1);
  EXPECT_TRUE(ra["detectors"]["first_trip"]["clustering"].is_null());
  std::ifstream steps(rec / "steps.csv");
  std::string header, row;
  std::getline(steps, header);
  std::getline(steps, row);
  std::vector<std::string> names, values;
  {
    std::istringstream h(header), v(row);
    std::string f;
    while (std::getline(h, f, ',')) names.push_back(f);
    while (std::getline(v, f, ',')) values.push_back(f);
  }
  ASSERT_EQ(names.size(), values.size());
  std::map<std::string, std::string> cell;
  for (std::size_t k = 0; k < names.size(); ++k) cell[names[k]] = values[k];
  EXPECT_EQ(cell["trip_density_drift"], "1");
  EXPECT_EQ(cell["trip_clustering"], "0");
  EXPECT_EQ(cell["closest_pair_dx"].substr(0, 4), "0.99");  // the lattice after one step: about 1 dx

  const fs::path stop = fresh_dir("detector_stop");
  const Result b = run("run " + tank + " --set detectors.action=stop --out " + stop.string());
  EXPECT_EQ(b.code, 3) << b.output;
  EXPECT_NE(b.output.find("density_drift"), std::string::npos) << b.output;
  const nlohmann::json rb = nlohmann::json::parse(read(stop / "run.json"));
  EXPECT_EQ(rb["status"], "failed");
  EXPECT_EQ(rb["failure"], "density_drift");
  EXPECT_EQ(rb["steps"], 1);
  EXPECT_EQ(rb["detectors"]["first_trip"]["density_drift"]["step"], 1);
}

// Property: Ctrl-C (SIGINT) writes the current state and exits with 130.
TEST(CommandLine, InterruptWritesTheStateAndExits) {
  const fs::path dir = fresh_dir("interrupt");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string out = dir.string(), sc = scene("gate.json");
    execl(kIsph.c_str(), kIsph.c_str(), "run", sc.c_str(), "--out", out.c_str(), "--quiet", "--set",
          "numerics.end_time=5", "--set", "numerics.output_times=[0]", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until the run is stepping, then interrupt it.
  for (int k = 0; k < 200 && !fs::exists(dir / "particles_0000.vtp"); ++k) usleep(50000);
  usleep(300000);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_NE(read(dir / "particles_interrupted.vtp").find("</VTKFile>"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(read(dir / "run.json"))["status"], "interrupted");
}

}  // namespace
