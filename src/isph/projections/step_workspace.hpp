/**
# The phases of one ISPH step (Fig. 1)

Both projections are made of the same phases, in a different order. This
class holds the shared state of a step (start-of-step copies, accelerations,
densities, the PPE) and runs one phase per call, timing each; the two
projection classes are short sequences of these calls that read like the
paper's equations (projection_divergence_free.cpp, projection_density_invariant.cpp).

Conventions inside a step: s.vx, s.vy hold V_t, then V*, then V_{t+1};
s.x, s.y hold r_t, then r*, then r_{t+1}; s.rho holds the summation density
(Eq. 2) of fluid particles at the positions of the last search and rho0 for
wall and dummy particles (rigid: they enter Eqs. (4), (27), (28) with the
nominal density, errata E-11). Under the weakly compressible scheme the fluid
density is a state of its own, carried by the continuity equation: the
search then leaves fluid s.rho as it is and computes the summation density
only for the free-surface flags and E_d (scheme_weakly_compressible.hpp).
*/
#pragma once

#include <chrono>
#include <span>
#include <vector>

#include "isph/boundaries/boundaries.hpp"
#include "isph/diagnostics/error_index.hpp"
#include "isph/projections/isph_parameters.hpp"
#include "isph/sph/kernel.hpp"
#include "isph/sph/neighbour_search.hpp"
#include "isph/sph/particles.hpp"
#include "isph/pressure/poisson_solver.hpp"

namespace isph {

/// Wall-clock seconds spent per phase (accumulated over a step): search
/// (cells and neighbour lists), density (summation density, free-surface
/// flags), ppe_assembly (the PPE's matrix and its right-hand side, the
/// source), ppe_solve, update (forces, velocity and position updates,
/// shifting, E_d). What a step does besides (the time step, counts and
/// checks, the failure detectors) and the outputs are in none of them.
struct PhaseTimings {
  double search = 0, density = 0, ppe_assembly = 0, ppe_solve = 0, update = 0;
  [[nodiscard]] double total() const { return search + density + ppe_assembly + ppe_solve + update; }
  PhaseTimings& operator+=(const PhaseTimings& o) {
    search += o.search;
    density += o.density;
    ppe_assembly += o.ppe_assembly;
    ppe_solve += o.ppe_solve;
    update += o.update;
    return *this;
  }
};

/// The arrays of the explicit (weakly compressible) step: the state at the
/// start of the step and the rates d(V)/dt, d(rho)/dt of its last evaluation.
struct ExplicitStepArrays {
  std::vector<Real> x0, y0, vx0, vy0, rho0;  ///< r, V, rho at t
  std::vector<Real> ax, ay, drho;            ///< dV/dt, drho/dt
  Real amax = 0;                              ///< largest fluid |dV/dt| of the last evaluation
};

class StepWorkspace {
 public:
  StepWorkspace(const IsphParameters& params, ParticleSet& s, const BoundaryMap& map);

  /// §3.4 + Eq. (2): neighbours and summation density at the current
  /// positions; fluid s.rho takes the summation density (incompressible
  /// scheme only: under the weakly compressible one it keeps its own).
  void search_and_density();
  /// Eqs. (10)/(16): a = g + (mu/rho) lap V_t (Eq. 6) + wall repulsion, at r_t.
  void body_and_viscous_acceleration(Real dt);
  /// Keep r_t and V_t for the final position update.
  void save_start_of_step();
  /// Eqs. (11)/(17): V* = V_t + a dt (fluid particles).
  void predict_velocity(Real dt);
  /// Eq. (9) (with V_t) or Eq. (18) (with V*): r* = r_t + V dt.
  enum class PredictWith { StartVelocity, PredictedVelocity };
  void predict_positions(PredictWith which, Real dt);
  /// §3.5: flag the free surface at the current positions; returns the
  /// number of fluid surface particles.
  std::size_t flag_free_surface();
  /// The right-hand side b of the PPE (filled by the projection).
  std::vector<Real>& source() { return source_; }
  /// §4: assemble Eq. (27)/(28) and solve for P with the current source.
  PpeReport solve_pressure();
  /// Eqs. (13)-(14)/(21)-(22): V_{t+1} = V* - dt (1/rho*) grad P, doubled at the surface.
  void correct_velocity(Real dt);
  /// Eqs. (15)/(23): r_{t+1} = r_t + (V_t + V_{t+1}) dt / 2.
  void update_positions(Real dt);
  /// An extension (particle_shifting.hpp): shift the fluid particles by the
  /// method of parameters().shifting, with the neighbour list of the last
  /// search (at r*) and the surface flags of the step; none: nothing moves.
  ShiftSummary shift_particles(Real dt);
  /// Eq. (24) at the current state, after search_and_density and flag_free_surface.
  /// E_d of Eq. (24) for the state at the end of a step, and, in the same
  /// pass over the pairs, the viscous acceleration of that state: the one
  /// the next step starts from, which body_and_viscous_acceleration then
  /// takes instead of computing it again (unless a search came between).
  /// The bits are those of the two passes apart; one pass instead of two
  /// saved 4.5 % of the dam break's run and 3.5 % of the gate's (ab_timing.py).
  [[nodiscard]] DensityErrorIndex error_index_and_next_viscous(Real dt);

