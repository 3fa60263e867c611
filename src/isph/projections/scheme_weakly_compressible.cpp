#include "isph/projections/scheme_weakly_compressible.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "isph/sph/sph_operators.hpp"

namespace isph {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

Real stiffness(const IsphParameters& p) {
  return tait_stiffness(p.fluid.rho0, p.wcsph.resolved_sound_speed, p.wcsph.gamma);
}

// The pressures of the current state: fluid from its density, walls and
// dummies from the fluid (the header).
void pressures_of_state(StepWorkspace& ws) {
  const auto t0 = Clock::now();
  const IsphParameters& p = ws.parameters();
  apply_equation_of_state(ws.particles(), p.fluid.rho0, stiffness(p), p.wcsph.gamma);
  apply_wall_pressure(ws.particles(), ws.neighbours(), ws.kernel(), ws.boundary(), p.fluid);
  ws.timings.density += since(t0);
}

void keep_start(StepWorkspace& ws) {
  const ParticleSet& s = ws.particles();
  ExplicitStepArrays& e = ws.explicit_step;
  e.x0 = s.x;
  e.y0 = s.y;
  e.vx0 = s.vx;
  e.vy0 = s.vy;
  e.rho0 = s.rho;
}

// r^(n+1/2) = r^n + dt/2 V^n, V^(n+1/2) = V^n + dt/2 a^n, rho^(n+1/2) = rho^n + dt/2 D^n [Monaghan2005]
void predict_half_step(StepWorkspace& ws, Real dt) {
  ParticleSet& s = ws.particles();
  const ExplicitStepArrays& e = ws.explicit_step;
  const Real half = 0.5 * dt;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] != ParticleKind::Fluid) continue;
    s.x[i] = e.x0[i] + half * e.vx0[i];
    s.y[i] = e.y0[i] + half * e.vy0[i];
    s.vx[i] = e.vx0[i] + half * e.ax[i];
    s.vy[i] = e.vy0[i] + half * e.ay[i];
    s.rho[i] = e.rho0[i] + half * e.drho[i];
  }
}

// V^(n+1) = V^n + dt a^(n+1/2), rho^(n+1) = rho^n + dt D^(n+1/2),
// r^(n+1) = r^n + dt (V^n + V^(n+1)) / 2 [Monaghan2005]
void correct_full_step(StepWorkspace& ws, Real dt) {
  ParticleSet& s = ws.particles();
  const ExplicitStepArrays& e = ws.explicit_step;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] != ParticleKind::Fluid) continue;
    s.vx[i] = e.vx0[i] + dt * e.ax[i];
    s.vy[i] = e.vy0[i] + dt * e.ay[i];
    s.rho[i] = e.rho0[i] + dt * e.drho[i];
    s.x[i] = e.x0[i] + 0.5 * dt * (e.vx0[i] + s.vx[i]);
    s.y[i] = e.y0[i] + 0.5 * dt * (e.vy0[i] + s.vy[i]);
  }
}

// The phases of one step, in order (Fig. 1's table for this scheme).
constexpr StepPhase kPhases[] = {
    {"rates drho/dt, dV/dt at t (evaluated by time_step: they bound dt)", "[Monaghan1992], [MolteniColagrossi2009]",
     [](StepWorkspace&, Real, StepReport&) {}},
    {"keep r_t, V_t, rho_t", "", [](StepWorkspace& ws, Real, StepReport&) { keep_start(ws); }},
    {"predict the half step r, V, rho at t + dt/2", "[Monaghan2005]",
     [](StepWorkspace& ws, Real dt, StepReport&) { predict_half_step(ws, dt); }},
    {"neighbours at t + dt/2", "§3.4", [](StepWorkspace& ws, Real, StepReport&) { ws.search_and_density(); }},
    {"pressure from the equation of state; walls from the fluid", "[Monaghan1994], [Adami2012]",
     [](StepWorkspace& ws, Real, StepReport&) { pressures_of_state(ws); }},
    {"rates drho/dt, dV/dt at t + dt/2", "[Monaghan1992], [MolteniColagrossi2009], Eq. (6)",
     [](StepWorkspace& ws, Real, StepReport&) { evaluate_rates(ws); }},
    {"correct V, rho to t + dt (midpoint), r (trapezoid)", "[Monaghan2005]",
     [](StepWorkspace& ws, Real dt, StepReport&) { correct_full_step(ws, dt); }},
    {"neighbours, density and free surface at r_{t+1}", "§3.4, §3.5",
     [](StepWorkspace& ws, Real, StepReport& r) {
       ws.search_and_density();
       r.surface_count = ws.flag_free_surface();
     }},
    {"pressure at t + dt (for the outputs)", "[Monaghan1994], [Adami2012]",
     [](StepWorkspace& ws, Real, StepReport&) { pressures_of_state(ws); }},
};

}  // namespace

