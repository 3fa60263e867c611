/**
# Figs. 4-10 and Tables 1-2: the flows of §6

Every number here is computed from the files a run wrote (`run_scene`:
particles_NNNN.csv, surface_NNNN.csv, steps.csv, run.json) and from the
committed VOF references (verification/vof/reference, made by interFoam,
verification/vof/run_vof.sh); the CSV files the figures are drawn from are written beside them.

The gate run writes every 0.01 s, so that the jet speed (Fig. 6) is a curve
in time; Fig. 4, Fig. 7 and Table 2 take the paper's times from it.
*/
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <numeric>
#include <sstream>
#include <utility>

#include "isph/diagnostics/flow_diagnostics.hpp"
#include "reproduce.hpp"

namespace isph::reproduce {
namespace {

constexpr double kGravity = 9.81;
const std::vector<std::string> kGateEvery10ms = {"numerics.output_times=[0,0.01,0.02,0.03,0.04,0.05,0.06,0.07,"
                                                 "0.08,0.09,0.10,0.11,0.12,0.13,0.14]"};

const Run& gate_run(Context& ctx) { return ctx.run("gate", "gate.json", kGateEvery10ms); }

// The gate with the free-surface pressure imposed on the air outside the
// surface particles, without the doubled gradient (errata E-13): not the
// paper's method, shown beside it where it changes the answer.
const Run& gate_air_ghost_run(Context& ctx) {
  return ctx.run("gate_air_ghost", "gate.json",
                 {kGateEvery10ms[0], "method.free_surface_pressure=air_ghost", "method.surface_gradient_factor=1"});
}

// The gate in the configuration that holds the tank at rest for 1 s
// (verification/hydrostatic_tank.cpp --configuration ghost, errata E-13):
// P = 0 half a spacing above the surface particles by extrapolated air
// ghosts, and projection 1 with the relaxed density term; not the paper's,
// shown beside it.
const Run& gate_ghost_run(Context& ctx) {
  return ctx.run("gate_ghost", "gate.json",
                 {kGateEvery10ms[0], "method.free_surface_pressure=air_ghost_extrapolated",
                  "method.surface_gradient_factor=1", "method.density_correction=relaxed"});
}

// Index of the output at time t (to half a step), or throw naming the run.
std::size_t output_at(const Run& r, double t) {
  for (std::size_t k = 0; k < r.output_times.size(); ++k) {
    if (std::abs(r.output_times[k] - t) < 5e-4) return k;
  }
  throw std::runtime_error("run " + r.name + " has no output at t = " + std::to_string(t) + " s (it stopped at " +
                           std::to_string(r.outcome.simulated_time) + " s)");
}

bool has_output(const Run& r, double t) {
  return std::any_of(r.output_times.begin(), r.output_times.end(), [&](double u) { return std::abs(u - t) < 5e-4; });
}

std::string time_tag(double t) {
  char b[16];
  std::snprintf(b, sizeof b, "%.2f", t);
  return b;
}

// The VOF surface at time t (file names as the extractor wrote them).
fs::path vof_surface(const Context& ctx, const std::string& scene, const std::string& cell, double t) {
  char b[32];
  std::snprintf(b, sizeof b, "surface_t%g.csv", t);
  return ctx.vof / (scene + "_" + cell) / b;
}

double scene_number(const Run& r, const char* group, const char* key) {
  return r.run_json["scene"][group][key].get<double>();
}

// The solids of a run's scene (plates, end wall) as boxes, for the figures.
void write_solids(const Run& r, const fs::path& to) {
  const std::vector<std::string> overrides = r.run_json["overrides"].get<std::vector<std::string>>();
  const PreparedScene p = prepare_scene(r.run_json["scene_file"].get<std::string>(), overrides);
  std::vector<std::vector<double>> rows;
  for (const auto& b : p.map.solids_m) {
    if (b.y1 <= 0) continue;  // the bed is the axis of the figure
    rows.push_back({b.x0, b.y0, b.x1, b.y1});
  }
  write_csv(to, "solids inside the flow (wall-particle lines): x0,y0,x1,y1", {"x0", "y0", "x1", "y1"}, rows);
}

void copy_surface(const fs::path& from, const fs::path& to) {
  const SurfaceProfile s = read_surface_csv(from.string());
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    // A gap in the stations is a plate: break the line there.
    if (k >= 2 && s.x[k] - s.x[k - 1] > 2 * (s.x[1] - s.x[0])) rows.push_back({0.5 * (s.x[k] + s.x[k - 1]), NAN});
    rows.push_back({s.x[k], s.y[k]});
  }
  write_csv(to, "free-surface profile, from " + from.string() + " (a nan row where a plate is)", {"x", "y"}, rows);
}

void write_fluid(const Fluid& f, const fs::path& to, const std::string& comment) {
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < f.x.size(); ++i) {
    rows.push_back({f.x[i], f.y[i], f.vx[i], f.vy[i], std::hypot(f.vx[i], f.vy[i]), f.p[i]});
  }
  write_csv(to, comment, {"x", "y", "vx", "vy", "speed", "p"}, rows);
}

