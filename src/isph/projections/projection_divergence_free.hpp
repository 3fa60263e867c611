/**
# §4.1 Projection method (1): divergence-free velocity [CumminsRudman1999]

    r*      = r_t + V_t dt                                  Eq. (9)
    dV*     = (g + nu lap V) dt,   V* = V_t + dV*           Eqs. (10), (11)
    div((1/rho*) grad P_{t+1}) = div V* / dt                Eq. (12), discretised as Eq. (25)
    dV**    = -(1/rho*) grad P_{t+1} dt, V_{t+1} = V* + dV**   Eqs. (13), (14)
    r_{t+1} = r_t + (V_t + V_{t+1}) dt / 2                  Eq. (15)

The pressure gradient is doubled at free-surface particles (§3.5).
*/
#pragma once

#include "isph/projections/projection.hpp"

namespace isph {

class DivergenceFreeProjection final : public Projection {
 public:
  [[nodiscard]] std::string_view name() const override { return "divergence_free"; }
  [[nodiscard]] std::span<const StepPhase> phases() const override;
  /// Eq. (12) with Eq. (25) for the state in the workspace (r*, V*, rho*).
  static void build_source(StepWorkspace& ws, Real dt);
};

}  // namespace isph
