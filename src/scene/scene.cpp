#include "scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "isph/projections/step_workspace.hpp"

namespace isph {

namespace {

using nlohmann::json;

enum class Kind { Number, Positive, Integer, Bool, Text, Numbers };

// The physical range of a number (or of an integer, or of each element of a
// list): lo <= v <= hi, or lo < v when the kind is Positive (lo = 0). Every
// number must be finite as well. The bounds are not tuning: they are where a
// value stops meaning anything for a laboratory-scale free-surface flow of a
// liquid (a density beyond the densest metal, a tank longer than a
// kilometre, gravity of more than 1000 g), so that a slip of the keyboard
// (1e300, -1) is refused by name instead of run.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
};

constexpr double kLongest = 1.0e3;  // m: no laboratory hydraulic structure is longer

struct Key {
  const char* name;
  json value;  // the default
  const char* unit;
  Kind kind;
  const char* meaning;
  Range range = {};
};

// Every key of a scene, in one place: default, unit, meaning, range.
const std::vector<Key>& keys() {
  static const std::vector<Key> table = {
      {"schema", 1, "-", Kind::Integer, "scene format version (required; this reader knows 1)", {1, 1}},
      {"name", "unnamed", "-", Kind::Text, "a short name for the run"},
      {"paper", "", "-", Kind::Text, "the paper artefact the scene regenerates"},
      {"geometry.kind", "gate", "-", Kind::Text, "gate (tank, gate, channel) or tank (closed, open top)"},
      {"geometry.tank_length", 0.15, "m", Kind::Positive, "inner length of the tank (§6.1)", {0, kLongest}},
      {"geometry.depth", 0.15, "m", Kind::Positive, "initial water depth (§6.1)", {0, kLongest}},
      {"geometry.wall_height", 0.35, "m", Kind::Positive, "height of the tank walls", {0, kLongest}},
      {"gate.present", true, "-", Kind::Bool, "false: the gate removed at t = 0 (dry-bed dam break)"},
      {"gate.opening", 0.035, "m", Kind::Positive, "bed to lip (not given by the paper, errata E-14)", {0, kLongest}},
      {"gate.top", 0.35, "m", Kind::Positive, "height of the top of the gate above the bed", {0, kLongest}},
      {"gate.thickness", 0.014, "m", Kind::Positive, "plate thickness (at least 4 dx, E-14)", {0, kLongest}},
      {"gate.orifice", false, "-", Kind::Bool, "true: the plate reaches the bed and has an orifice (Fig. 10)"},
      {"gate.orifice_bottom", 0.055, "m", Kind::Positive, "lower edge of the orifice above the bed (Fig. 10)", {0, kLongest}},
      {"gate.orifice_height", 0.045, "m", Kind::Positive, "height of the orifice (Fig. 10)", {0, kLongest}},
      {"channel.length", 0.3, "m", Kind::Positive, "bed downstream of the gate", {0, kLongest}},
      {"channel.end_wall", false, "-", Kind::Bool, "a vertical wall at the end of the bed (Fig. 5); else an outflow"},
      {"channel.end_wall_height", 0.2, "m", Kind::Positive, "height of that wall", {0, kLongest}},
      {"walls.face", "wall_line", "-", Kind::Text,
       "where a solid's face lies: wall_line (the line of its wall particles, the reproduction's reading) or "
       "half_spacing (half a spacing from them on the water's side: the particles' volumes tile the scene's "
       "dimensions; errata E-25)"},
      {"domain.lay", "reach", "-", Kind::Text,
       "reach: the solids laid only as far as the water can reach by end_time (Ritter's front 2 sqrt(g H), "
       "src/scene/domain_reach.hpp; a particle past it fails the run); scene: as the scene states them"},
      {"walls.no_slip", true, "-", Kind::Bool, "no-slip walls (viscous term sees the walls at rest); false: free slip"},
      // D is a squared speed (of order g H); 1e4 m^2/s^2 is a 100 m/s push.
      {"walls.repulsion_D", 1.0, "m^2/s^2", Kind::Number, "strength D of the repulsive force [Monaghan1994] (E-08)", {0, 1e4}},
      // Beyond 3 dx the force would reach through the wall and dummy rows.
      {"walls.repulsion_r0_over_dx", 0.5, "-", Kind::Positive, "cut-off r0 of the repulsive force, in dx", {0, 3}},
      {"walls.repulsion_from", "wall_lines", "-", Kind::Text,
       "repulsion measured from wall_particles [Monaghan1994] or from wall_lines (the solids' faces: no gap between particles)"},
      {"walls.penetrated", "fail", "-", Kind::Text,
       "a fluid particle found inside a solid: fail the run, or push_out (mirrored back through the nearest face, u.n = 0; E-22)"},
      {"physics.rho0", 1000.0, "kg/m^3", Kind::Positive, "density of water", {0, 1e5}},
      {"physics.mu", 1.0e-3, "Pa s", Kind::Number, "dynamic viscosity", {0, 1e6}},
      {"physics.gravity", -9.81, "m/s^2", Kind::Number, "vertical gravity (negative: down)", {-1e4, 1e4}},
      {"numerics.dx", 0.0035, "m", Kind::Positive, "initial particle spacing (§6.1)", {0, kLongest}},
      {"numerics.h_over_dx", 1.2, "-", Kind::Positive, "smoothing length over dx (§3.3, E-04)", {0.5, 4}},
      // eta regularises 1/r^2 at r = 0: a fraction of h, never h or more.
      {"numerics.eta_over_h", 0.1, "-", Kind::Positive, "eta of Eqs. (6), (27), (28) over h (E-05)", {0, 1}},
      {"numerics.dt", 0.001, "s", Kind::Positive, "time step (fixed), or its cap when cfl_alpha > 0", {0, 1e7}},
      // Above 10 the step is ten kernel radii of free fall: no method is meant to hold.
      {"numerics.courant", 0.0, "-", Kind::Number,
       "0: numerics.dt as given; else dt = C h / sqrt(2 g H) (H = geometry.depth; the stability map's Courant number)",
       {0, 10}},
      {"numerics.cfl_alpha", 0.0, "-", Kind::Number, "0: fixed dt; else dt = min(dt, alpha dx / Vmax) (§3.6)", {0, 1}},
      {"numerics.end_time", 0.14, "s", Kind::Positive, "simulated time to reach", {0, 1e7}},
      {"numerics.output_times", json::array({0.0, 0.04, 0.10, 0.14}), "s", Kind::Numbers,
       "times at which particles and surface profiles are written", {0, 1e7}},
      {"method.scheme", "incompressible", "-", Kind::Text,
       "incompressible (the PPE of §4, the paper's ISPH) or weakly_compressible (equation of state; the WCSPH baseline, "
       "scheme_weakly_compressible.hpp)"},
      {"method.projection", "divergence_free", "-", Kind::Text, "divergence_free (§4.1) or density_invariant (§4.2)"},
      {"method.pressure_laplacian", "shao_lo_2003", "-", Kind::Text, "shao_lo_2003 (Eq. 27) or lee_2008 (Eq. 28)"},
      {"method.density_source", "ataie_ashtiani_shobeyri_2008", "-", Kind::Text,
       "projection 2's source: ataie_ashtiani_shobeyri_2008 (Eq. 20) or shao_lo_2003 (Eq. 19)"},
      {"method.density_correction", "none", "-", Kind::Text,
       "projection 1's source: none (Eq. 25, the paper's) or relaxed (+ 2/3 of Eq. 19, E-13)"},
      {"method.free_surface", "density", "-", Kind::Text, "density (rho <= beta rho0) or position_divergence"},
      {"method.beta", 0.99, "-", Kind::Positive, "free-surface threshold beta (§3.5)", {0, 1}},
      // In 2D div r = 2 inside the fluid: a threshold above it flags everything.
      {"method.position_divergence_threshold", 1.5, "-", Kind::Positive, "div r threshold of position_divergence", {0, 2}},
      {"method.free_surface_pressure", "dirichlet_on_particles", "-", Kind::Text,
       "dirichlet_on_particles (P = 0 on surface particles, §3.5), air_ghost (P = 0 on the air outside) or "
       "air_ghost_extrapolated (P = 0 half a spacing above the surface particles; E-13)"},
      {"method.surface_gradient_factor", 2.0, "-", Kind::Positive, "factor on the pressure gradient at the surface (§3.5)", {0, 10}},
      // Water's real speed of sound is 1480 m/s; a model speed beyond 1e4 m/s
      // only shrinks the step (c0 = 10 sqrt(2 g H) is 17 m/s for the gate).
      // No default number: absent (or null, as the resolved scene writes it)
      // it is 10 sqrt(2 g H), so that a c0 of 0 is refused, not read as "default".
      {"wcsph.sound_speed", nullptr, "m/s", Kind::Positive,
       "weakly_compressible: c0 of the equation of state; absent or null: 10 sqrt(2 g H), H the highest fluid particle "
       "above the lowest at the start",
       {0, 1e4}},
      // 7 is water's; 1 is the linear equation of state; no liquid is stiffer than 20.
      {"wcsph.gamma", 7.0, "-", Kind::Number, "weakly_compressible: Tait exponent gamma of p = B ((rho/rho0)^gamma - 1)", {1, 20}},
      // Monaghan's alpha is of order 0.01-1; beyond 1 the artificial viscosity is the flow.
      {"wcsph.artificial_viscosity", 0.02, "-", Kind::Number,
       "weakly_compressible: alpha of Monaghan's artificial viscosity (0: off)", {0, 1}},
      // 0.1 is Molteni & Colagrossi's; beyond 1 the density diffuses over h in less than one acoustic time h / c0.
      {"wcsph.delta", 0.1, "-", Kind::Number, "weakly_compressible: delta of the density diffusion [MolteniColagrossi2009] (0: off)",
       {0, 1}},
      // Above 1 a sound wave crosses more than h in one step: unstable.
      {"wcsph.acoustic_courant", 0.25, "-", Kind::Positive,
       "weakly_compressible: C_a of the acoustic step limit dt <= C_a h / (c0 + max|v|)", {0, 1}},
      {"shifting.method", "none", "-", Kind::Text,
       "particle shifting after each step (an extension, not the paper's): none, lind_2012 (Fickian, "
       "[Lind2012]) or xu_2009 [Xu2009] (src/isph/projections/particle_shifting.hpp)"},
      // Published A lies in 1-10 (Chrono's default 2, PySPH's up to 10); at 100
      // every shift of a moving flow is at the cap (shifting.max_over_dx).
      {"shifting.lind_A", 2.0, "-", Kind::Number, "lind_2012: A of D = A h |v| dt [Skillen2013, Eq. (13)]", {0, 100}},
      // R weighs the anti-clumping term against 1; Lind's 0.2. Above 1 it rules the shift.
      {"shifting.tensile_R", 0.2, "-", Kind::Number,
       "lind_2012: R of the tensile term (1 + R (W_ij / W(dx))^4) in grad C (0: none)", {0, 1}},
      // Xu gives 0.01-0.1; at 1 a particle at Courant number 1 moves by about its spacing a step.
      {"shifting.xu_C", 0.04, "-", Kind::Number, "xu_2009: C of dr = C U_max dt sum_j (rbar/r_ij)^2 n_ij [Xu2009, Eq. (35)]", {0, 1}},
      // Half a spacing a step would let a particle jump into its neighbour's place.
      {"shifting.max_over_dx", 0.1, "-", Kind::Positive, "largest shift of a particle in one step, in dx", {0, 0.5}},
      {"shifting.correct_velocity", true, "-", Kind::Bool,
       "correct the velocity of a shifted particle by (grad v) . dr [Xu2009, Eq. (34)]"},
      {"solver.krylov", "gmres", "-", Kind::Text,
       "Krylov method of the PPE: bicgstab (two preconditioner applications an iteration) or gmres (one; restarted)"},
      {"solver.gmres_restart", 20, "-", Kind::Integer,
       "gmres: basis vectors kept before a restart (memory: 2 x this many vectors of the unknowns)", {1, 1000}},
      {"solver.preconditioner", "amg", "-", Kind::Text, "Krylov preconditioner: jacobi, ilut (bicgstab only) or amg (smoothed-aggregation multigrid)"},
      {"solver.tolerance", 1e-5, "-", Kind::Positive,
       "relative residual |b - A P| / |b| at which the PPE solve stops (1e-5 moves the gate's surface by 4e-7 m and its "
       "discharge by 5e-8 against 1e-10; errata E-20)",
       {0, 0.1}},  // above 0.1 the pressure is not solved at all
      {"solver.max_iterations", 2000, "-", Kind::Integer, "iteration limit of the PPE solve", {1, 1e7}},
      {"solver.amg_rebuild_steps", 10, "-", Kind::Integer,
       "amg: reuse the multigrid set-up for at most this many steps (sooner if the iterations grow)", {1, 1e6}},
      {"solver.amg_rebuild_growth", 2.0, "-", Kind::Number,
       "amg: set the multigrid up anew once a solve takes more than this many times (and 2 more than) the "
       "iterations of the solve right after the last set-up (1.5 before 2026-12-18: src/isph/pressure/poisson_solver.cpp)",
       {1, 1e6}},
      {"solver.amg_smoother_weight", 1.0, "-", Kind::Number,
       "amg: the weight w of the Jacobi smoother, x += w D^-1 (b - K x), on every level (2/3 before 2026-12-18; "
       "at most 1, which no mode of a diagonally dominant K grows under: src/isph/pressure/ppe_multigrid.hpp)",
       {0.05, 1}},
      {"solver.amg_truncation", 0.1, "-", Kind::Number,
       "amg: drop the prolongation's entries below this fraction of their row's largest, keeping the row's sum "
       "(0 keeps them all; src/isph/pressure/ppe_multigrid.hpp, step 3)",
       {0, 0.99}},
      {"solver.unanchored_groups", "fail", "-", Kind::Text,
       "a group of PPE unknowns with no free-surface anchor (a blob cut off from the surface): fail (stop the run, "
       "naming a particle of it) or atmospheric (its pressure is the air's, P = 0; counted in steps.csv "
       "ppe_atmospheric; errata E-21)"},
      {"run.penetration_limit", 0, "-", Kind::Integer, "fluid particles allowed inside walls before the run fails", {0, 1e9}},
      {"run.outside_limit", 0, "-", Kind::Integer, "fluid particles allowed outside the domain (not through the outflow) before the run fails", {0, 1e9}},
      // 1e-5 of a 1 ms cap is 10 ns: the CFL step of a particle at 170 km/s
      // at dx = 3.5 mm. The runs that blew up shrank their steps to 1e-10 s
      // and went on for thousands of steps (errata E-23).
      {"run.min_step_fraction", 1.0e-5, "-", Kind::Number,
       "a step shorter than this fraction of numerics.dt fails the run as a blow-up (0: no bound)", {0, 1}},
      {"run.max_steps", 10000000, "-", Kind::Integer,
       "largest number of steps a run may take: end_time / dt above it is refused, and a CFL step that shrinks until it is reached fails the run",
       {1, 1e12}},
      {"run.memory_limit_mib", 0.0, "MiB", Kind::Number,
       "largest memory a run may need (isph info's estimate); 0: the machine's available memory less 10 %", {0, 1e9}},
      // The measured failure detectors (src/isph/diagnostics/failure_detectors.hpp).
      {"detectors.action", "record", "-", Kind::Text,
       "record (the first trip of each measured detector goes to run.json, the run goes on) or stop (exit 3)"},
      // Below 1 U even a column at rest released would trip it.
      {"detectors.speed_factor", 5.0, "-", Kind::Positive, "overspeed: Vmax above this times sqrt(2 g H)", {1, 1e3}},
      // A pair closer than 1 dx is not a cluster on a lattice of spacing dx.
      {"detectors.closest_pair", 0.3, "dx", Kind::Positive, "clustering: closest fluid pair below this many dx", {0, 1}},
      {"detectors.density_drift", 0.01, "-", Kind::Positive, "density_drift: interior mean density moved by more than this, relative", {0, 1}},
      {"detectors.at_rest", false, "-", Kind::Bool, "the scene is a tank at rest: the hydrostatic_error detector is on"},
      {"detectors.hydrostatic_error", 0.05, "-", Kind::Positive, "hydrostatic_error: RMS above this fraction of rho0 g H", {0, 10}},
      // In seconds, not steps: a start-up transient lasts fewer seconds at a
      // smaller step (failure_detectors.hpp); 1e7 s is numerics.end_time's bound.
      {"detectors.hydrostatic_after_time", 0.0, "s", Kind::Number,
       "hydrostatic_error trips only after this time (a pressure that starts at zero and builds over the first steps)",
       {0, 1e7}},
      {"detectors.interior_surface", 1, "-", Kind::Integer, "interior_surface: this many surface flags 3 rows inside the water", {1, 1e9}},
      // Beyond half a spacing two jittered particles could swap or meet.
      {"numerics.jitter", 0.0, "dx", Kind::Number,
       "fluid particles moved at t = 0 by a uniform random offset of up to this many dx in x and y", {0, 0.5}},
      {"numerics.seed", 1, "-", Kind::Integer, "seed of the jitter's random numbers", {0, 1e15}},
      // A metre of RMS says nothing about a laboratory flow.
      {"accuracy.surface_rms", 0.0, "m", Kind::Number,
       "what the run is for: the mean surface RMS from the physical flow it may have (isph plan; 0: no target)", {0, 1}},
      // A relative error of 1 is no discharge at all, or twice it.
      {"accuracy.discharge", 0.0, "-", Kind::Number,
       "what the run is for: the relative error |Q - Q_VOF| / Q_VOF its discharge under the gate may have against the "
       "physical flow, Q the mean over the last 0.04 s (isph plan; 0: no target)", {0, 1}},
      {"output.station_spacing", 0.0035, "m", Kind::Positive, "spacing of the free-surface stations (at least dx / 10)", {0, kLongest}},
  };
  return table;
}

// Keys that existed and were replaced: refused like any unknown key, but
// saying what replaced them, so an old scene or sweep file is mended at once.
std::string unknown_key(const std::string& name) {
  if (name == "detectors.hydrostatic_after_steps") {
    return "unknown key: replaced by detectors.hydrostatic_after_time, in seconds (a step count let a small step's "
           "start-up trip the detector)";
  }
  return "unknown key (isph keys lists the known ones)";
}

const Key* find_key(const std::string& name) {
  for (const auto& k : keys()) {
    if (name == k.name) return &k;
  }
  return nullptr;
}

// 1-based line of a dotted key in the scene text (0 if not found): the leaf
// name quoted, after its section's name.
int line_of(const std::string& text, const std::string& key) {
  std::size_t pos = 0;
  std::string rest = key;
  for (std::size_t dot; (dot = rest.find('.')) != std::string::npos; rest = rest.substr(dot + 1)) {
    const auto p = text.find('"' + rest.substr(0, dot) + '"', pos);
    if (p == std::string::npos) return 0;
    pos = p;
  }
  const auto p = text.find('"' + rest + '"', pos);
  if (p == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(p), '\n'));
}