// ------------------------------------------------------------ Fig. 4, Table 2

void fig4(Context& ctx) {
  const Run& r = gate_run(ctx);
  const fs::path dir = ctx.target_dir("fig4");
  for (const double t : {0.0, 0.04, 0.10, 0.14}) {
    if (!has_output(r, t)) continue;
    const std::size_t k = output_at(r, t);
    copy_surface(r.surface_csv(k), dir / ("isph_" + time_tag(t) + ".csv"));
    copy_surface(vof_surface(ctx, "gate", "1.25mm", t), dir / ("vof_" + time_tag(t) + ".csv"));
    write_fluid(fluid_of(r.particles_csv(k)), dir / ("fluid_" + time_tag(t) + ".csv"), "fluid particles");
  }
  write_solids(r, dir / "solids.csv");
  const SurfaceProfile a = read_surface_csv(r.surface_csv(output_at(r, 0.0)).string());
  const SurfaceProfile b = read_surface_csv(vof_surface(ctx, "gate", "1.25mm", 0.0).string());
  ctx.book->record("fig4", "rms_t0", profile_rms_difference(a, b));
  // How far the front has run past the gate at the end (the VOF front is in Fig. 4).
  const Table steps = read_csv(r.dir / "steps.csv");
  ctx.book->record("fig4", "front_past_gate_0.14",
                   steps["front_x"].back() - scene_number(r, "geometry", "tank_length"));
}

void table2(Context& ctx) {
  const Run& r = gate_run(ctx);
  std::vector<std::vector<double>> rows;
  const double paper[] = {0.0037, 0.0039, 0.0047};
  int k = 0;
  for (const double t : {0.04, 0.10, 0.14}) {
    double rms = NAN, mesh = NAN;
    if (has_output(r, t)) {
      const SurfaceProfile isph = read_surface_csv(r.surface_csv(output_at(r, t)).string());
      rms = profile_rms_difference(isph, read_surface_csv(vof_surface(ctx, "gate", "1.25mm", t).string()));
    }
    mesh = profile_rms_difference(read_surface_csv(vof_surface(ctx, "gate", "2.5mm", t).string()),
                                  read_surface_csv(vof_surface(ctx, "gate", "1.25mm", t).string()));
    ctx.book->record("table2", "rms_" + time_tag(t), rms);
    const Run& ghost = gate_air_ghost_run(ctx);
    if (has_output(ghost, t)) {
      ctx.book->record("table2", "rms_air_ghost_" + time_tag(t),
                       profile_rms_difference(read_surface_csv(ghost.surface_csv(output_at(ghost, t)).string()),
                                              read_surface_csv(vof_surface(ctx, "gate", "1.25mm", t).string())));
    }
    const Run& extrapolated = gate_ghost_run(ctx);
    if (has_output(extrapolated, t)) {
      ctx.book->record("table2", "rms_ghost_" + time_tag(t),
                       profile_rms_difference(
                           read_surface_csv(extrapolated.surface_csv(output_at(extrapolated, t)).string()),
                           read_surface_csv(vof_surface(ctx, "gate", "1.25mm", t).string())));
    }
    ctx.book->record("table2", "vof_mesh_" + time_tag(t), mesh);
    rows.push_back({t, paper[k++], rms, mesh});
  }
  write_csv(ctx.target_dir("table2") / "table2.csv",
            "surface RMS ISPH - VOF (1.25 mm), paper Table 2, and VOF 2.5 mm - 1.25 mm",
            {"t", "paper", "ours", "vof_mesh"}, rows);
}

