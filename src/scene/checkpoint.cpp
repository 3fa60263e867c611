#include "scene/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <type_traits>

#include "scene/run_scene.hpp"

namespace fs = std::filesystem;

namespace isph {

std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t hash) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < n; ++k) {
    hash ^= bytes[k];
    hash *= 0x100000001b3ULL;  // the 64-bit FNV prime
  }
  return hash;
}

namespace {

template <class T>
std::uint64_t hash_array(const std::vector<T>& v, std::uint64_t hash) {
  static_assert(std::is_trivially_copyable_v<T>);
  return fnv1a64(v.data(), v.size() * sizeof(T), hash);
}

}  // namespace

std::uint64_t particle_checksum(const ParticleSet& s) {
  std::uint64_t h = kFnvOffsetBasis;
  for (const auto* field : {&s.x, &s.y, &s.vx, &s.vy, &s.p, &s.rho, &s.m}) h = hash_array(*field, h);
  h = hash_array(s.kind, h);
  return hash_array(s.free_surface, h);
}

std::string hex64(std::uint64_t v) {
  std::ostringstream o;
  o << "0x" << std::hex;
  o.width(16);
  o.fill('0');
  o << v;
  return o.str();
}

std::uint64_t scene_hash(const Scene& scene) {
  const std::string text = scene.nested().dump();
  return fnv1a64(text.data(), text.size());
}

namespace {
// The executable that runs: two builds of different sources with the same
// version and git revision (uncommitted edits, or a build not reconfigured
// since the last commit) differ here.
std::uint64_t hash_of_running_binary() {
  std::ifstream in("/proc/self/exe", std::ios::binary);
  if (!in) return 0;
  std::uint64_t h = kFnvOffsetBasis;
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    h = fnv1a64(buffer.data(), static_cast<std::size_t>(in.gcount()), h);
  }
  return h;
}

}  // namespace

std::uint64_t running_binary_hash() {
  static const std::uint64_t h = hash_of_running_binary();  // once a process
  return h;
}