struct Reporter {
  const std::string& text;
  const std::string& source;
  const std::vector<std::string>& overridden;  ///< keys whose value came from --set
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    std::ostringstream msg;
    msg << source;
    const bool from_set = std::find(overridden.begin(), overridden.end(), key) != overridden.end();
    const int line = from_set ? 0 : line_of(text, key);
    if (line > 0) msg << ":" << line;
    msg << ": " << (from_set ? "--set " : "") << key << ": " << problem;
    throw SceneError(msg.str());
  }
};

// Scene keys are two levels deep (section.name); an object nested deeper
// names no key, and is refused before the recursion, which follows the
// input's depth, can overflow the stack (a fuzzed scene nested 50000 deep).
// Likewise a list of lists or objects is no scene value, and is refused
// before nlohmann's copy of it, which recurses as deep as it nests.
constexpr int kMaxNesting = 8;

bool is_nested_list(const json& v) {
  return v.is_array() && std::any_of(v.begin(), v.end(), [](const json& e) { return e.is_structured(); });
}

void flatten(const json& j, const std::string& prefix, json& out, const Reporter& r, int depth = 0) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) {
      if (depth >= kMaxNesting) r.fail(key, "unknown key: nested deeper than any scene key (isph keys lists them)");
      // An empty section names no key; it is harmless only if it is one of ours.
      const bool known_section = std::any_of(keys().begin(), keys().end(), [&](const Key& k) {
        return std::string(k.name).rfind(key + ".", 0) == 0;
      });
      if (it->empty() && !known_section) r.fail(key, "unknown section (isph keys lists the known ones)");
      flatten(*it, key, out, r, depth + 1);
    } else {
      if (is_nested_list(*it)) r.fail(key, "a list of lists or objects: no scene key takes one");
      out[key] = *it;
    }
  }
}

