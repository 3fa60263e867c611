/**
# §4.2 Projection method (2): density-invariant [ShaoLo2003]

    dV*     = (g + nu lap V) dt,   V* = V_t + dV*           Eqs. (16), (17)
    r*      = r_t + V* dt                                   Eq. (18)
    div((1/rho*) grad P_{t+1}) = (rho0 - rho*)/(rho0 dt^2)  Eq. (19)
        with the source of [AtaieAshtianiShobeyri2008], Eq. (20) = Eq. (26),
        or Shao & Lo's own rho* by summation (`density_source`)
    dV**    = -(1/rho*) grad P_{t+1} dt, V_{t+1} = V* + dV**   Eqs. (21), (22)
    r_{t+1} = r_t + (V_t + V_{t+1}) dt / 2                  Eq. (23)
*/
#pragma once

#include "isph/projections/projection.hpp"

namespace isph {

class DensityInvariantProjection final : public Projection {
 public:
  [[nodiscard]] std::string_view name() const override { return "density_invariant"; }
  [[nodiscard]] std::span<const StepPhase> phases() const override;
  /// Eq. (19) with the chosen source, for the state in the workspace.
  static void build_source(StepWorkspace& ws, Real dt);
};

}  // namespace isph
