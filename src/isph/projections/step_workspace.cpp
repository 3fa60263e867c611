#include "isph/projections/step_workspace.hpp"

#include <algorithm>

#include "isph/boundaries/free_surface.hpp"
#include "isph/sph/sph_operators.hpp"

namespace isph {

StepWorkspace::StepWorkspace(const IsphParameters& params, ParticleSet& s, const BoundaryMap& map)
    : params_(params), s_(s), map_(map), kernel_(params.h()), cells_(kernel_.support_radius()) {}

namespace {
template <class... V>
void resize_all(std::size_t n, V&... v) {
  (v.resize(n), ...);
}
}  // namespace

void StepWorkspace::search_and_density() {
  viscous_ready_ = false;  // new neighbours: the viscous term of error_index_and_next_viscous is stale
  pair_F_state_ = PairFState::dropped;
  auto t0 = Clock::now();
  cells_.build(s_.x, s_.y);
  cells_.find_neighbours(s_.x, s_.y, nl_, first_dummy());
  timings.search += since(t0);
  t0 = Clock::now();
  // book: density_at_predicted
  rho_sum_.resize(s_.size());
  density_summation(s_, nl_, kernel_, rho_sum_, pair_F_to_fill());  // Eq. (2), and the pairs' F_ij
  pair_F_kept();
  if (params_.scheme == Scheme::WeaklyCompressible) {
    // The fluid density is the continuity equation's (scheme_weakly_compressible.hpp).
    for (std::size_t i = 0; i < s_.size(); ++i) {
      if (s_.kind[i] != ParticleKind::Fluid) s_.rho[i] = params_.fluid.rho0;
    }
  } else {
    for (std::size_t i = 0; i < s_.size(); ++i) {
      s_.rho[i] = s_.kind[i] == ParticleKind::Fluid ? rho_sum_[i] : params_.fluid.rho0;  // errata E-11
    }
  }
  // book: end density_at_predicted
  timings.density += since(t0);
}

std::size_t StepWorkspace::first_dummy() const {
  // Dummies are laid last (lay_particles) and stay last (remove_fluid_particles
  // keeps the order); their neighbour list is read by nobody: their density is
  // rho0, their pressure their wall's, and they have no PPE row. Checked here,
  // O(N), so that a set laid otherwise still gets every list it needs.
  std::size_t first = s_.size();
  while (first > 0 && s_.kind[first - 1] == ParticleKind::Dummy) --first;
  for (std::size_t i = 0; i < first; ++i) {
    if (s_.kind[i] == ParticleKind::Dummy) return s_.size();  // not laid dummies-last: list all
  }
  return first;
}

void StepWorkspace::body_and_viscous_acceleration(Real dt) {
  const auto t0 = Clock::now();
  resize_all(s_.size(), ax_, ay_);
  if (!viscous_ready_) {  // else computed with the last step's error index, from this very state
    viscous_acceleration(s_, nl_, kernel_, params_.fluid.mu, params_.eta(), s_.vx, s_.vy, ax_, ay_,
                         !params_.no_slip);  // Eq. (6)
  }
  viscous_ready_ = false;
  if (params_.repulsion.from == RepulsionFrom::WallLines) {
    add_wall_line_repulsion(s_, map_, params_.repulsion, params_.dx, dt, ax_, ay_);
  } else {
    add_wall_repulsion(s_, nl_, params_.repulsion, params_.dx, dt, ax_, ay_);
  }
  for (std::size_t i = 0; i < s_.size(); ++i) {
    ax_[i] += params_.fluid.g.x;  // Eqs. (10), (16): g + nu lap V
    ay_[i] += params_.fluid.g.y;
  }
  timings.update += since(t0);
}

void StepWorkspace::save_start_of_step() {
  x0_ = s_.x;
  y0_ = s_.y;
  vx0_ = s_.vx;
  vy0_ = s_.vy;
}

// book: predictor
void StepWorkspace::predict_velocity(Real dt) {
  for (std::size_t i = 0; i < s_.size(); ++i) {
    if (s_.kind[i] != ParticleKind::Fluid) continue;
    s_.vx[i] = vx0_[i] + ax_[i] * dt;  // Eqs. (11), (17): V* = V_t + dV*
    s_.vy[i] = vy0_[i] + ay_[i] * dt;
  }
}

void StepWorkspace::predict_positions(PredictWith which, Real dt) {
  pair_F_state_ = PairFState::dropped;  // the particles move
  const auto& vx = which == PredictWith::StartVelocity ? vx0_ : s_.vx;
  const auto& vy = which == PredictWith::StartVelocity ? vy0_ : s_.vy;
  for (std::size_t i = 0; i < s_.size(); ++i) {
    if (s_.kind[i] != ParticleKind::Fluid) continue;
    s_.x[i] = x0_[i] + vx[i] * dt;  // Eq. (9) with V_t, Eq. (18) with V*
    s_.y[i] = y0_[i] + vy[i] * dt;
  }
}
// book: end predictor

std::span<Real> StepWorkspace::pair_F_to_fill() {
  pair_F_state_ = PairFState::dropped;
  const std::size_t pairs = nl_.pair_count();
  constexpr std::size_t kMaxPairs = kPairFMaxBytes / sizeof(Real);
  if (pairs > kMaxPairs) {
    std::vector<Real>().swap(pair_F_);
    return {};
  }
  // Room for the list to grow a little (a step's motion changes its length
  // by a few pairs), never past the budget: resize alone could double the
  // capacity, up to twice the budget.
  if (pair_F_.capacity() < pairs) pair_F_.reserve(std::min(pairs + pairs / 16, kMaxPairs));
  pair_F_.resize(pairs);
  pair_F_state_ = PairFState::being_filled;
  return pair_F_;
}

void StepWorkspace::pair_F_kept() {
  // Kept only if filled for this list since the last move or search.
  const bool filled = pair_F_state_ == PairFState::being_filled && pair_F_.size() == nl_.pair_count();
  pair_F_state_ = filled ? PairFState::kept : PairFState::dropped;
}

std::size_t StepWorkspace::flag_free_surface() {
  const auto t0 = Clock::now();
  const std::size_t n = isph::flag_free_surface(s_, nl_, kernel_, rho_sum_, params_.fluid.rho0,
                                                params_.free_surface);
  timings.density += since(t0);
  return n;
}

PpeReport StepWorkspace::solve_pressure() {
  auto t0 = Clock::now();
  ppe_.assemble(s_, nl_, kernel_, params_.eta(), map_, params_.ppe, params_.dx, pair_F());
  timings.ppe_assembly += since(t0);
  t0 = Clock::now();
  const PpeReport report =
      ppe_.solve(s_, source_, map_, params_.ppe);
  timings.ppe_solve += since(t0);
  return report;
}

// book: corrector
void StepWorkspace::correct_velocity(Real dt) {
  const auto t0 = Clock::now();
  // (1/rho*) grad P goes into the acceleration arrays: a was read by the
  // velocity prediction and is computed anew at the next step.
  auto& grad_x = ax_;
  auto& grad_y = ay_;
  resize_all(s_.size(), grad_x, grad_y);
  pressure_gradient_with_walls(s_, nl_, kernel_, map_, grad_x, grad_y, pair_F());  // (1/rho*) grad P
  if (has_air_ghosts(params_.ppe.free_surface_pressure)) {
    add_air_ghost_gradient(s_, nl_, kernel_, grad_x, grad_y, params_.ppe.free_surface_pressure,
                           params_.dx);  // the air (E-13)
  }
  for (std::size_t i = 0; i < s_.size(); ++i) {
    if (s_.kind[i] != ParticleKind::Fluid) continue;
    // §3.5: a one-sided neighbourhood sees about half the gradient (with
    // air_ghost the air term completes it; the factor is the scene's).
    const Real factor = s_.free_surface[i] ? params_.surface_gradient_factor : 1.0;
    s_.vx[i] -= dt * factor * grad_x[i];  // Eqs. (13)-(14), (21)-(22)
    s_.vy[i] -= dt * factor * grad_y[i];
  }
  timings.update += since(t0);
}

void StepWorkspace::update_positions(Real dt) {
  pair_F_state_ = PairFState::dropped;  // the particles move
  for (std::size_t i = 0; i < s_.size(); ++i) {
    if (s_.kind[i] != ParticleKind::Fluid) continue;
    s_.x[i] = x0_[i] + 0.5 * (vx0_[i] + s_.vx[i]) * dt;  // Eqs. (15), (23)
    s_.y[i] = y0_[i] + 0.5 * (vy0_[i] + s_.vy[i]) * dt;
  }
}
// book: end corrector

ShiftSummary StepWorkspace::shift_particles(Real dt) {
  pair_F_state_ = PairFState::dropped;  // the particles move
  const auto t0 = Clock::now();
  const ShiftingParameters& p = params_.shifting;
  resize_all(s_.size(), shift_x_, shift_y_);
  ShiftSummary summary;
  if (p.method == ShiftingMethod::Lind2012) {
    fickian_shift_lind2012(s_, nl_, kernel_, p, params_.dx, dt, shift_x_, shift_y_);
  } else if (p.method == ShiftingMethod::Xu2009) {
    simple_shift_xu2009(s_, nl_, p, dt, shift_x_, shift_y_);
  }
  if (p.method != ShiftingMethod::None) {
    summary = apply_shift(s_, nl_, kernel_, map_, p, params_.dx, shift_x_, shift_y_);
  }
  timings.update += since(t0);
  return summary;
}

DensityErrorIndex StepWorkspace::error_index_and_next_viscous(Real dt) {
  if (params_.scheme == Scheme::WeaklyCompressible) {  // its step computes its own viscous term
    return density_error_index(s_, nl_, kernel_, rho_sum_, params_.fluid.rho0, dt);
  }
  const auto t0 = Clock::now();
  resize_all(s_.size(), ax_, ay_, rate_);
  viscous_acceleration_and_continuity_rate(s_, nl_, kernel_, params_.fluid.mu, params_.eta(), ax_, ay_,
                                           !params_.no_slip, rate_, pair_F());  // Eqs. (6), (20)
  viscous_ready_ = true;
  timings.update += since(t0);
  return density_error_index_from_rates(s_, rate_, rho_sum_, params_.fluid.rho0, dt);
}

}  // namespace isph
