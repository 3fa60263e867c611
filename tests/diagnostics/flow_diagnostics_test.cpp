// Tests of src/isph/diagnostics/flow_diagnostics.hpp: the surface profile and the RMS
// measure of Table 2 and Fig. 10, on synthetic profiles.
#include "isph/diagnostics/flow_diagnostics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "isph/sph/lattice.hpp"

namespace isph {
namespace {

constexpr Real kNaN = std::numeric_limits<Real>::quiet_NaN();

// Property: identical profiles differ by 0; a uniform offset d gives RMS d;
// b on a finer grid is interpolated linearly (a linear b is matched exactly).
TEST(ProfileRms, OffsetsAndInterpolation) {
  SurfaceProfile a{{0.0, 0.1, 0.2, 0.3}, {0.10, 0.12, 0.14, 0.16}};
  EXPECT_DOUBLE_EQ(profile_rms_difference(a, a), 0.0);
  SurfaceProfile b = a;
  for (auto& y : b.y) y += 0.003;
  EXPECT_NEAR(profile_rms_difference(a, b), 0.003, 1e-15);
  SurfaceProfile fine;
  for (int k = 0; k <= 30; ++k) {
    fine.x.push_back(0.01 * k);
    fine.y.push_back(0.10 + 0.2 * 0.01 * k);  // the same straight line as a
  }
  EXPECT_NEAR(profile_rms_difference(a, fine), 0.0, 1e-15);
}

// Property: stations where both are dry are left out; where only one is wet
// the dry one counts as the bed (y = 0); stations outside b's range are left
// out; no wet station at all gives NaN.
TEST(ProfileRms, DryStationsAndRanges) {
  SurfaceProfile a{{0.0, 0.1, 0.2, 0.3}, {0.1, 0.1, kNaN, kNaN}};
  SurfaceProfile b{{0.0, 0.1, 0.2, 0.3}, {0.1, 0.1, 0.02, kNaN}};
  // Stations 0, 1: 0; station 2: 0 - 0.02; station 3: both dry, left out.
  EXPECT_NEAR(profile_rms_difference(a, b), std::sqrt(0.02 * 0.02 / 3.0), 1e-15);
  SurfaceProfile c{{0.15, 0.3}, {0.1, 0.1}};
  SurfaceProfile d{{0.0, 0.1}, {0.1, 0.1}};  // covers none of c's stations
  EXPECT_TRUE(std::isnan(profile_rms_difference(c, d)));
}

// Property: still water on a lattice has its phi = 1/2 surface half a
// spacing above the top row (to 2 % of dx), at every station, and a station
// over the dry bed is NaN.
TEST(SurfaceProfile, StillWaterSurfaceIsHalfASpacingAboveTheTopRow) {
  const Real dx = 0.0035;
  ParticleSet s;
  add_lattice_block(s, 0.0, 0.0, 20, 10, dx, 1000.0, ParticleKind::Fluid);  // top row at y = 9.5 dx
  const CubicSplineKernel2D kernel(1.2 * dx);
  const SurfaceProfile p = free_surface_profile(s, kernel, 1000.0, 6 * dx, 14 * dx, dx, {});
  ASSERT_EQ(p.x.size(), 9U);
  for (const Real y : p.y) EXPECT_NEAR(y, 10.0 * dx, 0.02 * dx);
  const SurfaceProfile dry = free_surface_profile(s, kernel, 1000.0, 40 * dx, 40 * dx, dx, {});
  ASSERT_EQ(dry.y.size(), 1U);
  EXPECT_TRUE(std::isnan(dry.y[0]));
  const SurfaceProfile skipped = free_surface_profile(s, kernel, 1000.0, 6 * dx, 14 * dx, dx, {{8 * dx, 12 * dx}});
  EXPECT_EQ(skipped.x.size(), 4U);  // 6, 7, 13, 14 dx
}

// A square block of fluid on a lattice of spacing dx, pressure p(x, y);
// particles within the kernel's support of the block's edge are flagged as
// surface, so every particle the noise is read on has a full, symmetric
// set of neighbours.
ParticleSet pressure_block(Real dx, Real h, int n, Real (*p)(int, int, Real, Real)) {
  ParticleSet s;
  const int edge = static_cast<int>(std::ceil(2 * h / dx));
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      const Real x = c * dx, y = r * dx;
      s.add(x, y, 1000 * dx * dx, 1000, ParticleKind::Fluid);
      s.p.back() = p(r, c, x, y);
      s.free_surface.back() = (r < edge || c < edge || r >= n - edge || c >= n - edge) ? 1 : 0;
    }
  }
  return s;
}

// Property: the pressure noise is zero for a pressure linear in x and y
// (a hydrostatic column, tilted), since symmetric neighbours average to the
// particle's own value; tolerance 1e-12 of the reference: rounding only.
TEST(PressureNoise, ZeroForALinearPressure) {
  const Real dx = 0.0035, h = 1.2 * dx;
  const ParticleSet s = pressure_block(dx, h, 24, [](int, int, Real x, Real y) { return 1500 - 9810 * y + 300 * x; });
  EXPECT_NEAR(pressure_noise(s, CubicSplineKernel2D(h), 1471.5), 0.0, 1e-12);
}

// Property: a checkerboard +-A on a constant gives the noise of its closed
// form: at h = 1.2 dx the support 2.4 dx holds the 4 neighbours at dx and
// the 8 at sqrt(5) dx of the other colour, and the 4 at sqrt(2) dx and the
// 4 at 2 dx of the same colour, so <P>_i - P_i = -A s_i (1 - m) with
// m = (4 W(sqrt2) + 4 W(2) - 4 W(1) - 8 W(sqrt5)) / (sum of the 20 weights),
// the same at every interior particle; tolerance 1e-12 (rounding).
TEST(PressureNoise, CheckerboardMatchesItsClosedForm) {
  const Real dx = 0.0035, h = 1.2 * dx, A = 200, ref = 1000 * 9.81 * 0.15;
  const ParticleSet s = pressure_block(dx, h, 24, [](int r, int c, Real, Real) { return 5000.0 + ((r + c) % 2 ? 200.0 : -200.0); });
  const CubicSplineKernel2D k(h);
  const Real w1 = k.W(dx), w2 = k.W(std::sqrt(2.0) * dx), w4 = k.W(2 * dx), w5 = k.W(std::sqrt(5.0) * dx);
  ASSERT_EQ(k.W(std::sqrt(8.0) * dx), 0.0);  // 2.83 dx: outside the support
  const Real m = (4 * w2 + 4 * w4 - 4 * w1 - 8 * w5) / (4 * w1 + 4 * w2 + 4 * w4 + 8 * w5);
  EXPECT_NEAR(pressure_noise(s, k, ref), A * (1 - m) / ref, 1e-12);
  // Walls are not neighbours: one of 1 MPa amid the block changes nothing.
  ParticleSet walled = s;
  walled.add(12.5 * dx, 12.5 * dx, 1000 * dx * dx, 1000, ParticleKind::Wall);
  walled.p.back() = 1e6;
  EXPECT_NEAR(pressure_noise(walled, k, ref), A * (1 - m) / ref, 1e-12);
  // Surface particles are not read: none left, no noise.
  ParticleSet flagged = s;
  for (std::size_t i = 0; i < flagged.size(); ++i) flagged.free_surface[i] = 1;
  EXPECT_TRUE(std::isnan(pressure_noise(flagged, k, ref)));
}

}  // namespace
}  // namespace isph