std::span<const StepPhase> WeaklyCompressibleScheme::phases() const { return kPhases; }

Real WeaklyCompressibleScheme::time_step(StepWorkspace& ws, StepReport& r) const {
  // dt = min(C_a h / (c0 + |V|max), 0.125 h^2 / nu, 0.25 sqrt(h / |a|max), cap) [Monaghan1992; Morris1997]
  pressures_of_state(ws);
  evaluate_rates(ws);  // at t: the first phase's
  const IsphParameters& p = ws.parameters();
  WcsphStepInputs in;
  in.h = p.h();
  in.c0 = p.wcsph.resolved_sound_speed;
  in.nu = p.fluid.nu();
  in.vmax = r.vmax;
  in.amax = ws.explicit_step.amax;
  in.acoustic_courant = p.wcsph.acoustic_courant;
  in.cap = choose_time_step(p.time, p.dx, r.vmax);  // numerics.dt, or its CFL bound (§3.6)
  in.cap_is_advective = p.time.adaptive && in.cap < p.time.dt_max;
  const WcsphStep step = wcsph_time_step(in);
  r.dt_limit = step.limit;
  return step.dt;
}

Real resolve_sound_speed(const WcsphParameters& w, const FluidProperties& fluid, const ParticleSet& s) {
  if (w.sound_speed) {  // given: a speed of sound of 0 or less has no meaning
    if (!(*w.sound_speed > 0) || !std::isfinite(*w.sound_speed)) {
      throw std::invalid_argument("weakly compressible scheme: wcsph.sound_speed must be positive");
    }
    return *w.sound_speed;
  }
  Real lo = std::numeric_limits<Real>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] != ParticleKind::Fluid) continue;
    lo = std::min(lo, s.y[i]);
    hi = std::max(hi, s.y[i]);
  }
  const Real c0 = hi > lo ? default_sound_speed(fluid.g.y, hi - lo) : 0.0;  // 10 sqrt(2 g H)
  if (!(c0 > 0) || !std::isfinite(c0)) {
    throw std::invalid_argument(
        "weakly compressible scheme: no speed of sound from the water height (set wcsph.sound_speed)");
  }
  return c0;
}

void set_hydrostatic_start(ParticleSet& s, const FluidProperties& fluid, Real B, Real gamma, Real dx) {
  // p_i = rho0 |g| (y_top - y_i), rho_i = rho0 (1 + p_i / B)^(1/gamma) [Monaghan1994]
  Real top = -std::numeric_limits<Real>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] == ParticleKind::Fluid) top = std::max(top, s.y[i]);
  }
  top += 0.5 * dx;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] != ParticleKind::Fluid) continue;
    const Real p = fluid.rho0 * std::abs(fluid.g.y) * (top - s.y[i]);
    s.rho[i] = tait_density(p, fluid.rho0, B, gamma);
    s.p[i] = tait_pressure(s.rho[i], fluid.rho0, B, gamma);
  }
}

void apply_equation_of_state(ParticleSet& s, Real rho0, Real B, Real gamma) {
  // p_i = B ((rho_i / rho0)^gamma - 1) [Monaghan1994]
  const auto n = static_cast<std::ptrdiff_t>(s.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    if (s.kind[i] == ParticleKind::Fluid) s.p[i] = tait_pressure(s.rho[i], rho0, B, gamma);
  }
}

void apply_wall_pressure(ParticleSet& s, const NeighbourList& nl, const CubicSplineKernel2D& kernel,
                         const BoundaryMap& map, const FluidProperties& fluid) {
  // p_w = max(0, (sum_f p_f W_wf + g . sum_f rho_f (r_w - r_f) W_wf) / sum_f W_wf) [Adami2012]
  const auto n = static_cast<std::ptrdiff_t>(s.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto w = static_cast<std::size_t>(ii);
    if (s.kind[w] != ParticleKind::Wall) continue;
    Real sum_pw = 0, sum_w = 0;
    for (const Index f : nl.of(w)) {
      if (s.kind[f] != ParticleKind::Fluid) continue;
      const Real dx = s.x[w] - s.x[f], dy = s.y[w] - s.y[f];
      const Real W = kernel.W(std::sqrt(dx * dx + dy * dy));
      sum_pw += (s.p[f] + s.rho[f] * (fluid.g.x * dx + fluid.g.y * dy)) * W;
      sum_w += W;
    }
    s.p[w] = sum_w > 0 ? std::max<Real>(0, sum_pw / sum_w) : 0;
  }
  // Dummies, for the outputs: their nearest wall's, continued hydrostatically
  // (the operators read the facing wall per pair, E-15).
  for (std::size_t d = 0; d < s.size(); ++d) {
    if (s.kind[d] != ParticleKind::Dummy) continue;
    const Index w = map.mirror[d];
    s.p[d] = std::max<Real>(0, s.p[w] + fluid.rho0 * (fluid.g.x * (s.x[d] - s.x[w]) + fluid.g.y * (s.y[d] - s.y[w])));
  }
}

