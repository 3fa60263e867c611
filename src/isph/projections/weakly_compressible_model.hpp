/**
# The weakly compressible model: equation of state and time-step limits

The baseline the paper argues against (§1: "WCSPH under gates gave particles
detaching from the wall downstream and a wrong tank water level") replaces
the pressure Poisson equation by a stiff equation of state: the fluid is
allowed to compress by about 1 %, and the pressure follows from the density
alone. This header holds the model, with no algorithm: the scheme that steps
it is scheme_weakly_compressible.hpp.

- Tait's equation of state, in the form SPH took it from [Monaghan1994]
  (we cite these works without equation numbers: we could not check them
  against the texts here, references.md):

      p = B ((rho / rho0)^gamma - 1),   B = rho0 c0^2 / gamma,   gamma = 7,

  so that p(rho0) = 0 and dp/drho = c0^2 at rho0: c0 is the speed of sound
  of the model fluid. It is chosen ten times the fastest flow speed, so that
  the density varies by about (U / c0)^2 = 1 % [Monaghan1994]. Our
  fastest speed is the free-fall speed sqrt(2 g H) over the water height H;
  H is measured on the particles at the start: the highest fluid particle
  above the lowest (a scene key may state c0 instead).
- Time-step limits, each re-evaluated every step:
      acoustic  dt <= C_a h / (c0 + max|v|)       [Monaghan1992; Morris1997]
      viscous   dt <= 0.125 h^2 / nu               [Morris1997]
      force     dt <= 0.25 sqrt(h / max|a|)        [Monaghan1992; Morris1997]
  and the run's dt is the least of these and the scene's cap (numerics.dt,
  and alpha dx / max|v| when numerics.cfl_alpha > 0: §3.6, as for ISPH).
*/
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <string_view>

#include "isph/sph/named_choice.hpp"
#include "isph/sph/types.hpp"

namespace isph {

/// How the pressure is found: the PPE of §4 (the paper's ISPH), or an
/// equation of state (weakly compressible SPH, the baseline).
enum class Scheme { Incompressible, WeaklyCompressible };
inline constexpr NameTable<Scheme, 2> kSchemes{
    {{"incompressible", Scheme::Incompressible}, {"weakly_compressible", Scheme::WeaklyCompressible}}};
[[nodiscard]] inline Scheme scheme_from_name(std::string_view name) { return choose_by_name("scheme", name, kSchemes); }
[[nodiscard]] inline const char* to_string(Scheme s) { return name_of(s, kSchemes); }

/// The parameters of the weakly compressible scheme (scene section `wcsph`).
struct WcsphParameters {
  Real gamma = 7.0;          ///< Tait exponent [Monaghan1994]
  /// c0 [m/s], when the scene gives it (it must then be positive); when it
  /// does not: 10 sqrt(2 g H), H the height of the water at the start. An
  /// optional rather than a sentinel 0, so that a c0 of 0 is an error, not
  /// a silent default.
  std::optional<Real> sound_speed;
  /// alpha of the artificial viscosity [Monaghan1992]: 0.02, the low
  /// end of the usual 0.01-0.1, because the laminar term of Eq. (6) stays
  /// in and the delta term below takes the density noise; alpha is only
  /// there to damp the acoustic pair oscillations.
  Real artificial_viscosity = 0.02;
  Real delta = 0.1;          ///< density diffusion [MolteniColagrossi2009]; 0: off
  Real acoustic_courant = 0.25;  ///< C_a of the acoustic limit [Morris1997]
  /// c0 the run uses [m/s], resolved by the Simulation at the start (the
  /// key's value, or 10 sqrt(2 g H)); 0 until then.
  Real resolved_sound_speed = 0.0;
};

/// Tait's B = rho0 c0^2 / gamma [Pa] [Monaghan1994].
[[nodiscard]] inline Real tait_stiffness(Real rho0, Real c0, Real gamma) { return rho0 * c0 * c0 / gamma; }

/// p = B ((rho / rho0)^gamma - 1) [Monaghan1994].
[[nodiscard]] inline Real tait_pressure(Real rho, Real rho0, Real B, Real gamma) {
  return B * (std::pow(rho / rho0, gamma) - 1.0);
}

/// The density of pressure p: rho = rho0 (1 + p / B)^(1/gamma), the inverse of tait_pressure.
[[nodiscard]] inline Real tait_density(Real p, Real rho0, Real B, Real gamma) {
  return rho0 * std::pow(1.0 + p / B, 1.0 / gamma);
}

/// c0 = 10 sqrt(2 g H): ten times the free-fall speed over the height H [m] [Monaghan1994].
[[nodiscard]] inline Real default_sound_speed(Real g, Real height) { return 10.0 * std::sqrt(2.0 * std::abs(g) * height); }

/// Which limit set the step (steps.csv column dt_limit).
enum class StepLimit { Cap, Advective, Acoustic, Viscous, Force };
[[nodiscard]] inline const char* to_string(StepLimit l) {
  switch (l) {
    case StepLimit::Cap: return "cap";
    case StepLimit::Advective: return "advective";
    case StepLimit::Acoustic: return "acoustic";
    case StepLimit::Viscous: return "viscous";
    case StepLimit::Force: return "force";
  }
  return "unknown";
}

struct WcsphStepInputs {
  Real h = 0;          ///< smoothing length [m]
  Real c0 = 0;         ///< speed of sound [m/s]
  Real nu = 0;         ///< kinematic viscosity [m^2/s]
  Real vmax = 0;       ///< largest fluid speed [m/s]
  Real amax = 0;       ///< largest fluid acceleration [m/s^2]
  Real acoustic_courant = 0.25;
  Real cap = 0;        ///< the scene's cap [s] (numerics.dt, with its CFL bound if any)
  bool cap_is_advective = false;  ///< the cap came from alpha dx / vmax
};
struct WcsphStep {
  Real dt = 0;
  StepLimit limit = StepLimit::Cap;
  Real acoustic = 0, viscous = 0, force = 0;  ///< each limit [s] (infinity when it does not apply)
};

/// The least of the acoustic, viscous and force limits and the cap
/// [Monaghan1992; Morris1997]; ties go to the earlier of cap,
/// acoustic, viscous, force.
[[nodiscard]] inline WcsphStep wcsph_time_step(const WcsphStepInputs& in) {
  constexpr Real inf = std::numeric_limits<Real>::infinity();
  WcsphStep s;
  s.acoustic = in.acoustic_courant * in.h / (in.c0 + in.vmax);
  s.viscous = in.nu > 0 ? 0.125 * in.h * in.h / in.nu : inf;
  s.force = in.amax > 0 ? 0.25 * std::sqrt(in.h / in.amax) : inf;
  s.dt = in.cap;
  s.limit = in.cap_is_advective ? StepLimit::Advective : StepLimit::Cap;
  if (s.acoustic < s.dt) s.dt = s.acoustic, s.limit = StepLimit::Acoustic;
  if (s.viscous < s.dt) s.dt = s.viscous, s.limit = StepLimit::Viscous;
  if (s.force < s.dt) s.dt = s.force, s.limit = StepLimit::Force;
  return s;
}

}  // namespace isph
