#include "isph/simulation/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>

#include "isph/projections/projection_density_invariant.hpp"
#include "isph/projections/projection_divergence_free.hpp"
#include "isph/projections/scheme_weakly_compressible.hpp"
#include "isph/projections/time_step.hpp"

namespace isph {

ShiftedProjection::ShiftedProjection(std::unique_ptr<Projection> inner, const StepPhase& shift)
    : inner_(std::move(inner)) {
  const std::span<const StepPhase> own = inner_->phases();
  if (own.empty() || own.back().action != shared_phase::kStateAtNew.action) {
    throw std::logic_error("ShiftedProjection: the projection does not end with the state at r_{t+1}");
  }
  phases_.assign(own.begin(), own.end() - 1);
  phases_.push_back(shift);
  phases_.push_back(own.back());
}

std::unique_ptr<Projection> make_projection(std::string_view name, ShiftingMethod shifting) {
  std::unique_ptr<Projection> p;
  if (name == "divergence_free") p = std::make_unique<DivergenceFreeProjection>();
  if (name == "density_invariant") p = std::make_unique<DensityInvariantProjection>();
  if (!p) {
    throw std::invalid_argument("unknown projection '" + std::string(name) +
                                "' (known: divergence_free, density_invariant)");
  }
  switch (shifting) {
    case ShiftingMethod::None: return p;
    case ShiftingMethod::Lind2012: return std::make_unique<ShiftedProjection>(std::move(p), shifting_phase::kLind2012);
    case ShiftingMethod::Xu2009: return std::make_unique<ShiftedProjection>(std::move(p), shifting_phase::kXu2009);
  }
  return p;
}

Simulation::Simulation(ParticleSet particles, BoundaryMap map, IsphParameters params,
                       BoundaryMap::Box flow_box)
    : s_(std::move(particles)),
      map_(std::move(map)),
      params_(std::move(params)),
      flow_box_(flow_box),
      ws_(params_, s_, map_),
      projection_(params_.scheme == Scheme::WeaklyCompressible
                      ? std::unique_ptr<Projection>(std::make_unique<WeaklyCompressibleScheme>())
                      : make_projection(params_.projection, params_.shifting.method)) {
  if (map_.mirror.size() != s_.size()) {
    throw std::invalid_argument("Simulation: the boundary map does not match the particles");
  }
  if (params_.scheme == Scheme::WeaklyCompressible) {  // scheme_weakly_compressible.hpp
    params_.wcsph.resolved_sound_speed = resolve_sound_speed(params_.wcsph, params_.fluid, s_);
    const Real B = tait_stiffness(params_.fluid.rho0, params_.wcsph.resolved_sound_speed, params_.wcsph.gamma);
    set_hydrostatic_start(s_, params_.fluid, B, params_.wcsph.gamma, params_.dx);
  }
  const FluidInventory start = fluid_inventory(s_);
  initial_fluid_ = start.count;
  initial_mass_ = start.mass;
  ws_.search_and_density();
  ws_.flag_free_surface();
  detectors_ = FailureDetectors(params_.detectors, s_, params_.dx, params_.fluid.rho0, params_.fluid.g.y);
}

FluidInventory fluid_inventory(const ParticleSet& s) {
  FluidInventory f;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] != ParticleKind::Fluid) continue;
    ++f.count;
    f.mass += s.m[i];
  }
  return f;
}

SimulationState Simulation::state() const {
  return {s_, map_, t_, steps_, removed_total_, mass_out_, ws_.ppe().carried_state()};
}

SimulationStateView Simulation::state_view() const {
  return {s_, map_, t_, steps_, removed_total_, mass_out_, ws_.ppe().carried_state_view()};
}

