/**
# §3.6 The time step

The paper bounds the time step by a Courant condition on the particle
spacing l0 and the largest particle speed,

    dt <= alpha l0 / Vmax,   alpha in [0.1, 0.5]          Eq. (§3.6a)

and runs its gate with a fixed dt = 0.001 s. Both are offered: a fixed dt,
or dt = min(dt_max, alpha l0 / Vmax) re-evaluated every step. Either way the
Courant number C = Vmax dt / l0 is reported every step, so a fixed-dt run
shows how close it came to the bound.
*/
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "isph/sph/types.hpp"

namespace isph {

struct TimeStepParameters {
  bool adaptive = false;  ///< false: dt = dt_fixed; true: CFL with alpha, capped by dt_max
  Real dt_fixed = 0.001;  ///< [s], the paper's
  Real alpha = 0.25;      ///< Eq. (§3.6a)
  Real dt_max = 0.001;    ///< [s] cap of the adaptive step (and its value at rest)
};

/// Eq. (§3.6a): the step to take from a state whose fastest particle moves
/// at vmax [m/s], with particle spacing l0 [m].
[[nodiscard]] inline Real choose_time_step(const TimeStepParameters& p, Real l0, Real vmax) {
  if (!p.adaptive) return p.dt_fixed;
  if (!(vmax > 0.0)) return p.dt_max;
  return std::min(p.dt_max, p.alpha * l0 / vmax);
}

/// Courant number C = Vmax dt / l0.
[[nodiscard]] inline Real courant_number(Real dt, Real l0, Real vmax) { return vmax * dt / l0; }

}  // namespace isph
