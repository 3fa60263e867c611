/**
# Where a run fails: the failure detectors, by name

A run of an SPH method does not fail in one way. It can blow up (a NaN, or
a speed no flow of the scene can reach), push water through a wall, lose
water out of the domain, let particles cluster in pairs, drift in density
(the water compresses or dilates), lose the hydrostatic pressure of a tank
at rest, stall in its pressure solve, or flag free-surface particles deep
inside the water (the surface criterion has stopped seeing the surface).
Each of these is a *named* failure here, so that a stability map can say
not only when a method failed but how (../paper/chapters/stability.md).

Two kinds:
- **hard** failures, which stop the run always (the state cannot be
  stepped on, or water was lost): `blow_up` (a non-finite position,
  velocity or pressure, or the cell grid of a blown-up cloud),
  `wall_penetration`, `left_domain`, `mass_not_kept`, `solver_failure`
  (the PPE singular or not converged), `step_limit` (run.max_steps);
- **measured** failures, evaluated every step from readings written to
  steps.csv; they stop the run only when the scene says so
  (`detectors.action = stop`), otherwise the first step at which each trips
  is recorded in run.json and the run goes on. The reproduction runs the
  paper's configuration, which clusters and drifts (the soak chapter
  measures it), so recording is the default there; the stability map stops.
  - `overspeed`: the largest fluid speed above `detectors.speed_factor`
    (5) times U = sqrt(2 g H), H the scene's water depth: no flow of a
    column of height H released under gravity reaches it;
  - `clustering`: the closest pair of fluid particles nearer than
    `detectors.closest_pair` (0.3) dx: two particles in one lattice cell;
  - `density_drift`: the mean summation density (Eq. 2) of the interior
    (not free-surface) fluid particles more than `detectors.density_drift`
    (1 %) from its value at t = 0, relative (the surface particles' deficient
    sums are left out: their number changes with the flow);
  - `hydrostatic_error` (scenes at rest only, `detectors.at_rest`): the RMS
    over the interior fluid particles of P - rho0 g (y_s - y), y_s half a
    spacing above the top row at t = 0, above `detectors.hydrostatic_error`
    (5 %) of rho0 g y_s, once the time at the end of the step exceeds
    `detectors.hydrostatic_after_time` [s] (0: from the first step). A
    configuration whose pressure starts at zero, as E-13's does, reads far
    above the limit over its first steps (9700 % at step 1 with projection 2
    at C = 0.05, H/dx = 43), and the reading stays above 5 % for a number
    of steps that grows only slowly as the step shrinks (the first 11 at
    C = 0.4, 25 at C = 0.05), so the start-up lasts less *time* at a
    smaller step (11 ms and 3 ms). An allowance in steps, as this was first, therefore
    covered 20 ms at C = 0.4 and 2.4 ms at C = 0.05, where it tripped in the
    start-up; one in time covers the start-up at every step;
  - `interior_surface`: a fluid particle flagged as free surface with water
    or solid on every side 3 rows deep: the centroid of the particles
    (of every kind) within 3.5 dx of it lies within 0.1 dx of it. A particle
    k rows below a flat surface has the rows above it missing from that
    disc when k < 3 (the centroid moves down by 0.26 dx at k = 2 on the
    lattice), and none when k >= 3; so the test is geometric, not another
    density threshold. A count of such particles at or above
    `detectors.interior_surface` (1) trips it. Not read for the weakly
    compressible scheme, whose pressure does not depend on the flags.
*/
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "isph/sph/named_choice.hpp"
#include "isph/sph/neighbour_search.hpp"
#include "isph/sph/particles.hpp"
#include "isph/sph/types.hpp"

