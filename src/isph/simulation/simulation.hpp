/**
# A simulation: the time loop of Fig. 1

`Simulation` owns the particles of a scene and advances them one step at a
time with the projection named in the parameters. After each step it checks
the state and refuses to go on from a broken one:
- a NaN or infinite position, velocity or pressure;
- more fluid particles inside a solid than `penetration_limit` (with
  `penetrated = push_out` such particles are first mirrored back out
  through the nearest face, and counted: boundaries.hpp, errata E-22);
- more fluid particles outside the flow domain (past its sides or below
  its bed; the top is open air), other than through the outflow, than
  `outside_limit` (water lost where it cannot go);
- a PPE that is singular or does not converge (from the solver);
- a step shorter than `min_step` (run.min_step_fraction of numerics.dt):
  the step's limits then follow a particle no flow of the scene moves like;
- a fluid particle past the reach the domain was laid for (`reach_x`,
  `reach_y`: src/scene/domain_reach.hpp), where no solid was laid;
- fluid lost or made: the fluid particles inside plus those removed
  through the outflow must stay the initial count, and their mass the
  initial mass (to the rounding of the two sums, (N + 1) eps relative).
Each of these throws `RunFailure` naming the step, the time and the cause,
and its kind (failure_detectors.hpp); so do the measured detectors of
failure_detectors.hpp when the scene says `detectors.action = stop`
(otherwise their readings and trips are in each StepReport);
the state the simulation holds is then that of the failed step, and the
caller keeps the last good output (src/scene/run_scene.hpp writes it).

Fluid particles past the outflow (`outflow_x`) are removed after the step
and counted with their mass; those still outside the flow domain by more
than the kernel support are counted as `outside_domain`; a particle above
the walls is spray in the air, not outside.
*/
#pragma once

#include <memory>
#include <stdexcept>

#include "isph/boundaries/boundaries.hpp"
#include "isph/diagnostics/failure_detectors.hpp"
#include "isph/projections/isph_parameters.hpp"
#include "isph/sph/particles.hpp"
#include "isph/sph/thread_choice.hpp"
#include "isph/projections/projection.hpp"
#include "isph/projections/step_workspace.hpp"

namespace isph {

/// Everything a step reads that an earlier step wrote: with it a new
/// Simulation of the same parameters continues bit for bit as the one that
/// saved it would have (scene/checkpoint.hpp writes it to a file). The
/// workspace's neighbours, densities and free-surface flags are not here:
/// they are a function of the positions, recomputed on restore, as every step
/// ends by recomputing them (projection.hpp, kStateAtNew).
struct SimulationState {
  ParticleSet particles;
  BoundaryMap map;  ///< renumbered as particles leave through the outflow
  Real time = 0;
  std::size_t steps = 0, removed_total = 0;
  Real mass_out = 0;
  PressurePoissonSolver::CarriedState ppe;
};

/// The same state by reference, for a checkpoint written without a copy
/// (valid until the next step).
struct SimulationStateView {
  const ParticleSet& particles;
  const BoundaryMap& map;
  Real time = 0;
  std::size_t steps = 0, removed_total = 0;
  Real mass_out = 0;
  PressurePoissonSolver::CarriedStateView ppe;
};

class Simulation {
 public:
  /// `flow_box` is the flow domain in metres (x0, y0, x1, y1).
  Simulation(ParticleSet particles, BoundaryMap map, IsphParameters params,
             BoundaryMap::Box flow_box);

  /// Advance one step; throws RunFailure on a broken state. On every
  /// thread or on this one alone, whichever the last steps found faster
  /// (isph/sph/thread_choice.hpp; the same bits either way).
  StepReport step();

  /// A copy of the state between two steps.
  [[nodiscard]] SimulationState state() const;
  [[nodiscard]] SimulationStateView state_view() const;
  /// Continue from a saved state (of a Simulation with these parameters).
  /// Throws std::invalid_argument if its densities or free-surface flags are
  /// not those of its positions (a state from another build or scene).
  void restore(SimulationState state);

  [[nodiscard]] const ParticleSet& particles() const { return s_; }
  [[nodiscard]] ParticleSet& particles() { return s_; }
  [[nodiscard]] const BoundaryMap& boundary() const { return map_; }
  [[nodiscard]] const IsphParameters& parameters() const { return params_; }
  [[nodiscard]] const StepWorkspace& workspace() const { return ws_; }
  [[nodiscard]] Real time() const { return t_; }
  [[nodiscard]] std::size_t steps() const { return steps_; }
  [[nodiscard]] std::string_view projection_name() const { return projection_->name(); }
  [[nodiscard]] std::size_t removed_total() const { return removed_total_; }
  [[nodiscard]] Real mass_out() const { return mass_out_; }  ///< [kg per metre of depth]
  [[nodiscard]] std::size_t initial_fluid() const { return initial_fluid_; }
  [[nodiscard]] Real initial_fluid_mass() const { return initial_mass_; }  ///< [kg per metre of depth]
  [[nodiscard]] const FailureDetectors& detectors() const { return detectors_; }
  /// Steps that chose their threads, and of them those run on every thread.
  [[nodiscard]] const ThreadChoice& thread_choice() const { return thread_choice_; }

 private:
  StepReport advance_one_step();
  void check_state(const StepReport& r) const;
  /// A fluid particle more than a kernel support past the sides or below the
  /// bed of the flow's box (above it is open air: not outside).
  [[nodiscard]] bool outside_domain(std::size_t i) const;

  ParticleSet s_;
  BoundaryMap map_;
  IsphParameters params_;
  BoundaryMap::Box flow_box_;
  StepWorkspace ws_;
  std::unique_ptr<Projection> projection_;
  Real t_ = 0;
  std::size_t steps_ = 0;
  std::size_t removed_total_ = 0;
  Real mass_out_ = 0;
  std::size_t initial_fluid_ = 0;
  Real initial_mass_ = 0;
  FailureDetectors detectors_;
  ThreadChoice thread_choice_;
};

/// The fluid particles and mass of a set (fluid kind only).
struct FluidInventory {
  std::size_t count = 0;
  Real mass = 0;
};
[[nodiscard]] FluidInventory fluid_inventory(const ParticleSet& s);

}  // namespace isph