void evaluate_rates(StepWorkspace& ws) {
  // dV_i/dt = - sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad_i W_ij + (mu/rho) lap V + repulsion + g
  // drho_i/dt = sum_j m_j V_ij . grad_i W_ij - 2 delta h c0 sum_{j fluid} (m_j/rho_j) (rho_j - rho_i) F_ij
  //   [Monaghan1992], [MolteniColagrossi2009]; Pi_ij as in the header.
  const auto t0 = Clock::now();
  const ParticleSet& s = ws.particles();
  const NeighbourList& nl = ws.neighbours();
  const CubicSplineKernel2D& kernel = ws.kernel();
  const BoundaryMap& map = ws.boundary();
  const IsphParameters& p = ws.parameters();
  ExplicitStepArrays& e = ws.explicit_step;
  const std::size_t N = s.size();
  e.ax.resize(N);
  e.ay.resize(N);
  e.drho.assign(N, 0.0);
  // Eq. (6) and the repulsive force of the ISPH, unchanged; the repulsion's
  // cap (r0 - r) / dt^2 with the scene's cap dt (dt is not known yet at t).
  // The pairs' F_ij as the search's density pass kept them (the same bits).
  const std::span<const Real> pair_F = ws.pair_F();
  viscous_acceleration(s, nl, kernel, p.fluid.mu, p.eta(), s.vx, s.vy, e.ax, e.ay, !p.no_slip, pair_F);
  if (p.repulsion.from == RepulsionFrom::WallLines) {
    add_wall_line_repulsion(s, map, p.repulsion, p.dx, p.time.dt_max, e.ax, e.ay);
  } else {
    add_wall_repulsion(s, nl, p.repulsion, p.dx, p.time.dt_max, e.ax, e.ay);
  }
  const Real h = kernel.h(), c0 = p.wcsph.resolved_sound_speed;
  const Real alpha_c0_h = p.wcsph.artificial_viscosity * c0 * h;
  const Real two_delta_h_c0 = 2.0 * p.wcsph.delta * h * c0;
  const Real eps_h2 = 0.01 * h * h;
  const Real rho0 = p.fluid.rho0, gx = p.fluid.g.x, gy = p.fluid.g.y;
  const auto n = static_cast<std::ptrdiff_t>(N);
  Real amax2 = 0;
#pragma omp parallel for schedule(static) reduction(max : amax2)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    if (s.kind[i] != ParticleKind::Fluid) {
      e.ax[i] = e.ay[i] = 0;
      continue;
    }
    const Real xi = s.x[i], yi = s.y[i], vxi = s.vx[i], vyi = s.vy[i], rhoi = s.rho[i];
    const Real pi_over_rho2 = s.p[i] / (rhoi * rhoi);
    Real ax = 0, ay = 0, drho = 0;
    // book: wcsph_pair
    const auto first = static_cast<std::size_t>(nl.offset[i]);
    const std::span<const Index> list = nl.of(i);
    for (std::size_t q = 0; q < list.size(); ++q) {
      const Index j = list[q];
      const Real dx = xi - s.x[j], dy = yi - s.y[j];
      const Real r2 = dx * dx + dy * dy;
      const Real F = pair_F_or_computed(pair_F, first + q, kernel, r2);  // grad_i W_ij = F r_ij
      const Real vdotr = (vxi - s.vx[j]) * dx + (vyi - s.vy[j]) * dy;
      drho += s.m[j] * F * vdotr;  // continuity
      Real pj;
      if (s.kind[j] == ParticleKind::Dummy) {  // the facing wall, continued hydrostatically
        const Index w = pressure_partner(s, map, j, xi, yi);
        pj = std::max<Real>(0, s.p[w] + rho0 * (gx * (s.x[j] - s.x[w]) + gy * (s.y[j] - s.y[w])));
      } else {
        pj = s.p[j];
        if (s.kind[j] == ParticleKind::Fluid) drho -= two_delta_h_c0 * s.m[j] / s.rho[j] * (s.rho[j] - rhoi) * F;
      }
      const Real rhoj = s.rho[j];
      Real Pi = 0;
      if (vdotr < 0) Pi = -alpha_c0_h * (vdotr / (r2 + eps_h2)) / (0.5 * (rhoi + rhoj));
      const Real c = s.m[j] * (pi_over_rho2 + pj / (rhoj * rhoj) + Pi) * F;
      ax -= c * dx;
      ay -= c * dy;
    }
    // book: end wcsph_pair
    e.ax[i] += ax + gx;
    e.ay[i] += ay + gy;
    e.drho[i] = drho;
    amax2 = std::max(amax2, e.ax[i] * e.ax[i] + e.ay[i] * e.ay[i]);
  }
  e.amax = std::sqrt(amax2);
  ws.timings.update += since(t0);
}

}  // namespace isph