namespace isph {

enum class FailureKind {
  BlowUp,
  WallPenetration,
  LeftDomain,
  MassNotKept,
  SolverFailure,
  StepLimit,
  Overspeed,
  Clustering,
  DensityDrift,
  HydrostaticError,
  InteriorSurface,
};
inline constexpr NameTable<FailureKind, 11> kFailureKinds{{{"blow_up", FailureKind::BlowUp},
                                                           {"wall_penetration", FailureKind::WallPenetration},
                                                           {"left_domain", FailureKind::LeftDomain},
                                                           {"mass_not_kept", FailureKind::MassNotKept},
                                                           {"solver_failure", FailureKind::SolverFailure},
                                                           {"step_limit", FailureKind::StepLimit},
                                                           {"overspeed", FailureKind::Overspeed},
                                                           {"clustering", FailureKind::Clustering},
                                                           {"density_drift", FailureKind::DensityDrift},
                                                           {"hydrostatic_error", FailureKind::HydrostaticError},
                                                           {"interior_surface", FailureKind::InteriorSurface}}};
[[nodiscard]] inline const char* to_string(FailureKind k) { return name_of(k, kFailureKinds); }

/// The measured detectors, in the order of their bit in DetectorReadings::tripped.
inline constexpr std::array<FailureKind, 5> kMeasuredFailures{FailureKind::Overspeed, FailureKind::Clustering,
                                                              FailureKind::DensityDrift,
                                                              FailureKind::HydrostaticError,
                                                              FailureKind::InteriorSurface};

/// A run that cannot go on: what() says the step, the time and the cause,
/// kind() names the failure.
class RunFailure : public std::runtime_error {
 public:
  RunFailure(FailureKind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  [[nodiscard]] FailureKind kind() const { return kind_; }

 private:
  FailureKind kind_;
};

enum class DetectorAction { Record, Stop };
inline constexpr NameTable<DetectorAction, 2> kDetectorActions{
    {{"record", DetectorAction::Record}, {"stop", DetectorAction::Stop}}};
[[nodiscard]] inline DetectorAction detector_action_from_name(std::string_view name) {
  return choose_by_name("detector action", name, kDetectorActions);
}

struct DetectorParameters {
  DetectorAction action = DetectorAction::Record;
  Real depth = 0.15;             ///< H [m]: U = sqrt(2 g H)
  Real speed_factor = 5;         ///< overspeed above speed_factor U
  Real closest_pair = 0.3;       ///< clustering below this many dx
  Real density_drift = 0.01;     ///< relative
  bool at_rest = false;          ///< the scene is a tank at rest: the hydrostatic detector is on
  Real hydrostatic_error = 0.05; ///< RMS, relative to rho0 g y_s
  Real hydrostatic_after_time = 0;  ///< [s] the hydrostatic detector trips only at t beyond this
  std::size_t interior_surface = 1;  ///< this many deep surface flags trip it
  /// false for a method that sets no pressure from the flags (the weakly
  /// compressible scheme): interior_surface is then not read.
  bool surface_flags_used = true;
};

/// What the detectors read at the end of a step (steps.csv's columns).
struct DetectorReadings {
  Real speed_ratio = 0;        ///< Vmax / U
  Real closest_pair_dx = 0;    ///< closest fluid pair within the kernel support, in dx (support / dx if none)
  Real density_drift = 0;      ///< relative, signed
  Real hydrostatic_error = 0;  ///< relative RMS (0 unless at_rest)
  std::size_t interior_surface = 0;  ///< surface flags 3 rows deep
  unsigned tripped = 0;        ///< bit k: kMeasuredFailures[k] tripped at this step
  [[nodiscard]] bool has(std::size_t k) const { return ((tripped >> k) & 1U) != 0; }
  /// The names of the tripped detectors joined by '|' ("" if none).
  [[nodiscard]] std::string tripped_names() const;
};

/// The detectors of one run: what they compare with (taken from the state at
/// t = 0) and the evaluation at the end of each step.
class FailureDetectors {
 public:
  FailureDetectors() = default;
  /// `s` at t = 0 with its densities and free-surface flags computed.
  FailureDetectors(const DetectorParameters& p, const ParticleSet& s, Real dx, Real rho0, Real g);

  /// Evaluate at the end of a step, at time `t` [s] (t > 0): `nl` the
  /// neighbours of the current positions (support `support` [m]).
  [[nodiscard]] DetectorReadings read(const ParticleSet& s, const NeighbourList& nl, Real support, Real t) const;

  [[nodiscard]] const DetectorParameters& parameters() const { return p_; }
  [[nodiscard]] Real reference_speed() const { return u_; }  ///< U = sqrt(2 g H) [m/s]

 private:
  DetectorParameters p_;
  Real dx_ = 0, rho0_ = 0, g_ = 0, u_ = 0;
  Real interior_density0_ = 0;  ///< mean interior summation density at t = 0
  Real y_surface_ = 0;          ///< y_s of the hydrostatic reading [m]
};

/// Interior surface flags: fluid particles flagged free surface whose disc of
/// radius 3.5 dx (particles of every kind) has its centroid within 0.1 dx of
/// them. Exposed for its test.
[[nodiscard]] std::size_t count_interior_surface_flags(const ParticleSet& s, Real dx);

}  // namespace isph