// ------------------------------------------------------------ Table 1

void table1(Context& ctx) {
  const Run& r = gate_run(ctx);
  const auto& j = r.run_json;
  const double n = j["particles"]["initial"].get<double>();
  const double steps = j["steps"].get<double>(), wall = j["wall_time_s"].get<double>();
  const double per = wall / (n * steps) * 1e6, paper_per = 568.83 / (2276.0 * 170.0) * 1e6;
  ctx.book->record("table1", "points_all", n);
  ctx.book->record("table1", "points_fluid", j["particles"]["fluid"].get<double>());
  ctx.book->record("table1", "steps", steps);
  ctx.book->record("table1", "wall_time_s", wall);
  ctx.book->record("table1", "us_per_particle_step", per);
  ctx.book->record("table1", "speedup_per_particle_step", paper_per / per);
  const auto& tm = j["timings_s"];
  const double total = tm["search"].get<double>() + tm["density"].get<double>() + tm["ppe_assembly"].get<double>() +
                       tm["ppe_solve"].get<double>() + tm["update"].get<double>();
  ctx.book->record("table1", "ppe_solve_share", tm["ppe_solve"].get<double>() / total);
  write_csv(ctx.target_dir("table1") / "table1.csv", "computing cost of the gate run; paper: 2276 points, 170 steps, 568.83 s",
            {"points", "steps", "wall_s", "us_per_particle_step", "threads"},
            {{n, steps, wall, per, j["threads"].get<double>()}});
  std::ostringstream o;
  o << "Run on " << j["threads"].get<int>() << " OpenMP threads; phases: search " << tm["search"].get<double>()
    << " s, density " << tm["density"].get<double>() << " s, PPE assembly " << tm["ppe_assembly"].get<double>()
    << " s, PPE solve " << tm["ppe_solve"].get<double>() << " s, update " << tm["update"].get<double>() << " s.";
  ctx.book->remark("table1", o.str());
}

// ------------------------------------------------------------ Fig. 6

void fig6(Context& ctx) {
  const Run& r = gate_run(ctx);
  const fs::path dir = ctx.target_dir("fig6");
  write_solids(r, dir / "solids.csv");
  const double L = scene_number(r, "geometry", "tank_length"), a = scene_number(r, "gate", "opening");
  const double dx = scene_number(r, "numerics", "dx");
  const double x_down = gate_downstream_face(L, scene_number(r, "gate", "thickness"), dx);
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < r.output_times.size(); ++k) {
    const double t = r.output_times[k];
    const Fluid f = fluid_of(r.particles_csv(k));
    for (const double tf : {0.0, 0.04, 0.10, 0.14}) {
      if (std::abs(t - tf) < 5e-4) write_fluid(f, dir / ("vectors_" + time_tag(t) + ".csv"), "fluid particles, velocity");
    }
    if (t < 0.005) continue;
    const double H = upstream_level(read_surface_csv(r.surface_csv(k).string()), L);
    // The jet just past the lip: fluid below the opening within one opening downstream.
    const JetReading jet = jet_reading(f, H, x_down, a);
    const double ratio = jet.ratio;
    rows.push_back({t, H, jet.speed, jet.bernoulli, ratio, static_cast<double>(jet.particles)});
    for (const double tf : {0.04, 0.10, 0.14}) {
      if (std::abs(t - tf) < 5e-4) ctx.book->record("fig6", "jet_ratio_" + time_tag(t), ratio);
    }
  }
  write_csv(dir / "jet.csv",
            "jet just past the lip: mean speed against the mean of sqrt(2 g (H - y)), H the mean level of the "
            "upstream half of the tank",
            {"t", "level", "speed", "bernoulli", "ratio", "particles"}, rows);
}

// ------------------------------------------------------------ Fig. 7