bool has_kind(const json& v, Kind kind) {
  switch (kind) {
    case Kind::Number:
    case Kind::Positive: return v.is_number();
    case Kind::Integer: return v.is_number_integer();
    case Kind::Bool: return v.is_boolean();
    case Kind::Text: return v.is_string();
    case Kind::Numbers:
      return v.is_array() && std::all_of(v.begin(), v.end(), [](const json& e) { return e.is_number(); });
  }
  return false;
}

// A key whose default is null is optional: null (or its absence) says "not
// given", and its meaning says what is used then.
bool is_optional(const Key& k) { return k.value.is_null(); }

// v is a value of key k: of its kind, or null for an optional key.
bool fits(const json& v, const Key& k) { return has_kind(v, k.kind) || (v.is_null() && is_optional(k)); }

const char* kind_name(Kind kind) {
  switch (kind) {
    case Kind::Number: return "a number";
    case Kind::Positive: return "a positive number";
    case Kind::Integer: return "an integer";
    case Kind::Bool: return "true or false";
    case Kind::Text: return "a string";
    case Kind::Numbers: return "a list of numbers";
  }
  return "?";
}

template <class F>
void check_name(const Reporter& r, const std::string& key, const std::string& value, F&& from_name) {
  try {
    (void)from_name(value);
  } catch (const std::invalid_argument& e) {
    r.fail(key, e.what());
  }
}

