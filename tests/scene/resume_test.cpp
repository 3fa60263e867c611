// Tests of bit-identical runs and of `isph run --resume` (src/cli/isph.cpp,
// src/scene/checkpoint.hpp), with the binary run as a child process as a
// user runs it: the gate run twice at 1 and at 2 threads gives the same
// files; a gate run stopped by SIGINT, SIGTERM or SIGKILL and resumed gives
// the files of the uninterrupted run; a resume with another scene or binary
// is refused, naming what differs.
//
// "The same files": every output byte for byte, steps.csv but for its
// wall-time columns (t_search .. t_update: measurements), and run.json's
// state_checksum. checkpoint.bin and the rest of run.json hold timings too.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
const fs::path kRoot = ISPH_SOURCE_DIR;
const std::string kIsph = ISPH_BINARY;
const std::string kGate = (kRoot / "reproduce/scenes/gate.json").string();

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("isph_resume_test_" + name);
  fs::remove_all(d);
  return d;
}

// Start `binary run SCENE --out DIR --quiet ARGS...` at `threads` OpenMP
// threads; returns the child's pid.
pid_t start(const std::string& binary, const fs::path& dir, int threads, const std::vector<std::string>& args) {
  std::vector<std::string> argv = {binary, "run", kGate, "--out", dir.string(), "--quiet"};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = fork();
  if (pid == 0) {
    setenv("OMP_NUM_THREADS", std::to_string(threads).c_str(), 1);
    std::vector<char*> c;
    for (auto& a : argv) c.push_back(a.data());
    c.push_back(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, STDERR_FILENO);  // the interrupt's message
    execv(binary.c_str(), c.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

int run(const fs::path& dir, int threads, const std::vector<std::string>& args,
        const std::string& binary = kIsph) {
  return wait_exit(start(binary, dir, threads, args));
}

std::size_t lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::size_t n = 0;
  for (std::string l; std::getline(in, l);) ++n;
  return n;
}

// steps.csv without the wall-time columns (named t_...).
std::string steps_without_timings(const fs::path& dir) {
  std::istringstream in(read(dir / "steps.csv"));
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::size_t k = 0;
    for (std::string c; std::getline(cells, c, ','); ++k) {
      if (keep.size() <= k) keep.push_back(c.rfind("t_", 0) != 0);  // the header sets the mask
      if (keep[k]) out += c + ',';
    }
    out += '\n';
  }
  return out;
}

nlohmann::json run_json(const fs::path& dir) { return nlohmann::json::parse(read(dir / "run.json")); }

// The same run: the same files, each byte for byte but as the header says.
void expect_same_run(const fs::path& a, const fs::path& b, const std::string& what) {
  std::set<std::string> files_a, files_b;
  for (const auto& e : fs::directory_iterator(a)) files_a.insert(e.path().filename().string());
  for (const auto& e : fs::directory_iterator(b)) files_b.insert(e.path().filename().string());
  EXPECT_EQ(files_a, files_b) << what;
  for (const std::string& f : files_a) {
    if (f == "run.json" || f == "checkpoint.bin" || f == "steps.csv" || !files_b.count(f)) continue;
    EXPECT_TRUE(read(a / f) == read(b / f)) << what << ": " << f << " differs";
  }
  EXPECT_EQ(steps_without_timings(a), steps_without_timings(b)) << what;
  const nlohmann::json ja = run_json(a), jb = run_json(b);
  EXPECT_EQ(ja["status"], "completed") << what;
  EXPECT_EQ(jb["status"], "completed") << what;
  EXPECT_EQ(ja["steps"], jb["steps"]) << what;
  EXPECT_EQ(ja["state_checksum"], jb["state_checksum"]) << what;
}

// The gate to 0.1 s (100 steps, a fraction of a second a run), outputs at 0,
// 0.04 and 0.1 s.
const std::vector<std::string> kShortGate = {"--set", "numerics.end_time=0.1", "--set",
                                             "numerics.output_times=[0,0.04,0.1]"};

// Property: the full gate of Table 1 (140 steps), run twice at 1 thread and
// twice at 2 threads, gives the same particles and steps.csv all four times:
// reruns are bit-identical, and so are 1 and 2 threads (the PPE's sums over
// fixed blocks, the fixed-block E_d sums, row-by-row products elsewhere).
TEST(Resume, RerunsAreBitIdenticalAtOneAndTwoThreads) {
  const fs::path one_a = fresh_dir("rerun_1a"), one_b = fresh_dir("rerun_1b");
  const fs::path two_a = fresh_dir("rerun_2a"), two_b = fresh_dir("rerun_2b");
  ASSERT_EQ(run(one_a, 1, {}), 0);
  ASSERT_EQ(run(one_b, 1, {}), 0);
  ASSERT_EQ(run(two_a, 2, {}), 0);
  ASSERT_EQ(run(two_b, 2, {}), 0);
  EXPECT_EQ(run_json(one_a)["steps"], 140);
  EXPECT_EQ(run_json(two_a)["threads"], 2);
  EXPECT_EQ(run_json(one_a)["state_checksum"]["fields"], "x,y,vx,vy,p,rho,m,kind,free_surface");
  expect_same_run(one_a, one_b, "1 thread, twice");
  expect_same_run(two_a, two_b, "2 threads, twice");
  expect_same_run(one_a, two_a, "1 thread against 2");
}

// Property: a run stopped after some steps and resumed ends with the files of
// the uninterrupted run, however it stopped: SIGINT and SIGTERM (exit 130,
// the state of the last step saved), SIGKILL (no chance to save: the
// checkpoint of the output at 0.04 s, and steps.csv's later rows cut). The
// step the signal lands on does not matter: any one must give the same end.
TEST(Resume, StoppedBySignalAndResumedIsBitIdentical) {
  const fs::path reference = fresh_dir("reference");
  ASSERT_EQ(run(reference, 1, kShortGate), 0);
  struct Case {
    int signal;
    std::size_t after_rows;  // steps.csv rows (header included) before the signal
    int exit_code;
  };
  for (const Case c : {Case{SIGINT, 15, 130}, Case{SIGTERM, 50, 130}, Case{SIGKILL, 60, 128 + SIGKILL}}) {
    const std::string what = std::string("stopped by ") + strsignal(c.signal);
    const fs::path dir = fresh_dir("signal_" + std::to_string(c.signal));
    const pid_t pid = start(kIsph, dir, 1, kShortGate);
    for (int k = 0; k < 6000 && lines_of(dir / "steps.csv") < c.after_rows; ++k) usleep(2000);
    kill(pid, c.signal);
    ASSERT_EQ(wait_exit(pid), c.exit_code) << what;
    const std::size_t rows_at_stop = lines_of(dir / "steps.csv") - 1;
    ASSERT_LT(rows_at_stop, 100U) << what << ": the run ended before the signal; nothing was resumed";
    if (c.signal != SIGKILL) {
      const nlohmann::json j = run_json(dir);
      EXPECT_EQ(j["status"], "interrupted") << what;
      EXPECT_EQ(j["checkpoint"]["step"], rows_at_stop) << what << ": the state of the last step";
      EXPECT_TRUE(fs::exists(dir / "particles_interrupted.vtp")) << what;
    }
    ASSERT_EQ(run(dir, 1, {"--resume", kShortGate[0], kShortGate[1], kShortGate[2], kShortGate[3]}), 0) << what;
    EXPECT_EQ(run_json(dir)["resumed_at_steps"].size(), 1U) << what;
    expect_same_run(reference, dir, what);
  }
}

// Property: a resume is refused with exit 2, before any step and with the
// run's files untouched, when the scene differs (naming the key and both
// values), when the binary differs (a copy of it with one byte appended, which
// still runs), or when DIR has no checkpoint. A completed run resumes to the
// same end (exit 0), and a failed run resumes to the same failure (exit 3).
TEST(Resume, AnotherSceneOrBinaryIsRefusedNamingWhatDiffers) {
  const std::vector<std::string> coarse = {"--set", "numerics.dx=0.007", "--set", "gate.opening=0.028",
                                           "--set", "gate.thickness=0.028", "--set", "output.station_spacing=0.007",
                                           "--set", "numerics.end_time=0.02", "--set", "numerics.output_times=[0,0.02]"};
  const fs::path dir = fresh_dir("refuse");
  ASSERT_EQ(run(dir, 1, coarse), 0);
  const std::string steps_before = read(dir / "steps.csv"), checksum = run_json(dir)["state_checksum"].dump();
  // (exit code, what it printed) of a resume of `in`
  const auto resume = [&](const std::vector<std::string>& extra, const std::string& binary,
                          const fs::path& in) {
    std::vector<std::string> args = coarse;
    args.insert(args.end(), extra.begin(), extra.end());
    args.emplace_back("--resume");
    const std::string cmd_out = (fs::temp_directory_path() / "isph_resume_test_refuse.txt").string();
    std::string cmd = binary + " run " + kGate + " --out " + in.string() + " --quiet";
    for (const auto& a : args) cmd += " '" + a + "'";
    const int status = std::system((cmd + " > " + cmd_out + " 2>&1").c_str());
    return std::make_pair(WIFEXITED(status) ? WEXITSTATUS(status) : -1, read(cmd_out));
  };

  auto [code, message] = resume({"--set", "gate.opening=0.03"}, kIsph, dir);
  EXPECT_EQ(code, 2) << message;
  EXPECT_NE(message.find("cannot resume: the scene differs"), std::string::npos) << message;
  EXPECT_NE(message.find("gate.opening: 0.028 in the run, 0.03 now"), std::string::npos) << message;

  const fs::path other_binary = fs::temp_directory_path() / "isph_resume_test_other_binary";
  fs::copy_file(kIsph, other_binary, fs::copy_options::overwrite_existing);
  std::ofstream(other_binary, std::ios::app | std::ios::binary) << '\n';
  std::tie(code, message) = resume({}, other_binary.string(), dir);
  EXPECT_EQ(code, 2) << message;
  EXPECT_NE(message.find("the binary differs"), std::string::npos) << message;
  EXPECT_EQ(read(dir / "steps.csv"), steps_before) << "a refused resume changed steps.csv";

  std::tie(code, message) = resume({}, kIsph, dir);  // a completed run: nothing left to do
  EXPECT_EQ(code, 0) << message;
  EXPECT_EQ(run_json(dir)["state_checksum"].dump(), checksum);
  EXPECT_EQ(read(dir / "steps.csv"), steps_before);

  const fs::path empty = fresh_dir("refuse_empty");
  fs::create_directories(empty);
  std::tie(code, message) = resume({}, kIsph, empty);
  EXPECT_EQ(code, 2) << message;
  EXPECT_NE(message.find("no checkpoint to resume from"), std::string::npos) << message;

  // A failed run (dt 10 times too large) resumes from its last output's
  // checkpoint (t = 0) to the same failure: the steps are deterministic.
  const fs::path failed = fresh_dir("refuse_failed");
  std::vector<std::string> unstable = coarse;
  unstable.insert(unstable.end(), {"--set", "numerics.dt=0.01", "--set", "numerics.end_time=0.5", "--set",
                                   "numerics.output_times=[0,0.5]"});
  ASSERT_EQ(run(failed, 1, unstable), 3);
  const std::string failure = run_json(failed)["message"];
  unstable.emplace_back("--resume");
  EXPECT_EQ(run(failed, 1, unstable), 3);
  EXPECT_EQ(run_json(failed)["message"], failure);
  EXPECT_EQ(run_json(failed)["resumed_at_steps"], nlohmann::json::array({0}));
}

}  // namespace