// RMS of P - rho g (y_top - y) over the fluid in a vertical band at x,
// relative to rho g H0; y_top the highest particle of the band (the
// Dirichlet row, as in verification/hydrostatic_tank.cpp).
double vertical_deviation(const Fluid& f, double x, double dx, double rho0, double H0, const fs::path& csv) {
  std::vector<std::size_t> band;
  double top = -HUGE_VAL;
  for (std::size_t i = 0; i < f.x.size(); ++i) {
    if (std::abs(f.x[i] - x) <= 0.5 * dx) {
      band.push_back(i);
      top = std::max(top, f.y[i]);
    }
  }
  double sum2 = 0;
  std::vector<std::vector<double>> rows;
  for (const std::size_t i : band) {
    const double ph = rho0 * kGravity * (top - f.y[i]);
    sum2 += (f.p[i] - ph) * (f.p[i] - ph);
    rows.push_back({f.y[i], f.p[i], ph});
  }
  std::sort(rows.begin(), rows.end());
  write_csv(csv, "pressure on a vertical against hydrostatic below its top particle", {"y", "p", "p_hydrostatic"}, rows);
  return band.empty() ? NAN : std::sqrt(sum2 / static_cast<double>(band.size())) / (rho0 * kGravity * H0);
}

// The slope of P along the vertical band, -dP/dy / (rho0 g): 1 for a
// hydrostatic column, 1 + a_y / g when the column accelerates.
double vertical_slope(const Fluid& f, double x, double dx, double rho0) {
  double sy = 0, sp = 0, syy = 0, syp = 0;
  int n = 0;
  for (std::size_t i = 0; i < f.x.size(); ++i) {
    if (std::abs(f.x[i] - x) > 0.5 * dx) continue;
    sy += f.y[i];
    sp += f.p[i];
    syy += f.y[i] * f.y[i];
    syp += f.y[i] * f.p[i];
    ++n;
  }
  if (n < 3) return NAN;
  const double slope = (n * syp - sy * sp) / (n * syy - sy * sy);
  return -slope / (rho0 * kGravity);
}