std::string number_text(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// A number of key k outside its range (or not finite): the problem, or "".
std::string range_problem(const Key& k, double v) {
  if (!std::isfinite(v)) return "must be finite";
  const bool positive = k.kind == Kind::Positive;
  const bool above = positive && k.range.lo <= 0 ? v > 0 : v >= k.range.lo;
  if (above && v <= k.range.hi) return "";
  std::string where = positive && k.range.lo <= 0 ? "must be positive" : "must be at least " + number_text(k.range.lo);
  if (std::isfinite(k.range.hi)) where += " and at most " + number_text(k.range.hi);
  return where + " (" + number_text(v) + " given)";
}

// The lattice nodes a length spans; more than this many across one length
// would overflow the lattice's integer node indices long before memory runs
// out, and no run of this suite needs more than a few thousand.
constexpr double kMostNodesAcross = 1.0e8;

void validate(const Scene& s, const Reporter& r) {
  if (s.values.at("schema").get<double>() != 1) r.fail("schema", "this reader knows schema 1 only");
  for (const auto& k : keys()) {
    const json& v = s.values.at(k.name);
    if (v.is_null()) continue;  // an optional key not given
    if (k.kind == Kind::Number || k.kind == Kind::Positive || k.kind == Kind::Integer) {
      if (const std::string why = range_problem(k, v.get<double>()); !why.empty()) r.fail(k.name, why);
    } else if (k.kind == Kind::Numbers) {
      for (const auto& e : v) {
        if (const std::string why = range_problem(k, e.get<double>()); !why.empty()) r.fail(k.name, why);
      }
    }
  }
  const double dx = s.number("numerics.dx");
  for (const auto& k : keys()) {
    if (std::string(k.unit) != "m" || std::string(k.name) == "numerics.dx" || s.values.at(k.name).is_null()) continue;
    const double across = s.number(k.name) / dx;
    if (across > kMostNodesAcross) {
      r.fail("numerics.dx", number_text(dx) + " m puts " + number_text(across) + " lattice nodes across " + k.name +
                                " = " + number_text(s.number(k.name)) + " m (at most " + number_text(kMostNodesAcross) + ")");
    }
  }
  const double dt = s.number("numerics.dt"), end_time = s.number("numerics.end_time");
  if (dt > end_time) r.fail("numerics.dt", "exceeds numerics.end_time " + number_text(end_time) + " s");
  const double steps = std::ceil(end_time / dt - 1e-9), most = s.number("run.max_steps");
  if (steps > most) {
    r.fail("numerics.end_time", number_text(end_time) + " s at numerics.dt = " + number_text(dt) + " s takes " +
                                    number_text(steps) + " steps, more than run.max_steps = " + number_text(most));
  }
  if (s.number("output.station_spacing") < 0.1 * dx) {
    r.fail("output.station_spacing", "must be at least dx / 10 = " + number_text(0.1 * dx) +
                                         " m (finer stations see the same particles)");
  }
  const std::string kind = s.text("geometry.kind");
  if (kind != "gate" && kind != "tank") r.fail("geometry.kind", "unknown kind '" + kind + "' (known: gate, tank)");
  const double depth = s.number("geometry.depth");

  auto spans = [&](double length) { return std::lround(length / dx); };
  if (spans(depth) < 3) r.fail("numerics.dx", "too coarse: fewer than 3 particles across the water depth");
  if (s.number("geometry.wall_height") < depth) r.fail("geometry.wall_height", "is below the water depth");
  if (kind == "gate" && s.flag("gate.present")) {
    const double top = s.number("gate.top");
    if (top <= depth) r.fail("gate.top", "must be above the water depth");
    if (spans(s.number("gate.thickness")) < 4) {
      r.fail("gate.thickness", "must be at least 4 dx, so that each face has a wall row and 2 dummy rows");
    }
    if (!s.flag("gate.orifice")) {
      const double opening = s.number("gate.opening");
      if (opening >= depth) r.fail("gate.opening", "is not below the water depth " + std::to_string(depth) + " m");
      if (opening >= top) r.fail("gate.opening", "is above the gate top");
      if (spans(opening) < 3) r.fail("numerics.dx", "too coarse: fewer than 3 particles across the gate opening");
    } else {
      const double bottom = s.number("gate.orifice_bottom"), height = s.number("gate.orifice_height");
      if (spans(bottom) < 2) r.fail("gate.orifice_bottom", "the orifice overlaps the bed (its lower edge must be 2 dx above it)");
      if (bottom + height >= top) r.fail("gate.orifice_height", "the orifice reaches the gate top");
      if (spans(height) < 3) r.fail("numerics.dx", "too coarse: fewer than 3 particles across the orifice");
    }
  }
  if (spans(s.number("channel.length")) < 3) r.fail("channel.length", "must span at least 3 dx");
  const double end = s.number("numerics.end_time");
  double previous = -1;
  for (const auto& t : s.values.at("numerics.output_times")) {
    const double v = t.get<double>();
    if (v < 0 || v > end + 1e-12) r.fail("numerics.output_times", "time " + std::to_string(v) + " s is outside [0, end_time]");
    if (v <= previous) r.fail("numerics.output_times", "times must increase");
    previous = v;
  }
  check_name(r, "method.pressure_laplacian", s.text("method.pressure_laplacian"), pressure_laplacian_from_name);
  check_name(r, "method.density_source", s.text("method.density_source"), density_source_from_name);
  check_name(r, "method.density_correction", s.text("method.density_correction"), density_correction_from_name);
  check_name(r, "method.free_surface", s.text("method.free_surface"), free_surface_criterion_from_name);
  check_name(r, "walls.face", s.text("walls.face"), solid_face_from_name);
  check_name(r, "domain.lay", s.text("domain.lay"), domain_lay_from_name);
  check_name(r, "walls.repulsion_from", s.text("walls.repulsion_from"), repulsion_from_name);
  check_name(r, "walls.penetrated", s.text("walls.penetrated"), penetration_response_from_name);
  check_name(r, "method.free_surface_pressure", s.text("method.free_surface_pressure"), free_surface_pressure_from_name);
  check_name(r, "solver.preconditioner", s.text("solver.preconditioner"), ppe_preconditioner_from_name);
  check_name(r, "solver.krylov", s.text("solver.krylov"), ppe_krylov_from_name);
  check_name(r, "solver.unanchored_groups", s.text("solver.unanchored_groups"), unanchored_groups_from_name);
  check_name(r, "detectors.action", s.text("detectors.action"), detector_action_from_name);
  check_name(r, "method.scheme", s.text("method.scheme"), scheme_from_name);
  check_name(r, "shifting.method", s.text("shifting.method"), shifting_method_from_name);
  if (s.text("method.scheme") == "weakly_compressible" && s.text("shifting.method") != "none") {
    r.fail("shifting.method", "is for the incompressible projections; the weakly compressible scheme has none");
  }
  if (s.text("solver.krylov") == "gmres" && s.text("solver.preconditioner") == "ilut") {
    r.fail("solver.krylov", "gmres takes jacobi or amg; ilut is Eigen's own BiCGSTAB (solver.krylov = bicgstab)");
  }
  const std::string projection = s.text("method.projection");
  if (projection != "divergence_free" && projection != "density_invariant") {
    r.fail("method.projection", "unknown projection '" + projection + "' (known: divergence_free, density_invariant)");
  }
}

}  // namespace

