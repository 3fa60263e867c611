#include "isph/diagnostics/failure_detectors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "isph/sph/balanced_rows.hpp"

namespace isph {

std::string DetectorReadings::tripped_names() const {
  std::string out;
  for (std::size_t k = 0; k < kMeasuredFailures.size(); ++k) {
    if (!has(k)) continue;
    if (!out.empty()) out += '|';
    out += to_string(kMeasuredFailures[k]);
  }
  return out;
}

namespace {

// The mean summation density of the fluid particles not flagged as surface.
Real interior_mean_density(const ParticleSet& s) {
  Real sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] != ParticleKind::Fluid || s.free_surface[i]) continue;
    sum += s.rho[i];
    ++n;
  }
  return n > 0 ? sum / static_cast<Real>(n) : 0.0;
}

}  // namespace

FailureDetectors::FailureDetectors(const DetectorParameters& p, const ParticleSet& s, Real dx, Real rho0, Real g)
    : p_(p), dx_(dx), rho0_(rho0), g_(std::abs(g)), u_(std::sqrt(2 * std::abs(g) * p.depth)) {
  interior_density0_ = interior_mean_density(s);
  Real top = -std::numeric_limits<Real>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] == ParticleKind::Fluid) top = std::max(top, s.y[i]);
  }
  y_surface_ = top + 0.5 * dx;  // the water's top half a spacing above its top row
}

std::size_t count_interior_surface_flags(const ParticleSet& s, Real dx) {
  std::size_t flagged = 0;
  for (std::size_t i = 0; i < s.size(); ++i) flagged += (s.kind[i] == ParticleKind::Fluid && s.free_surface[i]);
  if (flagged == 0) return 0;
  const Real radius = 3.5 * dx, r2 = radius * radius, limit = 0.1 * dx;
  CellLinkedList cells(radius);
  cells.build(s.x, s.y);
  const auto nx = static_cast<long>(cells.cells_x()), ny = static_cast<long>(cells.cells_y());
  std::size_t deep = 0;
  const auto n_all = static_cast<std::ptrdiff_t>(s.size());
  // A count: the same at any thread count.
#pragma omp parallel for schedule(static) reduction(+ : deep)
  for (std::ptrdiff_t ii = 0; ii < n_all; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    if (s.kind[i] != ParticleKind::Fluid || !s.free_surface[i]) continue;
    const auto c = static_cast<long>(cells.cell_of(i));
    const long cx = c % nx, cy = c / nx;
    Real sx = 0, sy = 0;
    std::size_t n = 0;
    for (long y = std::max(0L, cy - 1); y <= std::min(ny - 1, cy + 1); ++y) {
      for (long x = std::max(0L, cx - 1); x <= std::min(nx - 1, cx + 1); ++x) {
        for (const Index j : cells.particles_in_cell(static_cast<std::size_t>(x + nx * y))) {
          const Real ex = s.x[j] - s.x[i], ey = s.y[j] - s.y[i];
          if (j == i || ex * ex + ey * ey >= r2) continue;
          sx += ex;
          sy += ey;
          ++n;
        }
      }
    }
    if (n > 0 && std::hypot(sx, sy) / static_cast<Real>(n) < limit) ++deep;
  }
  return deep;
}

DetectorReadings FailureDetectors::read(const ParticleSet& s, const NeighbourList& nl, Real support, Real t) const {
  DetectorReadings r;
  Real vmax2 = 0, closest2 = support * support;
  // A largest and a smallest value: exact, so the same at any thread count
  // (the particles shared by their pairs, balanced_rows.hpp).
#pragma omp parallel reduction(max : vmax2) reduction(min : closest2)
  {
    const auto [begin, end] = balanced_rows(nl, s.size());
    for (std::size_t i = begin; i < end; ++i) {
      if (s.kind[i] != ParticleKind::Fluid) continue;
      vmax2 = std::max(vmax2, s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
      for (const Index j : nl.of(i)) {
        if (s.kind[j] != ParticleKind::Fluid) continue;
        const Real ex = s.x[i] - s.x[j], ey = s.y[i] - s.y[j];
        closest2 = std::min(closest2, ex * ex + ey * ey);
      }
    }
  }
  r.speed_ratio = u_ > 0 ? std::sqrt(vmax2) / u_ : 0.0;
  r.closest_pair_dx = std::sqrt(closest2) / dx_;
  r.density_drift = interior_density0_ > 0 ? interior_mean_density(s) / interior_density0_ - 1 : 0.0;
  if (p_.at_rest) {
    const Real rho_g = rho0_ * g_;
    Real sum2 = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.kind[i] != ParticleKind::Fluid || s.free_surface[i]) continue;
      const Real e = s.p[i] - rho_g * (y_surface_ - s.y[i]);
      sum2 += e * e;
      ++n;
    }
    r.hydrostatic_error = n > 0 ? std::sqrt(sum2 / static_cast<Real>(n)) / (rho_g * y_surface_) : 0.0;
  }
  r.interior_surface = p_.surface_flags_used ? count_interior_surface_flags(s, dx_) : 0;
  const bool trip[kMeasuredFailures.size()] = {
      r.speed_ratio > p_.speed_factor, r.closest_pair_dx < p_.closest_pair,
      std::abs(r.density_drift) > p_.density_drift,
      p_.at_rest && t > p_.hydrostatic_after_time && r.hydrostatic_error > p_.hydrostatic_error,
      p_.surface_flags_used && r.interior_surface >= p_.interior_surface};
  for (std::size_t k = 0; k < kMeasuredFailures.size(); ++k) r.tripped |= trip[k] ? (1U << k) : 0U;
  return r;
}

}  // namespace isph
