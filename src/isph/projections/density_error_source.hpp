/**
# The density error as a PPE source term (Eq. 19), with the surface completed

Shao & Lo's source asks the step to bring the density back to rho0,

    b_i = (rho0 - rho*_i) / (rho0 dt^2)                            Eq. (19)

with rho* the summation density (Eq. 2) at the predicted positions. It is
projection 2's source with `method.density_source = shao_lo_2003`, and the
density term that `method.density_correction` adds to projection 1's
velocity-divergence source (below). A surface particle's rho* reads its
one-sided support as a deficit; how the air is counted depends on the
surface condition (free_surface_pressure.hpp):

- `dirichlet_on_particles`: surface particles are not unknowns; their b is
  never read;
- `air_ghost`: the completed support is taken as the lattice density: b = 0
  at surface particles;
- `air_ghost_extrapolated`: the ghosts on the empty lattice sites are
  counted (`add_empty_site_density`), so a surface row keeps a density
  feedback of its own.

## Projection 1 with a density term (`method.density_correction`, errata E-13)
The velocity-divergence source of Eq. (25) (and Eq. 20, the same by §5)
sees no density error: a tank at rest compresses its top rows, first order
in dt, and lets go after 0.2 s. `relaxed` adds gamma times Eq. (19) to it,

    b_i = div V*_i / dt + gamma (rho0 - rho*_i) / (rho0 dt^2),

and gamma follows from the trapezoid of Eq. (15). For a small density error
e_n and a velocity divergence d_n = rho dt div V_n (both relative), one step
from a state at rest but for them gives rho* = e_n - d_n at r* (Eq. 9),
d_{n+1} = gamma (e_n - d_n) from the PPE, and e_{n+1} = e_n - (d_n +
d_{n+1})/2 from Eq. (15): the map

    (e, d) -> ((1 - gamma/2) e + (gamma - 1)/2 d,  gamma e - gamma d),

with trace 1 - 3 gamma/2 and determinant -gamma/2. It is stable for
0 < gamma < 1 (an eigenvalue -1 at gamma = 1: the full correction of
Eq. 19 on top of Eq. 25 rings undamped, measured with the gain changed:
10-84 % RMS at 0.05 s in the tank) and its spectral radius is smallest, 1/sqrt(3) = 0.58 per step, at
gamma = 2/3, where the trace vanishes. `relaxed` uses gamma = 2/3.
*/
#pragma once

#include <span>
#include <string_view>

#include "isph/pressure/ppe_source.hpp"
#include "isph/projections/step_workspace.hpp"
#include "isph/sph/types.hpp"

namespace isph {

/// b_i += weight (rho0 - rho*_i) / (rho0 dt^2), rho* the workspace's
/// summation density with the surface completed as the header says.
void add_density_error_source(StepWorkspace& ws, Real dt, Real weight, std::span<Real> b);

}  // namespace isph