nlohmann::json Scene::nested() const {
  json out = json::object();
  for (const auto& k : keys()) {
    json* node = &out;
    std::string rest = k.name;
    for (std::size_t dot; (dot = rest.find('.')) != std::string::npos; rest = rest.substr(dot + 1)) {
      node = &(*node)[rest.substr(0, dot)];
    }
    (*node)[rest] = values.at(k.name);
  }
  return out;
}

Scene parse_scene(const std::string& text, const std::string& source,
                  const std::vector<std::string>& overrides) {
  std::vector<std::string> overridden;
  for (const auto& o : overrides) overridden.push_back(o.substr(0, o.find('=')));
  const Reporter r{text, source, overridden};
  json doc;
  try {
    doc = json::parse(text, nullptr, true, /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    const auto byte = std::min<std::size_t>(e.byte, text.size());
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(byte), '\n');
    throw SceneError(source + ":" + std::to_string(line) + ": not valid JSON: " + e.what());
  } catch (const json::exception& e) {  // e.g. a number too large for a double (1e999)
    throw SceneError(source + ": not a valid scene: " + e.what());
  }
  if (!doc.is_object()) throw SceneError(source + ": a scene is a JSON object");
  json flat = json::object();
  flatten(doc, "", flat, r);
  for (auto it = flat.begin(); it != flat.end(); ++it) {
    const Key* k = find_key(it.key());
    if (k == nullptr) r.fail(it.key(), unknown_key(it.key()));
    if (!fits(*it, *k)) r.fail(it.key(), std::string("must be ") + kind_name(k->kind));
  }
  if (!flat.contains("schema")) throw SceneError(source + ": schema: missing (required; write \"schema\": 1)");
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw SceneError("--set " + o + ": expected key=value");
    const std::string key = o.substr(0, eq), raw = o.substr(eq + 1);
    const Key* k = find_key(key);
    if (k == nullptr) throw SceneError("--set " + key + ": " + unknown_key(key));
    json v;
    try {
      v = json::parse(raw);
    } catch (const json::parse_error&) {
      v = raw;  // a bare word: a string
    } catch (const json::exception& e) {  // a number too large for a double (1e999)
      throw SceneError("--set " + key + ": " + raw + " is not a number a double can hold (" + e.what() + ")");
    }
    if (!fits(v, *k)) throw SceneError("--set " + key + ": must be " + kind_name(k->kind));
    flat[key] = v;
  }
  Scene s;
  s.source = source;
  s.file_text = text;
  s.overridden = overridden;
  for (const auto& k : keys()) s.values[k.name] = flat.contains(k.name) ? flat[k.name] : k.value;
  // A step given as a Courant number on the free-fall speed U = sqrt(2 g H):
  // the resolved scene records the dt it gave, so scene.json reruns the same.
  const json& courant = s.values.at("numerics.courant");
  if (courant.is_number() && courant.get<double>() > 0 && courant.get<double>() <= 10) {
    const json& g = s.values.at("physics.gravity");
    const json& depth = s.values.at("geometry.depth");
    const json& dx = s.values.at("numerics.dx");
    const json& h = s.values.at("numerics.h_over_dx");
    if (g.is_number() && depth.is_number() && dx.is_number() && h.is_number()) {
      const double u = std::sqrt(2 * std::abs(g.get<double>()) * depth.get<double>());
      if (u > 0 && std::isfinite(u)) {
        s.values["numerics.dt"] = courant.get<double>() * h.get<double>() * dx.get<double>() / u;
      }
    }
  }
  validate(s, r);
  return s;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw SceneError(path + ": cannot read the scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scene(ss.str(), path, overrides);
}