namespace {

constexpr char kMagic[8] = {'I', 'S', 'P', 'H', 'C', 'K', 'P', 'T'};
constexpr std::uint32_t kFormatVersion = 2;  // 2: the detectors' first trips

using Matrix = PressurePoissonSolver::Matrix;

// Writes the fields of the format table, in order, to a stream, and keeps
// the FNV-1a hash of every byte written: the checkpoint's last field. The
// state is read where it lives and streamed out (at 1e6 particles a copy of
// it and of the encoded bytes held 700 MB more than the run itself).
class Writer {
 public:
  explicit Writer(std::ostream& out) : out_(out) {}
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(&v, sizeof v);
  }
  template <class T>
  void raw(const T* data, std::size_t n) {
    bytes(data, n * sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod<std::uint64_t>(v.size());
    raw(v.data(), v.size());
  }
  void str(const std::string& s) {
    pod(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  void matrix(const Matrix& m) {
    if (!m.isCompressed()) {  // the solver's matrices are; a copy only otherwise
      Matrix c = m;
      c.makeCompressed();
      matrix(c);
      return;
    }
    pod<std::int64_t>(m.rows());
    pod<std::int64_t>(m.cols());
    pod<std::int64_t>(m.nonZeros());
    raw(m.outerIndexPtr(), static_cast<std::size_t>(m.rows()) + 1);
    raw(m.innerIndexPtr(), static_cast<std::size_t>(m.nonZeros()));
    raw(m.valuePtr(), static_cast<std::size_t>(m.nonZeros()));
  }
  /// The checksum of everything written, appended as the last field.
  void finish() {
    const std::uint64_t sum = hash_;
    out_.write(reinterpret_cast<const char*>(&sum), sizeof sum);
  }

 private:
  void bytes(const void* data, std::size_t n) {
    hash_ = fnv1a64(data, n, hash_);
    out_.write(static_cast<const char*>(data), static_cast<std::streamsize>(n));
  }
  std::ostream& out_;
  std::uint64_t hash_ = kFnvOffsetBasis;
};

// Reads them back; every read is bounds-checked, and a failure names the field.
class Reader {
 public:
  Reader(const std::string& bytes, std::size_t end, std::string source)
      : bytes_(bytes), end_(end), source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw SceneError(source_ + ": not a checkpoint this binary can resume from: " + what);
  }
  template <class T>
  T pod(const char* field) {
    T v;
    take(&v, sizeof v, field);
    return v;
  }
  template <class T>
  void raw(T* data, std::size_t n, const char* field) {
    take(data, n * sizeof(T), field);
  }
  template <class T>
  std::vector<T> vec(const char* field) {
    const auto n = pod<std::uint64_t>(field);
    if (n > (end_ - at_) / sizeof(T)) fail(std::string(field) + " is truncated");
    std::vector<T> v(static_cast<std::size_t>(n));
    raw(v.data(), v.size(), field);
    return v;
  }
  std::string str(const char* field) {
    const auto n = pod<std::uint32_t>(field);
    if (n > end_ - at_) fail(std::string(field) + " is truncated");
    std::string s(bytes_, at_, n);
    at_ += n;
    return s;
  }
  Matrix matrix(const char* field) {
    const auto rows = pod<std::int64_t>(field), cols = pod<std::int64_t>(field), nnz = pod<std::int64_t>(field);
    const auto left = static_cast<std::int64_t>(end_ - at_);
    if (rows < 0 || cols < 0 || nnz < 0 || rows > left || nnz > left) fail(std::string(field) + " has impossible sizes");
    Matrix m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    m.resizeNonZeros(static_cast<Eigen::Index>(nnz));
    raw(m.outerIndexPtr(), static_cast<std::size_t>(rows) + 1, field);
    raw(m.innerIndexPtr(), static_cast<std::size_t>(nnz), field);
    raw(m.valuePtr(), static_cast<std::size_t>(nnz), field);
    const int* outer = m.outerIndexPtr();
    const int* inner = m.innerIndexPtr();
    bool ok = outer[0] == 0 && outer[rows] == nnz;
    for (std::int64_t r = 0; r < rows && ok; ++r) ok = outer[r] <= outer[r + 1];
    for (std::int64_t k = 0; k < nnz && ok; ++k) ok = inner[k] >= 0 && inner[k] < cols;
    if (!ok) fail(std::string(field) + " is not a valid compressed matrix");
    return m;
  }
  [[nodiscard]] bool done() const { return at_ == end_; }

 private:
  void take(void* dst, std::size_t n, const char* field) {
    if (n > end_ - at_) fail(std::string(field) + " is truncated");
    std::memcpy(dst, bytes_.data() + at_, n);
    at_ += n;
  }
  const std::string& bytes_;
  std::size_t at_ = 0, end_;
  std::string source_;
};

// The names of the scene keys whose values differ ("numerics.end_time: 0.05 in
// the run, 0.14 now"), from a JSON patch between the two resolved scenes.
std::string scene_differences(const nlohmann::json& recorded, const nlohmann::json& now) {
  std::ostringstream o;
  int listed = 0;
  for (const auto& op : nlohmann::json::diff(recorded, now)) {
    std::string key = op.at("path").get<std::string>().substr(1);
    for (auto& c : key) c = c == '/' ? '.' : c;
    const nlohmann::json::json_pointer where(op.at("path").get<std::string>());
    o << (listed++ > 0 ? "; " : "") << key << ": "
      << (recorded.contains(where) ? recorded.at(where).dump() : "absent") << " in the run, "
      << (now.contains(where) ? now.at(where).dump() : "absent") << " now";
  }
  return o.str();
}

}  // namespace

CheckpointOrigin current_origin(const Scene& scene) {
  return {scene_hash(scene), running_binary_hash(), suite_version(), suite_git_revision()};
}

namespace {
// The state as a copy (SimulationState) or in place (SimulationStateView):
// the same fields under the same names.
template <class State>
void encode(std::ostream& out, const CheckpointOrigin& origin, const RunProgress& progress, const State& state) {
  Writer w(out);
  w.raw(kMagic, sizeof kMagic);
  w.pod(kFormatVersion);
  w.pod(origin.scene_hash);
  w.pod(origin.binary_hash);
  w.str(origin.version);
  w.str(origin.git_revision);
  w.pod<std::uint64_t>(state.steps);
  w.pod<double>(state.time);

  w.pod<std::uint64_t>(progress.next_output);
  w.pod<std::uint64_t>(progress.series.size());
  for (const auto& [t, name] : progress.series) {
    w.pod<double>(t);
    w.str(name);
  }
  w.pod(progress.steps_csv_bytes);
  const PhaseTimings& pt = progress.timings;
  for (const double v : {pt.search, pt.density, pt.ppe_assembly, pt.ppe_solve, pt.update}) w.pod(v);
  w.pod(progress.wall_time);
  w.pod<std::uint64_t>(progress.resumed_at.size());
  for (const std::size_t k : progress.resumed_at) w.pod<std::uint64_t>(k);
  for (const std::uint64_t k : progress.first_trip_step) w.pod(k);
  for (const double v : progress.first_trip_t) w.pod(v);

  w.pod<double>(state.time);
  w.pod<std::uint64_t>(state.steps);
  w.pod<std::uint64_t>(state.removed_total);
  w.pod<double>(state.mass_out);
  const ParticleSet& s = state.particles;
  w.pod<std::uint64_t>(s.size());
  for (const auto* field : {&s.x, &s.y, &s.vx, &s.vy, &s.p, &s.rho, &s.m}) w.raw(field->data(), s.size());
  w.raw(s.kind.data(), s.size());
  w.raw(s.free_surface.data(), s.size());
  const BoundaryMap& map = state.map;
  w.vec(map.mirror);
  w.vec(map.candidate_offset);
  w.vec(map.candidates);
  w.vec(map.solids_m);
  w.pod<double>(map.dx);

  const auto& ppe = state.ppe;
  w.pod<std::int64_t>(ppe.amg_rows);
  w.pod<std::int32_t>(ppe.amg_age);
  w.pod<std::int32_t>(ppe.amg_fresh_iterations);
  w.pod<std::int32_t>(ppe.amg_last_iterations);
  if (ppe.amg_age >= 0) {
    w.pod<std::int64_t>(ppe.hierarchy.fine_rows);
    w.pod<std::uint64_t>(ppe.hierarchy.prolongations.size());
    for (std::size_t l = 0; l < ppe.hierarchy.prolongations.size(); ++l) {
      w.matrix(ppe.hierarchy.prolongations[l]);
      w.matrix(ppe.hierarchy.coarse_operators[l]);
    }
  }
  w.finish();
}
}  // namespace

std::string encode_checkpoint(const CheckpointOrigin& origin, const RunProgress& progress,
                              const SimulationState& state) {
  std::ostringstream out(std::ios::binary);
  encode(out, origin, progress, state);
  return std::move(out).str();
}

void encode_checkpoint(std::ostream& out, const CheckpointOrigin& origin, const RunProgress& progress,
                       const SimulationStateView& state) {
  encode(out, origin, progress, state);
}


Checkpoint decode_checkpoint(const std::string& bytes, const std::string& source) {
  constexpr std::size_t kSum = sizeof(std::uint64_t);
  if (bytes.size() < sizeof kMagic + kSum || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw SceneError(source + ": not an isph checkpoint (no ISPHCKPT header)");
  }
  Reader r(bytes, bytes.size() - kSum, source);
  char magic[sizeof kMagic];
  r.raw(magic, sizeof magic, "magic");
  const auto format = r.pod<std::uint32_t>("format");
  if (format != kFormatVersion) {
    r.fail("format version " + std::to_string(format) + ", this binary reads " + std::to_string(kFormatVersion));
  }
  std::uint64_t recorded_sum;
  std::memcpy(&recorded_sum, bytes.data() + bytes.size() - kSum, kSum);
  if (fnv1a64(bytes.data(), bytes.size() - kSum) != recorded_sum) r.fail("its checksum does not match (corrupt)");

  Checkpoint c;
  c.origin.scene_hash = r.pod<std::uint64_t>("scene hash");
  c.origin.binary_hash = r.pod<std::uint64_t>("binary hash");
  c.origin.version = r.str("version");
  c.origin.git_revision = r.str("git revision");
  const auto header_step = r.pod<std::uint64_t>("step");
  const auto header_time = r.pod<double>("time");

  RunProgress& p = c.progress;
  p.next_output = r.pod<std::uint64_t>("next output");
  p.series.resize(r.pod<std::uint64_t>("pvd entries"));
  for (auto& [t, name] : p.series) {
    t = r.pod<double>("pvd time");
    name = r.str("pvd file");
  }
  p.steps_csv_bytes = r.pod<std::uint64_t>("steps.csv bytes");
  for (double* v : {&p.timings.search, &p.timings.density, &p.timings.ppe_assembly, &p.timings.ppe_solve,
                    &p.timings.update}) {
    *v = r.pod<double>("timings");
  }
  p.wall_time = r.pod<double>("wall time");
  p.resumed_at.resize(r.pod<std::uint64_t>("resumed at"));
  for (auto& k : p.resumed_at) k = r.pod<std::uint64_t>("resumed at");
  for (auto& k : p.first_trip_step) k = r.pod<std::uint64_t>("first trip step");
  for (auto& v : p.first_trip_t) v = r.pod<double>("first trip time");

  SimulationState& st = c.simulation;
  st.time = r.pod<double>("time");
  st.steps = r.pod<std::uint64_t>("steps");
  st.removed_total = r.pod<std::uint64_t>("removed");
  st.mass_out = r.pod<double>("mass out");
  if (st.steps != header_step || st.time != header_time) r.fail("the header's step and time are not the state's");
  ParticleSet& s = st.particles;
  const auto n = r.pod<std::uint64_t>("particle count");
  if (n > bytes.size() / (7 * sizeof(Real))) r.fail("particle count " + std::to_string(n) + " is impossible");
  for (auto* field : {&s.x, &s.y, &s.vx, &s.vy, &s.p, &s.rho, &s.m}) {
    field->resize(n);
    r.raw(field->data(), n, "particle field");
  }
  s.kind.resize(n);
  r.raw(s.kind.data(), n, "particle kind");
  s.free_surface.resize(n);
  r.raw(s.free_surface.data(), n, "free-surface flag");
  BoundaryMap& map = st.map;
  map.mirror = r.vec<Index>("boundary mirror");
  map.candidate_offset = r.vec<Index>("boundary candidate offsets");
  map.candidates = r.vec<Index>("boundary candidates");
  map.solids_m = r.vec<BoundaryMap::Box>("solid boxes");
  map.dx = r.pod<double>("boundary dx");
  bool map_ok = map.mirror.size() == n && map.candidate_offset.size() == n + 1 && map.candidate_offset[0] == 0 &&
                map.candidate_offset[n] == map.candidates.size();
  for (std::size_t i = 0; i < n && map_ok; ++i) {
    map_ok = map.mirror[i] < n && map.candidate_offset[i] <= map.candidate_offset[i + 1];
  }
  for (std::size_t k = 0; k < map.candidates.size() && map_ok; ++k) map_ok = map.candidates[k] < n;
  if (!map_ok) r.fail("the boundary map does not fit the particles");

  PressurePoissonSolver::CarriedState& ppe = st.ppe;
  ppe.amg_rows = static_cast<Eigen::Index>(r.pod<std::int64_t>("amg rows"));
  ppe.amg_age = r.pod<std::int32_t>("amg age");
  ppe.amg_fresh_iterations = r.pod<std::int32_t>("amg fresh iterations");
  ppe.amg_last_iterations = r.pod<std::int32_t>("amg last iterations");
  if (ppe.amg_age >= 0) {
    ppe.hierarchy.fine_rows = static_cast<Eigen::Index>(r.pod<std::int64_t>("hierarchy rows"));
    const auto levels = r.pod<std::uint64_t>("hierarchy levels");
    if (levels > 64) r.fail("hierarchy of " + std::to_string(levels) + " levels");
    for (std::uint64_t l = 0; l < levels; ++l) {
      ppe.hierarchy.prolongations.push_back(r.matrix("prolongation"));
      ppe.hierarchy.coarse_operators.push_back(r.matrix("coarse operator"));
    }
  }
  if (!r.done()) r.fail("bytes left over after the last field");
  return c;
}

Checkpoint checkpoint_to_resume(const fs::path& dir, const Scene& scene) {
  const fs::path file = dir / kCheckpointFile;
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw SceneError(file.string() + ": no checkpoint to resume from (was the run started with this --out?)");
  }
  std::ostringstream content;
  content << in.rdbuf();
  Checkpoint c = decode_checkpoint(content.str(), file.string());