void fig7(Context& ctx) {
  const Run& r = gate_run(ctx);
  const fs::path dir = ctx.target_dir("fig7");
  write_solids(r, dir / "solids.csv");
  const double L = scene_number(r, "geometry", "tank_length"), H0 = scene_number(r, "geometry", "depth");
  const double dx = scene_number(r, "numerics", "dx"), rho0 = r.run_json["scene"]["physics"]["rho0"].get<double>();
  // No pressure has been solved at t = 0 (the state is laid with P = 0): the
  // first panel shows the first output after it, t = 0.01 s.
  for (const double t : {0.01, 0.04, 0.10, 0.14}) {
    if (!has_output(r, t)) continue;
    const Fluid f = fluid_of(r.particles_csv(output_at(r, t)));
    write_fluid(f, dir / ("pressure_" + time_tag(t) + ".csv"), "fluid particles, pressure");
    // Far from the gate: a quarter of the tank from the back wall; at the
    // gate: the column of particles next to the plate's upstream face (the
    // last lattice column, at the tank length rounded to whole spacings,
    // one spacing before the face's wall particles).
    const double last_column = std::round(L / dx) * dx;
    const double far = vertical_deviation(f, 0.25 * L, dx, rho0, H0, dir / ("vertical_far_" + time_tag(t) + ".csv"));
    const double gate = vertical_deviation(f, last_column, dx, rho0, H0, dir / ("vertical_gate_" + time_tag(t) + ".csv"));
    if (t > 0.02) {
      ctx.book->record("fig7", "far_dev_" + time_tag(t), far);
      ctx.book->record("fig7", "far_over_gate_" + time_tag(t), far / gate);
    }
  }
  // In time: the slope of the pressure on the far vertical at every output
  // (every 0.01 s) against the vertical acceleration of the level there,
  // from the surface profiles: slope = 1 + a_y / g for a column that moves
  // as one. Also for the same run with the position-divergence free-surface
  // criterion (errata E-19: the density criterion flickers under the lip).
  const Run& alt = ctx.run("gate_position_divergence", "gate.json",
                           {kGateEvery10ms[0], "method.free_surface=position_divergence"});
  struct Series {
    double mean = NAN, rms_error = NAN;
  };
  auto slope_series = [&](const Run& run, const fs::path& csv) {
    std::vector<std::vector<double>> rows;
    std::vector<double> level;
    for (std::size_t k = 0; k < run.output_times.size(); ++k) {
      const SurfaceProfile s = read_surface_csv(run.surface_csv(k).string());
      double y = NAN, best = HUGE_VAL;
      for (std::size_t m = 0; m < s.x.size(); ++m) {
        if (std::abs(s.x[m] - 0.25 * L) < best) {
          best = std::abs(s.x[m] - 0.25 * L);
          y = s.y[m];
        }
      }
      level.push_back(y);
    }
    double sum = 0, dev2 = 0;
    int n = 0;
    const auto& times = run.output_times;
    for (std::size_t k = 1; k + 1 < times.size(); ++k) {
      if (times[k] < 0.015) continue;
      const double h = times[k + 1] - times[k];
      const double ay = (level[k + 1] - 2 * level[k] + level[k - 1]) / (h * h);
      const double slope = vertical_slope(fluid_of(run.particles_csv(k)), 0.25 * L, dx, rho0);
      rows.push_back({times[k], slope, 1 + ay / kGravity});
      sum += slope;
      dev2 += (slope - 1 - ay / kGravity) * (slope - 1 - ay / kGravity);
      ++n;
    }
    write_csv(csv, "far vertical: -dP/dy / (rho0 g) of the particles, and 1 + a_y/g from the level's acceleration",
              {"t", "slope", "expected"}, rows);
    Series out;
    if (n > 1) {
      out.mean = sum / n;
      out.rms_error = std::sqrt(dev2 / n);
    }
    return out;
  };
  const Series paper_criterion = slope_series(r, dir / "far_slope.csv");
  const Series position_divergence = slope_series(alt, dir / "far_slope_position_divergence.csv");
  const Series air_ghost = slope_series(gate_air_ghost_run(ctx), dir / "far_slope_air_ghost.csv");
  const Series extrapolated = slope_series(gate_ghost_run(ctx), dir / "far_slope_ghost.csv");
  // The paper's ordering (far more hydrostatic than at the gate) once the
  // step's pressure is steady: the air_ghost run.
  for (const double t : {0.10, 0.14}) {
    const Run& ghost = gate_air_ghost_run(ctx);
    if (!has_output(ghost, t)) continue;
    const Fluid f = fluid_of(ghost.particles_csv(output_at(ghost, t)));
    const double last_column = std::round(L / dx) * dx;
    const double far = vertical_deviation(f, 0.25 * L, dx, rho0, H0, dir / ("vertical_far_air_ghost_" + time_tag(t) + ".csv"));
    const double gate = vertical_deviation(f, last_column, dx, rho0, H0, dir / ("vertical_gate_air_ghost_" + time_tag(t) + ".csv"));
    ctx.book->record("fig7", "far_over_gate_air_ghost_" + time_tag(t), far / gate);
  }
  ctx.book->record("fig7", "far_slope_mean", paper_criterion.mean);
  ctx.book->record("fig7", "far_slope_rms_error", paper_criterion.rms_error);
  ctx.book->record("fig7", "far_slope_rms_error_position_divergence", position_divergence.rms_error);
  ctx.book->record("fig7", "far_slope_rms_error_air_ghost", air_ghost.rms_error);
  ctx.book->record("fig7", "far_slope_rms_error_ghost", extrapolated.rms_error);
}

// ------------------------------------------------------------ Figs. 8, 9