std::vector<SceneKey> scene_keys() {
  std::vector<SceneKey> out;
  for (const auto& k : keys()) {
    const std::string name = k.name;
    const bool free_text = name == "name" || name == "paper";
    const char* kind = k.kind == Kind::Number     ? "number"
                       : k.kind == Kind::Positive ? "positive"
                       : k.kind == Kind::Integer  ? "integer"
                       : k.kind == Kind::Bool     ? "bool"
                       : k.kind == Kind::Numbers  ? "numbers"
                       : free_text                ? "free_text"
                                                  : "text";
    out.push_back({name, kind, k.value, k.range.lo, k.range.hi});
  }
  return out;
}

std::string scene_key_table() {
  std::ostringstream out;
  for (const auto& k : keys()) {
    out << k.name << " = " << k.value.dump() << " [" << k.unit << "]";
    if (k.kind == Kind::Positive || std::isfinite(k.range.lo) || std::isfinite(k.range.hi)) {
      const bool open = k.kind == Kind::Positive && k.range.lo <= 0;
      out << (open ? " in (" : " in [") << (open ? 0.0 : k.range.lo) << ", " << k.range.hi << "]";
    }
    out << "\n    " << k.meaning << "\n";
  }
  return out.str();
}

double run_memory_mib(double particles) {
  // Peak resident memory measured with /usr/bin/time -v, the tank at rest to
  // four steps with outputs at the first and the last (the defaults: GMRES +
  // multigrid; particles, neighbour list, PPE matrix and hierarchy, Krylov
  // basis, the checkpoint and outputs streamed to disk): 912 and 890 bytes
  // a particle at 1.14e5 and 1.01e6 particles on one thread, 917 and 912 on
  // two. (Before the multigrid's prolongation was truncated, 989 and 981 at
  // one thread, 996 and 1005 at two; before that 1264 and 1225 at one: the
  // GMRES kept its preconditioned directions, the multigrid R = P^T and
  // R K, the neighbour list twice its pairs' room and, at two threads, a
  // malloc arena a thread. Before the outputs were streamed, 2180 at 1e5.)
  // Plus the pairs' F_ij the divergence-free projection keeps from the PPE
  // source for the PPE rows and the pressure gradient, at most
  // StepWorkspace::kPairFMaxBytes: measured 151 bytes a particle on the tank
  // at 3.7e4 particles (43.9 MB against 38.4), none at 1e6, over the budget.
  const double pair_F = std::min(160.0 * particles, static_cast<double>(StepWorkspace::kPairFMaxBytes));
  return (917.0 * particles + pair_F + 8.0 * 1024.0 * 1024.0) / (1024.0 * 1024.0);
}

