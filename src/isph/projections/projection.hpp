/**
# The two projection methods of §4, chosen by name

A projection advances the particles by one time step. The two of the paper
differ in two places only (§4.1, §4.2):
- where the intermediate positions r* come from: r_t + V_t dt (Eq. 9) for the
  divergence-free projection, r_t + V* dt (Eq. 18) for the density-invariant
  one;
- the source of the PPE: div V* / dt (Eq. 12) or the density change
  (Eq. 19, with the source of Eq. 20).

Each is a small class that lists its phases in order: a table of
(what it does, which equations, the StepWorkspace call that does it). The
step runs that table, and Fig. 1 of the paper, the flow chart of one step, is
drawn from the same table (reproduce/, target fig1), so the chart cannot
drift from the code. One virtual call per step selects the table; everything
inside a phase runs in the plain loops of StepWorkspace.
*/
#pragma once

#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "isph/diagnostics/error_index.hpp"
#include "isph/diagnostics/failure_detectors.hpp"
#include "isph/pressure/poisson_solver.hpp"
#include "isph/projections/step_workspace.hpp"
#include "isph/projections/time_step.hpp"

namespace isph {

/// What one step did (filled by advance and by Simulation::step).
struct StepReport {
  std::size_t step = 0;       ///< 1 for the first step
  Real t = 0;                 ///< time at the end of the step [s]
  Real dt = 0;
  Real courant = 0;           ///< Vmax dt / dx at the start of the step
  Real vmax = 0;              ///< largest fluid speed at the start [m/s]
  std::size_t surface_count = 0;  ///< fluid surface particles in the PPE
  PpeReport ppe;
  DensityErrorIndex error;    ///< Eq. (24) at the end of the step
  std::size_t penetrations = 0, outside_domain = 0;
  std::size_t pushed_out = 0;  ///< fluid particles pushed out of a solid (walls.penetrated = push_out)
  std::size_t removed = 0;    ///< fluid particles that left through the outflow this step
  std::size_t fluid_particles = 0;  ///< fluid particles inside at the end of the step
  /// What bounded dt (weakly_compressible only; an ISPH step is fixed or CFL, §3.6).
  StepLimit dt_limit = StepLimit::Cap;
  Real fluid_mass = 0;        ///< their mass [kg per metre of depth]
  DetectorReadings detectors;  ///< the measured failure detectors at the end of the step
  ShiftSummary shift;         ///< the shifting phase, if the step has one (particle_shifting.hpp)
  PhaseTimings timings;
};

/// One phase of a step, as the flow chart (Fig. 1) shows it.
struct StepPhase {
  std::string_view action;     ///< what it does, in the words of the chart
  std::string_view equations;  ///< where the paper has it
  void (*run)(StepWorkspace& ws, Real dt, StepReport& report);
};

/// The phases both projections run, word for word (the others differ in
/// their order or in the equations that name them).
namespace shared_phase {
inline constexpr StepPhase kKeepStart{"keep r_t and V_t", "",
                                      [](StepWorkspace& ws, Real, StepReport&) { ws.save_start_of_step(); }};
inline constexpr StepPhase kDensityAtPredicted{"neighbours and density rho* at r*", "§3.4, Eq. (2)",
                                               [](StepWorkspace& ws, Real, StepReport&) { ws.search_and_density(); }};
inline constexpr StepPhase kFreeSurface{"flag the free surface (P = 0)", "§3.5",
                                        [](StepWorkspace& ws, Real, StepReport& r) {
                                          r.surface_count = ws.flag_free_surface();
                                        }};
inline constexpr StepPhase kSolvePressure{"assemble and solve the PPE for P_{t+1}", "Eq. (27) or (28)",
                                          [](StepWorkspace& ws, Real, StepReport& r) { r.ppe = ws.solve_pressure(); }};
inline constexpr StepPhase kStateAtNew{"neighbours, density and free surface at r_{t+1}", "§3.4, §3.5",
                                       [](StepWorkspace& ws, Real, StepReport&) {
                                         ws.search_and_density();
                                         ws.flag_free_surface();
                                       }};
}  // namespace shared_phase

class Projection {
 public:
  virtual ~Projection() = default;
  [[nodiscard]] virtual std::string_view name() const = 0;
  /// The phases of one step, in the order they run.
  [[nodiscard]] virtual std::span<const StepPhase> phases() const = 0;
  /// The step to take from the current state, whose fastest fluid particle
  /// moves at r.vmax: §3.6 (fixed, or CFL-adaptive) for the projections.
  /// An explicit scheme overrides it (its limits need the accelerations at
  /// t, which it keeps for its first phase) and records in r what bound it.
  [[nodiscard]] virtual Real time_step(StepWorkspace& ws, StepReport& r) const {
    const IsphParameters& p = ws.parameters();
    return choose_time_step(p.time, p.dx, r.vmax);  // Eq. (§3.6a)
  }
  /// Advance from t to t + dt: run the phases in order. On entry the
  /// workspace's neighbours and densities belong to the current positions;
  /// on exit they belong to the new positions, free-surface flags included.
  // book: advance
  void advance(StepWorkspace& ws, Real dt, StepReport& report) const {
    for (const StepPhase& phase : phases()) phase.run(ws, dt, report);
  }
  // book: end advance
};

/// The shifting phase of an extension (particle_shifting.hpp), one per method.
namespace shifting_phase {
inline constexpr StepPhase kLind2012{"shift r_{t+1} down the concentration gradient (Fickian)",
                                     "[Lind2012, Eqs. (21)-(24)]",
                                     [](StepWorkspace& ws, Real dt, StepReport& r) { r.shift = ws.shift_particles(dt); }};
inline constexpr StepPhase kXu2009{"shift r_{t+1} away from near neighbours", "[Xu2009, Eqs. (34), (35)]",
                                   [](StepWorkspace& ws, Real dt, StepReport& r) { r.shift = ws.shift_particles(dt); }};
}  // namespace shifting_phase

/// A projection with a shifting phase: its phases with the shift inserted
/// after the move to r_{t+1}, before the last phase (the search, density and
/// free surface at the new positions, kStateAtNew), built once at
/// construction. The projection's own table is not changed, so with
/// shifting `none` (make_projection then returns the projection itself) the
/// step and Fig. 1 are the paper's.
class ShiftedProjection final : public Projection {
 public:
  ShiftedProjection(std::unique_ptr<Projection> inner, const StepPhase& shift);
  [[nodiscard]] std::string_view name() const override { return inner_->name(); }
  [[nodiscard]] std::span<const StepPhase> phases() const override { return phases_; }

 private:
  std::unique_ptr<Projection> inner_;
  std::vector<StepPhase> phases_;
};

/// "divergence_free" (§4.1) or "density_invariant" (§4.2); throws
/// std::invalid_argument naming the known ones otherwise. With a shifting
/// method other than none, the projection wrapped in ShiftedProjection.
[[nodiscard]] std::unique_ptr<Projection> make_projection(std::string_view name,
                                                          ShiftingMethod shifting = ShiftingMethod::None);

}  // namespace isph