void fig8_9(Context& ctx) {
  struct Variant {
    const char* name;
    std::vector<std::string> sets;
  };
  const Variant variants[] = {
      {"gate_df_eq28", {"method.pressure_laplacian=lee_2008"}},
      {"gate_di_eq27", {"method.projection=density_invariant"}},
      {"gate_di_eq28", {"method.projection=density_invariant", "method.pressure_laplacian=lee_2008"}},
  };
  std::vector<const Run*> runs{&gate_run(ctx)};
  for (const Variant& v : variants) runs.push_back(&ctx.run(v.name, "gate.json", v.sets));
  std::vector<Table> steps;
  for (const Run* r : runs) steps.push_back(read_csv(r->dir / "steps.csv"));
  std::size_t n = steps[0].rows();
  for (const auto& s : steps) n = std::min(n, s.rows());
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> row{steps[0]["t"][i]};
    for (const auto& s : steps) {
      row.push_back(s["Ed_interior_continuity"][i]);
      row.push_back(s["Ed_all_continuity"][i]);
    }
    rows.push_back(row);
  }
  write_csv(ctx.target_dir("fig8_9") / "Ed.csv",
            "E_d of Eq. (24), continuity density (Eq. 20 with rho_{t+1}); df = divergence_free, di = "
            "density_invariant projection; eq27 = Shao & Lo, eq28 = Lee et al. Laplacian",
            {"t", "df27_interior", "df27_all", "df28_interior", "df28_all", "di27_interior", "di27_all",
             "di28_interior", "di28_all"},
            rows);
  // The paper's statements about Figs. 8, 9, as numbers, for the scene's
  // projection (divergence_free) with Eq. (27) against Eq. (28).
  auto stats = [&](const Table& s, const char* tag) {
    const auto& ei = s["Ed_interior_continuity"];
    const auto& ea = s["Ed_all_continuity"];
    double gap = 0, maxabs = 0, swing2 = 0;
    for (std::size_t i = 0; i < s.rows(); ++i) {
      gap += ea[i] - ei[i];
      maxabs = std::max({maxabs, std::abs(ei[i]), std::abs(ea[i])});
      if (i > 0) swing2 += (ei[i] - ei[i - 1]) * (ei[i] - ei[i - 1]);
    }
    ctx.book->record("fig8_9", std::string("all_minus_interior_") + tag, gap / static_cast<double>(s.rows()));
    ctx.book->record("fig8_9", std::string("max_abs_") + tag, maxabs);
    return std::sqrt(swing2 / static_cast<double>(s.rows() - 1));
  };
  const double swing27 = stats(steps[0], "eq27"), swing28 = stats(steps[1], "eq28");
  ctx.book->record("fig8_9", "swing_ratio_27_over_28", swing27 / swing28);
}

// ------------------------------------------------------------ Fig. 10

void fig10(Context& ctx) {
  const Run& r = ctx.run("orifice", "orifice.json");
  const fs::path dir = ctx.target_dir("fig10");
  write_solids(r, dir / "solids.csv");
  double rms = NAN;
  if (has_output(r, 0.14)) {
    const std::size_t k = output_at(r, 0.14);
    copy_surface(r.surface_csv(k), dir / "isph_0.14.csv");
    write_fluid(fluid_of(r.particles_csv(k)), dir / "fluid_0.14.csv", "fluid particles");
    rms = profile_rms_difference(read_surface_csv(r.surface_csv(k).string()),
                                 read_surface_csv(vof_surface(ctx, "orifice", "1.25mm", 0.14).string()));
  }
  copy_surface(vof_surface(ctx, "orifice", "1.25mm", 0.14), dir / "vof_0.14.csv");
  ctx.book->record("fig10", "rms_0.14", rms);
  ctx.book->record("fig10", "vof_mesh_0.14",
                   profile_rms_difference(read_surface_csv(vof_surface(ctx, "orifice", "2.5mm", 0.14).string()),
                                          read_surface_csv(vof_surface(ctx, "orifice", "1.25mm", 0.14).string())));
}

// ------------------------------------------------------------ Fig. 5

