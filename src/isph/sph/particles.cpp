#include "isph/sph/particles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace isph {

const char* to_string(ParticleKind kind) {
  switch (kind) {
    case ParticleKind::Fluid: return "fluid";
    case ParticleKind::Wall: return "wall";
    case ParticleKind::Dummy: return "dummy";
  }
  return "unknown";
}

void ParticleSet::reserve(std::size_t n) {
  for (auto* a : {&x, &y, &vx, &vy, &p, &rho, &m}) a->reserve(n);
  kind.reserve(n);
  free_surface.reserve(n);
}

Index ParticleSet::add(Real px, Real py, Real mass, Real density, ParticleKind k) {
  if (size() >= std::numeric_limits<Index>::max()) {
    throw std::length_error("ParticleSet::add: more particles than isph::Index can address");
  }
  x.push_back(px);
  y.push_back(py);
  vx.push_back(0);
  vy.push_back(0);
  p.push_back(0);
  rho.push_back(density);
  m.push_back(mass);
  kind.push_back(k);
  free_surface.push_back(0);
  return static_cast<Index>(size() - 1);
}

namespace {
template <class T>
void gather(std::vector<T>& field, const std::vector<Index>& order, std::vector<T>& scratch) {
  scratch.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = field[order[k]];
  field.swap(scratch);
}
}  // namespace

void ParticleSet::permute(const std::vector<Index>& order) {
  if (order.size() != size()) throw std::invalid_argument("ParticleSet::permute: wrong size");
  std::vector<bool> seen(order.size(), false);
  for (const Index k : order) {
    if (k >= order.size() || seen[k]) {
      throw std::invalid_argument("ParticleSet::permute: order is not a permutation");
    }
    seen[k] = true;
  }
  std::vector<Real> real_scratch;
  for (auto* a : {&x, &y, &vx, &vy, &p, &rho, &m}) gather(*a, order, real_scratch);
  std::vector<ParticleKind> kind_scratch;
  gather(kind, order, kind_scratch);
  std::vector<std::uint8_t> flag_scratch;
  gather(free_surface, order, flag_scratch);
}

namespace {
// splitmix64 [Steele, Lea & Flood 2014]: a portable stream of 64-bit words.
std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
// Uniform in [-1, 1) from the top 53 bits.
Real symmetric_unit(std::uint64_t& state) {
  return 2.0 * static_cast<Real>(splitmix64(state) >> 11) * 0x1.0p-53 - 1.0;
}
}  // namespace

void jitter_fluid_positions(ParticleSet& s, Real amplitude, std::uint64_t seed) {
  if (!(amplitude > 0)) return;
  std::uint64_t state = seed;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] != ParticleKind::Fluid) continue;
    s.x[i] += amplitude * symmetric_unit(state);
    s.y[i] += amplitude * symmetric_unit(state);
  }
}

Real max_fluid_speed(const ParticleSet& s) {
  const std::size_t n = s.size();
  Real largest2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (s.kind[i] != ParticleKind::Fluid) continue;
    largest2 = std::max(largest2, s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);  // NaN ignored, as std::max ignores it
  }
  // Squares that overflow or underflow lose the ordering: the plain loop.
  const bool squares_hold = std::isfinite(largest2) && (largest2 == 0 || largest2 > 1e-280);
  const Real threshold = squares_hold ? largest2 * (1.0 - 1e-9) : 0.0;
  Real vmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (s.kind[i] != ParticleKind::Fluid) continue;
    if (squares_hold && !(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] >= threshold)) continue;
    vmax = std::max(vmax, std::hypot(s.vx[i], s.vy[i]));
  }
  return vmax;
}

}  // namespace isph