double memory_limit_mib(const Scene& scene) {
  if (scene.number("run.memory_limit_mib") > 0) return scene.number("run.memory_limit_mib");
  std::ifstream in("/proc/meminfo");
  for (std::string line; std::getline(in, line);) {  // "MemAvailable:   23456789 kB"
    if (line.rfind("MemAvailable:", 0) == 0) return 0.9 * std::stod(line.substr(13)) / 1024.0;
  }
  return std::numeric_limits<double>::infinity();  // not Linux: no guard but the others
}

ResourceEstimate estimate_resources(const SceneSetup& setup) {
  ResourceEstimate e;
  e.particles = particle_count_bound(setup.geometry);
  e.mebibytes = run_memory_mib(e.particles);
  double dt = setup.params.time.dt_fixed;
  if (setup.params.scheme == Scheme::WeaklyCompressible) {  // the acoustic limit at rest
    dt = std::min(dt, setup.params.wcsph.acoustic_courant * setup.params.h() / wcsph_sound_speed_estimate(setup));
  }
  e.steps = std::ceil(setup.end_time / dt - 1e-9);
  return e;
}

double wcsph_sound_speed_estimate(const SceneSetup& setup) {
  const WcsphParameters& w = setup.params.wcsph;
  if (w.sound_speed) return *w.sound_speed;
  // The water boxes are lattice nodes: their height is the highest fluid
  // particle above the lowest (for one box, as every shipped scene has).
  double height = 0;
  for (const auto& box : setup.geometry.water) height = std::max(height, (box.b1 - box.b0) * setup.geometry.dx);
  return default_sound_speed(setup.params.fluid.g.y, height);
}