  const CheckpointOrigin now = current_origin(scene);
  std::vector<std::string> differs;
  if (c.origin.scene_hash != now.scene_hash) {
    std::string keys;
    std::ifstream recorded(dir / "scene.json");
    if (recorded) {
      try {
        keys = scene_differences(nlohmann::json::parse(recorded), scene.nested());
      } catch (const nlohmann::json::exception&) {
        keys = "";  // scene.json unreadable: the hashes alone
      }
    }
    differs.push_back("the scene differs (hash " + hex64(now.scene_hash) + ", recorded " +
                      hex64(c.origin.scene_hash) + (keys.empty() ? std::string() : "; " + keys) + ")");
  }
  if (c.origin.version != now.version) {
    differs.push_back("the version differs (" + now.version + ", recorded " + c.origin.version + ")");
  }
  if (c.origin.git_revision != now.git_revision) {
    differs.push_back("the git revision differs (" + now.git_revision + ", recorded " + c.origin.git_revision + ")");
  }
  if (c.origin.binary_hash != now.binary_hash) {
    differs.push_back("the binary differs (hash " + hex64(now.binary_hash) + ", recorded " +
                      hex64(c.origin.binary_hash) + ": rebuilt since the run)");
  }
  if (!differs.empty()) {
    std::string msg = file.string() + ": cannot resume: ";
    for (std::size_t k = 0; k < differs.size(); ++k) msg += (k > 0 ? "; " : "") + differs[k];
    throw SceneError(msg + "; a resumed run is only bit-identical with the same scene and binary");
  }
  return c;
}

}  // namespace isph