void fig5(Context& ctx) {
  // The reach of this run is a matter of chance in the splash (E-23): of
  // 20 runs that differ only in the round-off of the PPE solve, 16 to 18
  // reach 0.53 s, the others stop between 0.27 and 0.52 s with a particle
  // kicked out of a collapsing pair. One run is one draw, so the bound is on
  // four: the scene, and the same scene solved to 1e-4 and to 1e-6 instead
  // of 1e-5 and by BiCGSTAB instead of GMRES (changes of the answer far
  // below its accuracy: under 1e-5 m in the gate's surface, Performance).
  const std::vector<std::pair<std::string, std::vector<std::string>>> draws{
      {"gate_wall", {}},
      {"gate_wall_tol1e-4", {"solver.tolerance=1e-4"}},
      {"gate_wall_tol1e-6", {"solver.tolerance=1e-6"}},
      {"gate_wall_bicgstab", {"solver.krylov=bicgstab"}}};
  std::vector<const Run*> runs;
  for (const auto& [name, overrides] : draws) runs.push_back(&ctx.run(name, "gate_wall.json", overrides));
  const Run& r = *runs.front();  // the figure: the scene as it is, as far as it went
  const fs::path dir = ctx.target_dir("fig5");
  write_solids(r, dir / "solids.csv");
  for (std::size_t k = 0; k < r.output_times.size(); ++k) {
    write_fluid(fluid_of(r.particles_csv(k)), dir / ("fluid_" + time_tag(r.output_times[k]) + ".csv"),
                "fluid particles");
    copy_surface(r.surface_csv(k), dir / ("isph_" + time_tag(r.output_times[k]) + ".csv"));
  }
  const Table s = read_csv(r.dir / "steps.csv");
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < s.rows(); ++i) rows.push_back({s["t"][i], s["discharge_gate"][i], s["front_x"][i]});
  write_csv(dir / "discharge.csv", "discharge under the gate [m^2/s] and front position [m]", {"t", "q", "front"}, rows);
  ctx.book->record("fig5", "reached_time", r.outcome.simulated_time);
  double courant_max = 0, pushed_out = 0, atmospheric = 0;
  for (std::size_t i = 0; i < s.rows(); ++i) {
    courant_max = std::max(courant_max, s["courant"][i]);
    pushed_out += s["pushed_out"][i];
    atmospheric += s["ppe_atmospheric"][i];
  }
  ctx.book->record("fig5", "steps", static_cast<double>(r.outcome.steps));
  ctx.book->record("fig5", "courant_max", courant_max);
  ctx.book->record("fig5", "pushed_out", pushed_out);
  ctx.book->record("fig5", "atmospheric", atmospheric);
  if (r.outcome.status != RunOutcome::Status::Completed) ctx.book->remark("fig5", "The scene's run stopped: " + r.outcome.message);
  int reaching = 0;
  const Run* first_reaching = nullptr;
  std::string reaches;
  for (std::size_t d = 0; d < runs.size(); ++d) {
    const Run& p = *runs[d];
    const bool reached = p.outcome.status == RunOutcome::Status::Completed && p.outcome.simulated_time > 0.525;
    reaching += reached ? 1 : 0;
    if (reached && first_reaching == nullptr) first_reaching = &p;
    std::ostringstream o;
    o << (reaches.empty() ? "" : "; ") << (draws[d].second.empty() ? "the scene" : draws[d].second.front()) << ": "
      << std::setprecision(3) << p.outcome.simulated_time << " s"
      << (p.outcome.message.empty() ? "" : " (" + p.outcome.message + ")");
    reaches += o.str();
  }
  ctx.book->record("fig5", "runs_reaching", reaching);
  ctx.book->remark("fig5", "The reach of the four runs (the scene, and the scene with its PPE's tolerance or Krylov "
                           "method changed): " + reaches + ".");
  // Quasi-steady outflow: the coefficient of variation of the discharge over
  // the last third of the paper's time (0.35-0.53 s), each step weighted by
  // its dt (the step follows the flow, E-23), of the first of the four runs
  // (in the order above) that reached 0.53 s.
  double cv = NAN;
  if (first_reaching != nullptr) {
    const Table f = read_csv(first_reaching->dir / "steps.csv");
    double sum = 0, sum2 = 0, span = 0;
    int n = 0;
    for (std::size_t i = 0; i < f.rows(); ++i) {
      if (f["t"][i] < 0.35) continue;
      const double w = f["dt"][i], q = f["discharge_gate"][i];
      sum += w * q;
      sum2 += w * q * q;
      span += w;
      ++n;
    }
    const double mean = span > 0 ? sum / span : NAN;
    if (n > 10) cv = std::sqrt(std::max(sum2 / span - mean * mean, 0.0)) / mean;
    if (first_reaching != runs.front()) {
      ctx.book->remark("fig5", "The variation of the discharge is that of the first run that reached 0.53 s: " +
                                   first_reaching->dir.filename().string() + ".");
    }
  }
  ctx.book->record("fig5", "discharge_cv_late", cv);
}

}  // namespace

std::vector<Target> flow_targets() {
  return {{"fig4", fig4},     {"table2", table2}, {"table1", table1}, {"fig5", fig5},
          {"fig6", fig6},     {"fig7", fig7},     {"fig8_9", fig8_9}, {"fig10", fig10}};
}

}  // namespace isph::reproduce
