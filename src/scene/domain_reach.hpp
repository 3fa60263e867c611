/**
# The domain by reach: lay no solid the water cannot touch by end_time

A scene states the tank, the gate and the channel as the experiment has
them; a run to `numerics.end_time` needs only the part of them the water
can reach in that time. With `domain.lay = reach` (the default) the solids
are laid only that far:

- **The bound.** No water moves faster than Ritter's dry-bed front,
  U = 2 sqrt(g H) [Ritter1892], H the scene's depth: the front of an
  ideal (frictionless, shallow-water) dam break, the fastest flow a body of
  water released from rest at depth H makes. Real and computed fronts are
  slower (the dam break of reproduce/scenes/dam_break.json runs at about
  half of it over its first 0.14 s), so in time T the water stays within
  D = U T of where it was at t = 0: downstream of the water's edge
  (the last fluid column plus half a spacing) and above its surface.
- **What is laid.** The bed, with its wall and dummy rows, to the reach
  plus the kernel support 2h (so a fluid particle at the bound still sees a
  whole bed below it), in whole spacings; the walls' and the gate's tops the
  same way above the surface. An end wall beyond the reach is not laid, and
  the shortened bed ends in an outflow as the scene's own does.
- **The check.** The bound is an argument from a flow, not a theorem: a
  splash can outrun it. A run whose domain was cut fails as `left_domain`
  the step a fluid particle passes the reach (`IsphParameters::reach_x`,
  `reach_y`), naming the bound and `domain.lay = scene`, which lays the
  scene as it is written. Nothing cut, nothing checked.
- **What it leaves alone.** Upstream of the water there is nothing to cut
  (the tank's own wall), and no bound is taken from energy (a jet's
  stagnation head v^2 / 2g): pressure hands energy from particle to particle,
  and a flip-through throws water many depths high.

What this cuts of the reproduction's scenes: nothing of the paper's gate,
orifice and Fig. 5 runs to 0.14 s and 0.53 s (their channels end inside the
reach), of the Koshizuka & Oka tank or of the tank at rest; 0.1 m of the 0.45 m
bed of dam_break.json (`isph info` says what and how many particles), and,
in runs much shorter than the scene's end time, the walls above the water.
*/
#pragma once

#include <limits>

#include "isph/boundaries/geometry.hpp"

namespace isph {

/// How the solids are laid (domain.lay).
enum class DomainLay { Scene, Reach };
inline constexpr NameTable<DomainLay, 2> kDomainLays{{{"scene", DomainLay::Scene}, {"reach", DomainLay::Reach}}};
[[nodiscard]] inline DomainLay domain_lay_from_name(std::string_view name) {
  return choose_by_name("domain.lay", name, kDomainLays);
}

/// The reach of the water, and what it cut of the scene's solids.
struct DomainReach {
  Real speed = 0;     ///< U = 2 sqrt(g H) [m/s]
  Real distance = 0;  ///< D = U end_time [m]
  Real water_edge = 0, water_top = 0;  ///< x of the water's downstream edge and y of its surface at t = 0 [m]
  /// The bound: fluid past x (or above y) fails the run; infinity where
  /// nothing was cut in that direction.
  Real x = std::numeric_limits<Real>::infinity(), y = std::numeric_limits<Real>::infinity();
  Real scene_bed_end = 0, laid_bed_end = 0;  ///< x of the last bed node, as written and as laid [m]
  Real scene_top = 0, laid_top = 0;          ///< height of the highest solid, as written and as laid [m]
  bool end_wall_left_out = false;
  [[nodiscard]] bool cut() const { return x < std::numeric_limits<Real>::infinity() || y < std::numeric_limits<Real>::infinity(); }
};

/// Shortens the bed and lowers the walls, the gate's top and the end wall of
/// a gate scene to the reach of its water in `end_time` (see above);
/// `support` is the kernel's support radius 2h.
[[nodiscard]] DomainReach lay_gate_by_reach(GateDimensions& d, Real dx, Real support, Real gravity,
                                            Real end_time);

/// The same for a closed tank: its walls lowered to the reach.
[[nodiscard]] DomainReach lay_tank_by_reach(Real depth, Real& wall_height, Real dx, SolidFace face, Real support,
                                            Real gravity, Real end_time);

}  // namespace isph