  [[nodiscard]] const NeighbourList& neighbours() const { return nl_; }
  [[nodiscard]] const CubicSplineKernel2D& kernel() const { return kernel_; }

  /// F_ij = (dW/dr)/r of every pair of neighbours() at the present
  /// positions, kept by the density pass of each search (density_summation,
  /// which evaluates W_ij and F_ij from the pair's one square root and one
  /// branch of the kernel) for the passes that follow at the same positions
  /// over the same list and would compute them again: the PPE source of
  /// Eq. (25), the PPE rows, the pressure gradient, and the viscous term and
  /// continuity rate of the error index (sph_operators.hpp: the same bits).
  /// Measured, kept for the rows and the gradient (by the source's pass
  /// then): the dam break on one thread 0.860 of its time, the gate of
  /// Table 1 0.879 (ab_timing.py, 3-5 alternating runs). Kept by the
  /// density pass instead, for the source and the error index as well:
  /// 0.921 of that (the dam break, 4 runs), 0.927 (the gate at 2e4
  /// particles), 0.944 (the tank at rest at 3.7e4), 3 runs each, one thread,
  /// the same bits. Empty when not kept: a move since the search, or more
  /// pairs than kPairFMaxBytes holds.
  [[nodiscard]] std::span<const Real> pair_F() const {
    return pair_F_state_ == PairFState::kept ? std::span<const Real>(pair_F_) : std::span<const Real>{};
  }
  /// At most this much memory for pair_F (8 B a pair, about 170 B a
  /// particle): the tank of 1.01e6 particles peaked at 898 B a particle
  /// without it and at 1058 B with it (/usr/bin/time -v), over the 1 KiB a
  /// particle the suite keeps to at 1e6, so from about 4e5 particles on the
  /// pairs' F are computed in each pass instead. The bits are the same
  /// either way; only time and memory differ.
  static constexpr std::size_t kPairFMaxBytes = std::size_t{64} << 20;
  [[nodiscard]] const std::vector<Real>& summation_density() const { return rho_sum_; }
  [[nodiscard]] const PressurePoissonSolver& ppe() const { return ppe_; }
  [[nodiscard]] PressurePoissonSolver& ppe() { return ppe_; }
  [[nodiscard]] const IsphParameters& parameters() const { return params_; }
  [[nodiscard]] ParticleSet& particles() { return s_; }
  [[nodiscard]] const BoundaryMap& boundary() const { return map_; }

  PhaseTimings timings;  ///< reset by the caller at the start of a step
  /// Run `work` and add its wall-clock time to `phase` of timings (for the
  /// projections' own passes: the PPE source counts to ppe_assembly).
  template <class Work>
  void timed(double PhaseTimings::*phase, Work&& work) {
    const auto t0 = Clock::now();
    work();
    timings.*phase += since(t0);
  }
  ExplicitStepArrays explicit_step;  ///< weakly compressible scheme only

 private:
  using Clock = std::chrono::steady_clock;
  /// Particles [first_dummy(), N) are dummies: they need no neighbour list.
  [[nodiscard]] std::size_t first_dummy() const;
  /// The array for the density pass to fill (one entry per pair), or empty
  /// over the budget; pair_F_kept() after the pass makes it pair_F().
  std::span<Real> pair_F_to_fill();
  void pair_F_kept();
  static double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  }

  const IsphParameters& params_;
  ParticleSet& s_;
  const BoundaryMap& map_;
  CubicSplineKernel2D kernel_;
  CellLinkedList cells_;
  NeighbourList nl_;
  PressurePoissonSolver ppe_;
  std::vector<Real> rho_sum_, x0_, y0_, vx0_, vy0_, ax_, ay_, source_;  // ax_, ay_ also hold grad P
  std::vector<Real> shift_x_, shift_y_;  // the shifts of one shifting phase
  std::vector<Real> rate_;  // continuity rates of the error index's pass
  bool viscous_ready_ = false;  // ax_, ay_ hold the viscous term of the present state
  std::vector<Real> pair_F_;    // see pair_F()
  // kept: pair_F_ holds the F_ij of the present positions and list;
  // being_filled: handed out by pair_F_to_fill for them, not yet kept.
  enum class PairFState { dropped, being_filled, kept };
  PairFState pair_F_state_ = PairFState::dropped;
};

}  // namespace isph
