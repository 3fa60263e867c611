#include "isph/projections/projection_divergence_free.hpp"

#include "isph/projections/density_error_source.hpp"
#include "isph/pressure/ppe_source.hpp"

namespace isph {

void DivergenceFreeProjection::build_source(StepWorkspace& ws, Real dt) {
  ws.timed(&PhaseTimings::ppe_assembly, [&] {
    auto& s = ws.particles();
    ws.source().resize(s.size());
    // Eq. (25), with each pair's F_ij kept by the density pass at this r*
    ppe_source_velocity_divergence(s, ws.neighbours(), ws.kernel(), s.vx, s.vy, dt, ws.source(), ws.pair_F());
    if (ws.parameters().density_correction == DensityCorrection::Relaxed) {
      add_density_error_source(ws, dt, kRelaxedDensityGain, ws.source());  // + (2/3) Eq. (19), E-13
    }
  });
}

namespace {
using PredictWith = StepWorkspace::PredictWith;
// book: phases_divergence_free
// The phases of Fig. 1 for projection (1), in order.
constexpr StepPhase kPhases[] = {
    {"body and viscous acceleration at r_t", "Eq. (10)",
     [](StepWorkspace& ws, Real dt, StepReport&) { ws.body_and_viscous_acceleration(dt); }},
    shared_phase::kKeepStart,
    {"predict positions r* = r_t + V_t dt", "Eq. (9)",
     [](StepWorkspace& ws, Real dt, StepReport&) { ws.predict_positions(PredictWith::StartVelocity, dt); }},
    {"predict velocity V* = V_t + dV*", "Eqs. (10), (11)",
     [](StepWorkspace& ws, Real dt, StepReport&) { ws.predict_velocity(dt); }},
    shared_phase::kDensityAtPredicted,
    shared_phase::kFreeSurface,
    {"PPE source div V* / dt", "Eqs. (12), (25)",
     [](StepWorkspace& ws, Real dt, StepReport&) { DivergenceFreeProjection::build_source(ws, dt); }},
    shared_phase::kSolvePressure,
    {"correct velocity V_{t+1} = V* - dt grad P / rho*", "Eqs. (13), (14)",
     [](StepWorkspace& ws, Real dt, StepReport&) { ws.correct_velocity(dt); }},
    {"move r_{t+1} = r_t + (V_t + V_{t+1}) dt / 2", "Eq. (15)",
     [](StepWorkspace& ws, Real dt, StepReport&) { ws.update_positions(dt); }},
    shared_phase::kStateAtNew,
};
// book: end phases_divergence_free
}  // namespace

std::span<const StepPhase> DivergenceFreeProjection::phases() const { return kPhases; }

}  // namespace isph