void Simulation::restore(SimulationState state) {
  if (state.map.mirror.size() != state.particles.size()) {
    throw std::invalid_argument("Simulation::restore: the boundary map does not match the particles");
  }
  const std::vector<Real> rho = state.particles.rho;
  const std::vector<std::uint8_t> surface = state.particles.free_surface;
  s_ = std::move(state.particles);  // in place: the workspace refers to s_ and map_
  map_ = std::move(state.map);
  t_ = state.time;
  steps_ = state.steps;
  removed_total_ = state.removed_total;
  mass_out_ = state.mass_out;
  ws_.ppe().restore(std::move(state.ppe));
  ws_.search_and_density();
  ws_.flag_free_surface();
  // A step ends with exactly this recomputation, so the saved densities and
  // flags must come back bit for bit; if not, the state is not one of ours.
  if (s_.rho != rho || s_.free_surface != surface) {
    throw std::invalid_argument(
        "Simulation::restore: the saved densities or free-surface flags are not those of the saved "
        "positions (a state from another scene or build?)");
  }
}

// book: step_threads
StepReport Simulation::step() {
  // Every thread, or this one alone, as the last steps' cost per particle
  // says (isph/sph/thread_choice.hpp): the bits are the same either way.
  struct RestoreThreads {
    int n;
    ~RestoreThreads() { omp_set_num_threads(n); }
  } restore{omp_get_max_threads()};
  const bool all = thread_choice_.all_threads_next(true);
  if (!all) omp_set_num_threads(1);
  const auto t0 = std::chrono::steady_clock::now();
  StepReport r = advance_one_step();
  thread_choice_.record(all, seconds_since(t0) / static_cast<double>(std::max<std::size_t>(1, s_.size())));
  return r;
}
// book: end step_threads

StepReport Simulation::advance_one_step() {
  StepReport r;
  r.step = steps_ + 1;
  r.vmax = max_fluid_speed(s_);
  // Reset before the time step: WCSPH's evaluates the rates at t (timed
  // as update), which the phases would otherwise leave out of the step.
  ws_.timings = {};
  r.dt = projection_->time_step(ws_, r);  // Eq. (§3.6a), or the explicit limits of WCSPH
  r.courant = courant_number(r.dt, params_.dx, r.vmax);
  try {
    projection_->advance(ws_, r.dt, r);
  } catch (const std::exception& e) {
    std::ostringstream msg;
    msg << "step " << r.step << " (t = " << t_ + r.dt << " s): " << e.what();
    // The PPE's own failures, or the cell grid of a cloud blown apart.
    throw RunFailure(dynamic_cast<const PpeError*>(&e) != nullptr ? FailureKind::SolverFailure : FailureKind::BlowUp,
                     msg.str());
  }
  ++steps_;
  t_ += r.dt;
  r.t = t_;
  if (std::isfinite(params_.outflow_x)) {  // the outflow
    std::vector<char> out(s_.size(), 0);
    for (std::size_t i = 0; i < s_.size(); ++i) {
      if (s_.kind[i] == ParticleKind::Fluid && s_.x[i] > params_.outflow_x) {
        out[i] = 1;
        ++r.removed;
        mass_out_ += s_.m[i];
      }
    }
    if (r.removed > 0) {
      remove_fluid_particles(s_, map_, out);
      removed_total_ += r.removed;
      ws_.search_and_density();
      ws_.flag_free_surface();
    }
  }
  if (params_.penetrated == PenetrationResponse::PushOut) {  // E-22; nothing moves without a penetration
    r.pushed_out = push_out_of_solids(s_, map_);
    if (r.pushed_out > 0) {  // the state at r_{t+1} again, as after the outflow
      ws_.search_and_density();
      ws_.flag_free_surface();
    }
  }
  r.error = ws_.error_index_and_next_viscous(r.dt);  // and the next step's viscous term, in one pass
  r.penetrations = count_wall_penetrations(s_, map_);
  for (std::size_t i = 0; i < s_.size(); ++i) {
    if (outside_domain(i)) ++r.outside_domain;
  }
  const FluidInventory now = fluid_inventory(s_);
  r.fluid_particles = now.count;
  r.fluid_mass = now.mass;
  r.timings = ws_.timings;
  check_state(r);
  r.detectors = detectors_.read(s_, ws_.neighbours(), ws_.kernel().support_radius(), r.t);
  if (r.detectors.tripped != 0 && params_.detectors.action == DetectorAction::Stop) {
    std::ostringstream msg;
    msg << std::setprecision(4) << "step " << r.step << " (t = " << r.t << " s): ";
    const DetectorReadings& d = r.detectors;
    const DetectorParameters& lim = params_.detectors;
    // The first tripped detector names the failure; the message lists them all.
    FailureKind first = FailureKind::Overspeed;
    bool named = false;
    for (std::size_t k = 0; k < kMeasuredFailures.size(); ++k) {
      if (!d.has(k)) continue;
      if (!named) first = kMeasuredFailures[k];
      if (named) msg << "; ";
      named = true;
      switch (kMeasuredFailures[k]) {
        case FailureKind::Overspeed:
          msg << "overspeed: Vmax = " << d.speed_ratio << " U > " << lim.speed_factor << " U (U = sqrt(2 g H) = "
              << detectors_.reference_speed() << " m/s)";
          break;
        case FailureKind::Clustering:
          msg << "clustering: closest fluid pair " << d.closest_pair_dx << " dx < " << lim.closest_pair << " dx";
          break;
        case FailureKind::DensityDrift:
          msg << "density_drift: interior mean density moved " << 100 * d.density_drift << " % (limit "
              << 100 * lim.density_drift << " %)";
          break;
        case FailureKind::HydrostaticError:
          msg << "hydrostatic_error: RMS " << 100 * d.hydrostatic_error << " % of rho0 g H > "
              << 100 * lim.hydrostatic_error << " %";
          break;
        default:
          msg << "interior_surface: " << d.interior_surface << " free-surface flags 3 rows inside the water";
          break;
      }
    }
    msg << " (detectors.action = stop)";
    throw RunFailure(first, msg.str());
  }
  return r;
}

