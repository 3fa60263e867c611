#include "isph/projections/projection_density_invariant.hpp"

#include <algorithm>

#include "isph/projections/density_error_source.hpp"
#include "isph/pressure/ppe_source.hpp"

namespace isph {

void DensityInvariantProjection::build_source(StepWorkspace& ws, Real dt) {
  ws.timed(&PhaseTimings::ppe_assembly, [&] {
    auto& s = ws.particles();
    const auto& p = ws.parameters();
    ws.source().resize(s.size());
    if (p.density_source == DensitySource::AtaieAshtianiShobeyri2008) {
      ppe_source_density_invariant_aas2008(s, ws.neighbours(), ws.kernel(), s.vx, s.vy,
                                           p.fluid.rho0, dt, ws.source());  // Eq. (20)
    } else {
      std::fill(ws.source().begin(), ws.source().end(), 0.0);
      add_density_error_source(ws, dt, 1.0, ws.source());  // Eq. (19), surface as the condition says
    }
  });
}

namespace {
using PredictWith = StepWorkspace::PredictWith;
// book: phases_density_invariant
// The phases of Fig. 1 for projection (2), in order.
constexpr StepPhase kPhases[] = {
    {"body and viscous acceleration at r_t", "Eq. (16)",
     [](StepWorkspace& ws, Real dt, StepReport&) { ws.body_and_viscous_acceleration(dt); }},
    shared_phase::kKeepStart,
    {"predict velocity V* = V_t + dV*", "Eqs. (16), (17)",
     [](StepWorkspace& ws, Real dt, StepReport&) { ws.predict_velocity(dt); }},
    {"predict positions r* = r_t + V* dt", "Eq. (18)",
     [](StepWorkspace& ws, Real dt, StepReport&) { ws.predict_positions(PredictWith::PredictedVelocity, dt); }},
    shared_phase::kDensityAtPredicted,
    shared_phase::kFreeSurface,
    {"PPE source (rho0 - rho*) / (rho0 dt^2)", "Eqs. (19), (20), (26)",
     [](StepWorkspace& ws, Real dt, StepReport&) { DensityInvariantProjection::build_source(ws, dt); }},
    shared_phase::kSolvePressure,
    {"correct velocity V_{t+1} = V* - dt grad P / rho*", "Eqs. (21), (22)",
     [](StepWorkspace& ws, Real dt, StepReport&) { ws.correct_velocity(dt); }},
    {"move r_{t+1} = r_t + (V_t + V_{t+1}) dt / 2", "Eq. (23)",
     [](StepWorkspace& ws, Real dt, StepReport&) { ws.update_positions(dt); }},
    shared_phase::kStateAtNew,
};
// book: end phases_density_invariant
}  // namespace

std::span<const StepPhase> DensityInvariantProjection::phases() const { return kPhases; }

}  // namespace isph
