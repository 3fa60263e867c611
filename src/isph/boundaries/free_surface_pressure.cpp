#include "isph/boundaries/free_surface_pressure.hpp"

#include <cmath>

namespace isph {

namespace {
// Calls f(a, b, r2) for every lattice offset (a, b) != 0 inside the support,
// r2 = |(a, b) dx|^2: the full support the air ghosts complete.
template <class F>
void for_each_lattice_offset(const CubicSplineKernel2D& kernel, Real dx, F&& f) {
  const Real rmax = kernel.support_radius();
  const int n = static_cast<int>(std::ceil(rmax / dx));
  for (int b = -n; b <= n; ++b) {
    for (int a = -n; a <= n; ++a) {
      const Real r2 = (a * a + b * b) * dx * dx;
      if ((a == 0 && b == 0) || r2 >= rmax * rmax) continue;
      f(a, b, r2);
    }
  }
}
}  // namespace

Real lattice_laplacian_weight(const CubicSplineKernel2D& kernel, Real eta, Real dx) {
  Real sum = 0;
  for_each_lattice_offset(kernel, dx, [&](int, int, Real r2) {
    sum += kernel.dWdr_over_r(std::sqrt(r2)) * r2 / (r2 + eta * eta);
  });
  return sum;
}

Real lattice_gradient_moment(const CubicSplineKernel2D& kernel, Real dx) {
  Real sum = 0;
  for_each_lattice_offset(kernel, dx, [&](int a, int, Real r2) {
    sum -= kernel.dWdr_over_r(std::sqrt(r2)) * (a * dx) * (a * dx);
  });
  return sum;
}

void add_empty_site_density(const ParticleSet& s, const NeighbourList& nl,
                            const CubicSplineKernel2D& kernel, Real dx, std::span<Real> rho) {
  const Real r_empty = kEmptySiteRadius * dx, r_empty2 = r_empty * r_empty;
  const auto count = static_cast<std::ptrdiff_t>(s.size());
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t ii = 0; ii < count; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    if (!s.free_surface[i] || s.kind[i] == ParticleKind::Dummy) continue;
    Real ghosts = 0;
    for_each_lattice_offset(kernel, dx, [&](int a, int b, Real r2) {
      const Real sx = s.x[i] + a * dx, sy = s.y[i] + b * dx;
      for (const Index j : nl.of(i)) {
        const Real ex = s.x[j] - sx, ey = s.y[j] - sy;
        if (ex * ex + ey * ey < r_empty2) return;  // taken by a real particle
      }
      ghosts += s.m[i] * kernel.W(std::sqrt(r2));
    });
    rho[i] += ghosts;
  }
}

void add_air_ghost_gradient(const ParticleSet& s, const NeighbourList& nl,
                            const CubicSplineKernel2D& kernel, std::span<Real> gx,
                            std::span<Real> gy, FreeSurfacePressure mode, Real dx) {
  const bool extrapolated = mode == FreeSurfacePressure::AirGhostExtrapolated;
  const Real q_full = extrapolated ? lattice_gradient_moment(kernel, dx) : 0.0;
  const Real delta = extrapolated ? air_ghost_surface_distance(dx) : 1.0;
  const auto n = static_cast<std::ptrdiff_t>(s.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    if (!s.free_surface[i] || s.kind[i] == ParticleKind::Dummy) continue;
    // T0 = sum_j m_j grad_i W_ij and B = sum_j m_j grad_i W_ij (r_j - r_i)^T
    // (symmetric) over the real neighbours
    Real sx = 0, sy = 0, bxx = 0, bxy = 0, byy = 0;
    for (const Index j : nl.of(i)) {
      const Real rx = s.x[i] - s.x[j], ry = s.y[i] - s.y[j];
      const Real F = kernel.dWdr_over_r(std::sqrt(rx * rx + ry * ry));
      sx += s.m[j] * F * rx;
      sy += s.m[j] * F * ry;
      bxx -= s.m[j] * F * rx * rx;
      bxy -= s.m[j] * F * rx * ry;
      byy -= s.m[j] * F * ry * ry;
    }
    const Real c = s.p[i] / (s.rho[i] * s.rho[i]);
    if (!extrapolated) {
      gx[i] -= c * sx;  // + (P_i/rho_i^2) sum_a m_a grad_i W_ia, sum_a = -sum_j
      gy[i] -= c * sy;
      continue;
    }
    // Ghosts at P_a = P_i (1 - d_a/delta), d_a = (r_a - r_i) . n:
    // (P_i/rho_i^2) sum_a m_a (2 - d_a/delta) grad_i W_ia
    //   = (P_i/rho_i^2) [-2 T0 - (m_i q_full n - B n) / delta],  n = -T0/|T0|.
    const Real t0 = std::hypot(sx, sy);
    if (t0 <= 0) continue;  // a full, symmetric support: no air to see
    const Real nx = -sx / t0, ny = -sy / t0, mq = s.m[i] * q_full;
    gx[i] += c * (-2 * sx - (mq * nx - (bxx * nx + bxy * ny)) / delta);
    gy[i] += c * (-2 * sy - (mq * ny - (bxy * nx + byy * ny)) / delta);
  }
}

}  // namespace isph