SceneSetup build_setup(const Scene& s) {
  SceneSetup out;
  IsphParameters& p = out.params;
  p.fluid.rho0 = s.number("physics.rho0");
  p.fluid.mu = s.number("physics.mu");
  p.fluid.g = {0.0, s.number("physics.gravity")};
  p.dx = s.number("numerics.dx");
  p.h_over_dx = s.number("numerics.h_over_dx");
  p.eta_over_h = s.number("numerics.eta_over_h");
  p.scheme = scheme_from_name(s.text("method.scheme"));
  if (!s.values.at("wcsph.sound_speed").is_null()) p.wcsph.sound_speed = s.number("wcsph.sound_speed");
  p.wcsph.gamma = s.number("wcsph.gamma");
  p.wcsph.artificial_viscosity = s.number("wcsph.artificial_viscosity");
  p.wcsph.delta = s.number("wcsph.delta");
  p.wcsph.acoustic_courant = s.number("wcsph.acoustic_courant");
  p.projection = s.text("method.projection");
  p.density_source = density_source_from_name(s.text("method.density_source"));
  p.density_correction = density_correction_from_name(s.text("method.density_correction"));
  p.ppe.laplacian = pressure_laplacian_from_name(s.text("method.pressure_laplacian"));
  p.ppe.preconditioner = ppe_preconditioner_from_name(s.text("solver.preconditioner"));
  p.ppe.krylov = ppe_krylov_from_name(s.text("solver.krylov"));
  p.ppe.gmres_restart = s.values.at("solver.gmres_restart").get<int>();
  p.ppe.tolerance = s.number("solver.tolerance");
  p.ppe.max_iterations = s.values.at("solver.max_iterations").get<int>();
  p.ppe.amg_rebuild_steps = s.values.at("solver.amg_rebuild_steps").get<int>();
  p.ppe.amg_rebuild_growth = s.number("solver.amg_rebuild_growth");
  p.ppe.amg_truncation = s.number("solver.amg_truncation");
  p.ppe.amg_smoother_weight = s.number("solver.amg_smoother_weight");
  p.ppe.unanchored_groups = unanchored_groups_from_name(s.text("solver.unanchored_groups"));
  p.free_surface.criterion = free_surface_criterion_from_name(s.text("method.free_surface"));
  p.free_surface.beta = s.number("method.beta");
  p.free_surface.position_divergence_threshold = s.number("method.position_divergence_threshold");
  p.surface_gradient_factor = s.number("method.surface_gradient_factor");
  p.ppe.free_surface_pressure = free_surface_pressure_from_name(s.text("method.free_surface_pressure"));
  p.shifting.method = shifting_method_from_name(s.text("shifting.method"));
  p.shifting.lind_A = s.number("shifting.lind_A");
  p.shifting.tensile_R = s.number("shifting.tensile_R");
  p.shifting.xu_C = s.number("shifting.xu_C");
  p.shifting.max_over_dx = s.number("shifting.max_over_dx");
  p.shifting.correct_velocity = s.flag("shifting.correct_velocity");
  p.no_slip = s.flag("walls.no_slip");
  p.repulsion.D = s.number("walls.repulsion_D");
  p.repulsion.r0_over_dx = s.number("walls.repulsion_r0_over_dx");
  p.repulsion.from = repulsion_from_name(s.text("walls.repulsion_from"));
  p.penetrated = penetration_response_from_name(s.text("walls.penetrated"));
  p.time.dt_fixed = s.number("numerics.dt");
  p.time.dt_max = s.number("numerics.dt");
  p.time.alpha = s.number("numerics.cfl_alpha");
  p.time.adaptive = p.time.alpha > 0;
  p.penetration_limit = s.values.at("run.penetration_limit").get<std::size_t>();
  p.outside_limit = s.values.at("run.outside_limit").get<std::size_t>();
  p.min_step = s.number("run.min_step_fraction") * s.number("numerics.dt");
  p.detectors.action = detector_action_from_name(s.text("detectors.action"));
  p.detectors.depth = s.number("geometry.depth");
  p.detectors.speed_factor = s.number("detectors.speed_factor");
  p.detectors.closest_pair = s.number("detectors.closest_pair");
  p.detectors.density_drift = s.number("detectors.density_drift");
  p.detectors.at_rest = s.flag("detectors.at_rest");
  p.detectors.hydrostatic_error = s.number("detectors.hydrostatic_error");
  p.detectors.hydrostatic_after_time = s.number("detectors.hydrostatic_after_time");
  p.detectors.surface_flags_used = s.text("method.scheme") != "weakly_compressible";
  p.detectors.interior_surface = s.values.at("detectors.interior_surface").get<std::size_t>();
  out.jitter = s.number("numerics.jitter");
  out.seed = s.values.at("numerics.seed").get<std::uint64_t>();
  out.end_time = s.number("numerics.end_time");
  for (const auto& t : s.values.at("numerics.output_times")) out.output_times.push_back(t.get<double>());

  out.is_gate = s.text("geometry.kind") == "gate";
  const SolidFace face = solid_face_from_name(s.text("walls.face"));
  // domain.lay = reach (domain_reach.hpp): the solids only as far as the water can go by end_time.
  const bool by_reach = domain_lay_from_name(s.text("domain.lay")) == DomainLay::Reach;
  const Real support = 2 * p.h();  // the cubic spline's support radius
  if (out.is_gate) {
    GateDimensions& d = out.gate;
    d.tank_length = s.number("geometry.tank_length");
    d.depth = s.number("geometry.depth");
    d.wall_height = s.number("geometry.wall_height");
    d.gate = s.flag("gate.present");
    d.gate_top = s.number("gate.top");
    d.opening = s.number("gate.opening");
    d.gate_thickness = s.number("gate.thickness");
    d.orifice = s.flag("gate.orifice");
    d.orifice_bottom = s.number("gate.orifice_bottom");
    d.orifice_height = s.number("gate.orifice_height");
    d.downstream_length = s.number("channel.length");
    d.end_wall = s.flag("channel.end_wall");
    d.end_wall_height = s.number("channel.end_wall_height");
    d.face = face;
    if (by_reach) {
      out.reach = lay_gate_by_reach(d, p.dx, support, p.fluid.g.y, out.end_time);
    }
    try {
      out.geometry = gate_geometry(d, p.dx);
    } catch (const std::invalid_argument& e) {
      throw SceneError(s.source + ": " + e.what());
    }
    out.stations = gate_stations(d, p.dx);
    if (d.gate) out.solid_x_ranges.emplace_back(out.stations.gate_upstream, out.stations.gate_downstream);
    // No end wall: the bed ends in an outflow; particles past it are removed.
    if (!d.end_wall) p.outflow_x = out.stations.bed_end + 2 * p.dx;
  } else {
    Real wall_height = s.number("geometry.wall_height");
    if (by_reach) {
      out.reach = lay_tank_by_reach(s.number("geometry.depth"), wall_height, p.dx, face, support, p.fluid.g.y,
                                    out.end_time);
    }
    out.geometry = tank_geometry(s.number("geometry.tank_length"), s.number("geometry.depth"), wall_height, p.dx,
                                 face);
    out.stations.bed_end = out.geometry.origin.x + (out.geometry.flow.a1 + 1) * p.dx;
  }
  p.reach_x = out.reach.x;
  p.reach_y = out.reach.y;
  const double limit = memory_limit_mib(s);
  const ResourceEstimate need = estimate_resources(out);
  if (need.mebibytes > limit) {
    const Reporter r{s.file_text, s.source, s.overridden};
    r.fail("numerics.dx", number_text(p.dx) + " m lays about " + number_text(need.particles) +
                              " particles, which need about " + number_text(need.mebibytes) +
                              " MiB; run.memory_limit_mib allows " + number_text(limit) +
                              " MiB (0: the available memory less 10 %)");
  }
  return out;
}

}  // namespace isph