void Simulation::check_state(const StepReport& r) const {
  for (std::size_t i = 0; i < s_.size(); ++i) {
    if (!std::isfinite(s_.x[i]) || !std::isfinite(s_.y[i]) || !std::isfinite(s_.vx[i]) ||
        !std::isfinite(s_.vy[i]) || !std::isfinite(s_.p[i])) {
      std::ostringstream msg;
      msg << "step " << r.step << " (t = " << r.t << " s): " << to_string(s_.kind[i])
          << " particle " << i << " has a non-finite position, velocity or pressure";
      throw RunFailure(FailureKind::BlowUp, msg.str());
    }
  }
  if (r.fluid_particles + removed_total_ != initial_fluid_) {
    std::ostringstream msg;
    msg << "step " << r.step << " (t = " << r.t << " s): fluid particles not kept: " << r.fluid_particles
        << " inside + " << removed_total_ << " removed through the outflow != " << initial_fluid_ << " at the start";
    throw RunFailure(FailureKind::MassNotKept, msg.str());
  }
  // Both sums add N equal masses in some order: each is exact to N eps.
  const Real eps = std::numeric_limits<Real>::epsilon();
  const Real mass_tolerance = (static_cast<Real>(initial_fluid_) + 1) * eps * initial_mass_;
  if (std::abs(r.fluid_mass + mass_out_ - initial_mass_) > mass_tolerance) {
    std::ostringstream msg;
    msg << std::setprecision(12) << "step " << r.step << " (t = " << r.t << " s): fluid mass not kept: "
        << r.fluid_mass << " inside + " << mass_out_ << " out != " << initial_mass_
        << " kg/m at the start (rounding allows " << mass_tolerance << ")";
    throw RunFailure(FailureKind::MassNotKept, msg.str());
  }
  // The place: the first such particle, where it is and how fast it goes.
  auto first_where = [&](auto&& is_one) {
    std::ostringstream where;
    for (std::size_t i = 0; i < s_.size(); ++i) {
      if (!is_one(i)) continue;
      where << std::setprecision(4) << "; the first, fluid particle " << i << ", at (" << s_.x[i] << ", " << s_.y[i]
            << ") m moving at (" << s_.vx[i] << ", " << s_.vy[i] << ") m/s";
      break;
    }
    return where.str();
  };
  if (r.dt < params_.min_step) {
    std::size_t fastest = 0;
    Real v2 = -1;
    for (std::size_t i = 0; i < s_.size(); ++i) {
      const Real w2 = s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i];
      if (s_.kind[i] == ParticleKind::Fluid && w2 > v2) v2 = w2, fastest = i;
    }
    std::ostringstream msg;
    msg << std::setprecision(4) << "step " << r.step << " (t = " << r.t << " s): the time step fell to " << r.dt
        << " s, below run.min_step_fraction x numerics.dt = " << params_.min_step
        << " s: the run has blown up; the fastest, fluid particle " << fastest << ", at (" << s_.x[fastest] << ", "
        << s_.y[fastest] << ") m moving at " << std::sqrt(std::max<Real>(v2, 0)) << " m/s";
    throw RunFailure(FailureKind::BlowUp, msg.str());
  }
  if (r.outside_domain > params_.outside_limit) {
    std::ostringstream msg;
    msg << "step " << r.step << " (t = " << r.t << " s): " << r.outside_domain
        << " fluid particles have left the domain other than through an outflow (limit "
        << params_.outside_limit << ")" << first_where([&](std::size_t i) { return outside_domain(i); });
    throw RunFailure(FailureKind::LeftDomain, msg.str());
  }
  // The domain was laid for the water's reach (src/scene/domain_reach.hpp):
  // past it there are no solids, and the bound that set it has not held.
  auto past_reach = [&](std::size_t i) {
    return s_.kind[i] == ParticleKind::Fluid && (s_.x[i] > params_.reach_x || s_.y[i] > params_.reach_y);
  };
  if (std::isfinite(params_.reach_x) || std::isfinite(params_.reach_y)) {
    std::size_t past = 0;
    for (std::size_t i = 0; i < s_.size(); ++i) past += past_reach(i) ? 1 : 0;
    if (past > 0) {
      std::ostringstream msg;
      msg << std::setprecision(4) << "step " << r.step << " (t = " << r.t << " s): " << past
          << " fluid particles are " << reach_bound_text(params_.reach_x, params_.reach_y)
          << ", the reach the domain was laid for (domain.lay = reach: Ritter's front 2 sqrt(g H) for end_time)"
          << first_where(past_reach) << "; this flow outruns the bound: run it with domain.lay = scene";
      throw RunFailure(FailureKind::LeftDomain, msg.str());
    }
  }
  if (r.penetrations > params_.penetration_limit) {
    std::ostringstream msg;
    msg << "step " << r.step << " (t = " << r.t << " s): " << r.penetrations
        << " fluid particles have penetrated a wall (limit " << params_.penetration_limit << ")"
        << first_where([&](std::size_t i) { return inside_a_solid(s_, map_, i); })
        << (params_.penetrated == PenetrationResponse::Fail ? " (walls.penetrated = push_out would move it back)" : "");
    throw RunFailure(FailureKind::WallPenetration, msg.str());
  }
}

// Above the walls is not outside: the tank is open to the air, and spray
// thrown higher than its walls (the jet breaking on Fig. 5's end wall
// throws particles at 3-4 m/s upwards) falls back into it. Past the sides
// or below the bed, water has gone where it cannot go.
bool Simulation::outside_domain(std::size_t i) const {
  if (s_.kind[i] != ParticleKind::Fluid) return false;
  const Real margin = ws_.kernel().support_radius();
  return s_.x[i] < flow_box_.x0 - margin || s_.x[i] > flow_box_.x1 + margin || s_.y[i] < flow_box_.y0 - margin;
}

}  // namespace isph
