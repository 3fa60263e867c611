// Tests of src/isph/sph/particles.hpp: the helpers on the particle set.
#include "isph/sph/particles.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace isph {
namespace {

// The loop max_fluid_speed replaces: std::hypot at every fluid particle.
Real plain_max_speed(const ParticleSet& s) {
  Real vmax = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] == ParticleKind::Fluid) vmax = std::max(vmax, std::hypot(s.vx[i], s.vy[i]));
  }
  return vmax;
}

ParticleSet moving_set(std::uint64_t seed, std::size_t n) {
  ParticleSet s;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<Real> u(-3.0, 3.0);
  for (std::size_t k = 0; k < n; ++k) {
    const ParticleKind kind = k % 5 == 0 ? ParticleKind::Wall : (k % 7 == 0 ? ParticleKind::Dummy : ParticleKind::Fluid);
    const Index i = s.add(0.01 * static_cast<Real>(k), 0.0, 1.0, 1000.0, kind);
    s.vx[i] = u(rng);
    s.vy[i] = u(rng);
  }
  return s;
}

// Property: max_fluid_speed returns the bits of the plain std::hypot loop
// (the time step is computed from it, so one ulp would move a run): on
// random velocities; with many speeds within an ulp or two of the largest,
// in different directions (where hypot and the square root of the squares
// can order them differently); with a faster wall or dummy particle, which
// must not count; with a NaN, which the plain loop skips; with speeds whose
// squares overflow (1e200 m/s) or underflow (1e-170 m/s); and at rest.
TEST(ParticleSet, MaxFluidSpeedHasTheBitsOfTheHypotLoop) {
  auto same_bits = [](const ParticleSet& s, const char* what) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(max_fluid_speed(s)), std::bit_cast<std::uint64_t>(plain_max_speed(s)))
        << what;
  };
  for (std::uint64_t seed = 1; seed <= 20; ++seed) same_bits(moving_set(seed, 500), "random");

  // Every fluid particle at 2.5 m/s in its own direction: the squares and
  // the hypots differ in their last bits and order the particles unlike.
  ParticleSet ties = moving_set(3, 400);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<Real> angle(0.0, 6.283185307179586);
  for (std::size_t i = 0; i < ties.size(); ++i) {
    const Real a = angle(rng);
    ties.vx[i] = 2.5 * std::cos(a);
    ties.vy[i] = 2.5 * std::sin(a);
  }
  same_bits(ties, "near-ties");
  // A pair ordered one way by the squares and the other by std::hypot (found
  // by search: about one pair in 200 at this speed): a maximum taken of the
  // squares alone would return the slower particle's hypot.
  ParticleSet pair = moving_set(10, 2);
  pair.kind = {ParticleKind::Fluid, ParticleKind::Fluid};
  bool found = false;
  for (int k = 0; k < 100000 && !found; ++k) {
    const Real a = angle(rng), b = angle(rng);
    pair.vx = {2.5 * std::cos(a), 2.5 * std::cos(b)};
    pair.vy = {2.5 * std::sin(a), 2.5 * std::sin(b)};
    const Real s0 = pair.vx[0] * pair.vx[0] + pair.vy[0] * pair.vy[0];
    const Real s1 = pair.vx[1] * pair.vx[1] + pair.vy[1] * pair.vy[1];
    const Real h0 = std::hypot(pair.vx[0], pair.vy[0]), h1 = std::hypot(pair.vx[1], pair.vy[1]);
    found = (s0 < s1 && h0 > h1) || (s0 > s1 && h0 < h1);
  }
  ASSERT_TRUE(found) << "no pair ordered unlike by the squares and by hypot";
  same_bits(pair, "a pair the squares order unlike hypot");

  ParticleSet walls = moving_set(4, 100);
  walls.vx[5] = 50.0;  // particle 5 is a wall particle
  walls.vy[7] = -60.0;  // particle 7 a dummy
  same_bits(walls, "fast wall and dummy");
  EXPECT_LT(max_fluid_speed(walls), 50.0);

  ParticleSet nan = moving_set(5, 100);
  nan.vx[1] = std::numeric_limits<Real>::quiet_NaN();
  same_bits(nan, "a NaN");

  ParticleSet huge = moving_set(6, 100);
  huge.vx[2] = 1e200;
  huge.vy[3] = -1.5e200;
  same_bits(huge, "squares overflow");
  EXPECT_EQ(max_fluid_speed(huge), 1.5e200);

  ParticleSet tiny = moving_set(7, 100);
  for (std::size_t i = 0; i < tiny.size(); ++i) {
    tiny.vx[i] *= 1e-170;
    tiny.vy[i] *= 1e-170;
  }
  same_bits(tiny, "squares underflow");
  EXPECT_GT(max_fluid_speed(tiny), 0.0);

  ParticleSet rest = moving_set(8, 100);
  std::fill(rest.vx.begin(), rest.vx.end(), 0.0);
  std::fill(rest.vy.begin(), rest.vy.end(), 0.0);
  same_bits(rest, "at rest");
  EXPECT_EQ(max_fluid_speed(ParticleSet{}), 0.0);
}

}  // namespace
}  // namespace isph
