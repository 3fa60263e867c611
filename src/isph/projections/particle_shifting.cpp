#include "isph/projections/particle_shifting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "isph/sph/balanced_rows.hpp"

namespace isph {

namespace {
Real volume(const ParticleSet& s, Index j) { return s.m[j] / s.rho[j]; }

// Signed distance of (x, y) from the nearest solid box (negative inside),
// as add_wall_line_repulsion measures it; +infinity without solids.
// Measured and not kept (2026-12-18): a test of squared distances first,
// with hypot only for the particles within a margin of the wall layer (the
// same bits): the dam break with Eq. (19) and Xu's shifting 0.996 of the
// time (one thread, 3 alternating runs), though hypot was 2.5 % of its profile.
Real distance_to_solids(const BoundaryMap& map, Real x, Real y) {
  Real best = std::numeric_limits<Real>::infinity();
  for (const auto& b : map.solids_m) {
    const Real cx = std::clamp(x, b.x0, b.x1), cy = std::clamp(y, b.y0, b.y1);
    const Real d = (cx != x || cy != y) ? std::hypot(x - cx, y - cy)
                                        : -std::min({x - b.x0, b.x1 - x, y - b.y0, b.y1 - y});
    best = std::min(best, d);
  }
  return best;
}
}  // namespace

void concentration(const ParticleSet& s, const NeighbourList& nl, const CubicSplineKernel2D& kernel,
                   std::span<Real> c_out) {
  for_each_particle_balanced(nl, s.size(), [&](std::size_t i) {
    Real c = volume(s, static_cast<Index>(i)) * kernel.W(0.0);  // j = i
    for (const Index j : nl.of(i)) {
      const Real dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      c += volume(s, j) * kernel.W(std::sqrt(dx * dx + dy * dy));  // C_i = sum_j V_j W_ij
    }
    c_out[i] = c;
  });
}

void concentration_gradient(const ParticleSet& s, const NeighbourList& nl, const CubicSplineKernel2D& kernel,
                            Real tensile_R, Real dx, std::span<Real> gx_out, std::span<Real> gy_out) {
  const Real w_dx = kernel.W(dx);  // W at the initial spacing, the scale of the tensile term
  for_each_particle_balanced(nl, s.size(), [&](std::size_t i) {
    Real gx = 0, gy = 0;
    for (const Index j : nl.of(i)) {
      const Real rx = s.x[i] - s.x[j], ry = s.y[i] - s.y[j];
      const Real r = std::sqrt(rx * rx + ry * ry);
      const Real f = w_dx > 0 ? kernel.W(r) / w_dx : 0.0;
      const Real c = volume(s, j) * (1.0 + tensile_R * (f * f) * (f * f)) * kernel.dWdr_over_r(r);
      gx += c * rx;  // V_j (1 + R (W_ij / W(dx))^4) grad_i W_ij
      gy += c * ry;
    }
    gx_out[i] = gx;
    gy_out[i] = gy;
  });
}

void fickian_shift_lind2012(const ParticleSet& s, const NeighbourList& nl, const CubicSplineKernel2D& kernel,
                            const ShiftingParameters& p, Real dx, Real dt, std::span<Real> sx_out,
                            std::span<Real> sy_out) {
  const std::size_t n = s.size();
  std::vector<Real> gx(n, 0.0), gy(n, 0.0), nx(n, 0.0), ny(n, 0.0);
  concentration_gradient(s, nl, kernel, p.tensile_R, dx, gx, gy);  // (S2)
  concentration_gradient(s, nl, kernel, 0.0, dx, nx, ny);          // g_i of (S3)
  // book: fickian_shift
  for (std::size_t i = 0; i < n; ++i) {
    sx_out[i] = sy_out[i] = 0.0;
    if (s.kind[i] != ParticleKind::Fluid) continue;
    const Real D = p.lind_A * kernel.h() * std::hypot(s.vx[i], s.vy[i]) * dt;  // [Skillen2013, Eq. (13)]
    Real sx = -D * gx[i], sy = -D * gy[i];  // (S1)
    if (s.free_surface[i]) {
      const Real g = std::hypot(nx[i], ny[i]);
      if (g > 0) {  // (S3): n = -g / |g|, keep the tangential part
        const Real ux = -nx[i] / g, uy = -ny[i] / g, normal = sx * ux + sy * uy;
        sx -= normal * ux;
        sy -= normal * uy;
      } else {
        sx = sy = 0.0;  // no normal: an isolated particle, left where it is
      }
    }
    sx_out[i] = sx;
    sy_out[i] = sy;
  }
  // book: end fickian_shift
}

void simple_shift_xu2009(const ParticleSet& s, const NeighbourList& nl, const ShiftingParameters& p, Real dt,
                         std::span<Real> sx_out, std::span<Real> sy_out) {
  const Real umax = max_fluid_speed(s);
  const Real alpha = umax * dt;
  for_each_particle_balanced(nl, s.size(), [&](std::size_t i) {
    sx_out[i] = sy_out[i] = 0.0;
    if (s.kind[i] != ParticleKind::Fluid || s.free_surface[i]) return;
    Real sum_r = 0, rx_sum = 0, ry_sum = 0;
    std::size_t count = 0;
    for (const Index j : nl.of(i)) {
      const Real rx = s.x[i] - s.x[j], ry = s.y[i] - s.y[j];
      const Real r = std::sqrt(rx * rx + ry * ry);
      if (r <= 0) continue;  // coincident: no direction
      sum_r += r;
      ++count;
      const Real inv_r3 = 1.0 / (r * r * r);
      rx_sum += rx * inv_r3;  // n_ij / r_ij^2
      ry_sum += ry * inv_r3;
    }
    if (count == 0) return;
    const Real rbar = sum_r / static_cast<Real>(count);
    const Real c = p.xu_C * alpha * rbar * rbar;  // (S4): C alpha rbar^2 sum_j n_ij / r_ij^2
    sx_out[i] = c * rx_sum;
    sy_out[i] = c * ry_sum;
  });
}

ShiftSummary apply_shift(ParticleSet& s, const NeighbourList& nl, const CubicSplineKernel2D& kernel,
                         const BoundaryMap& map, const ShiftingParameters& p, Real dx, std::span<Real> sx,
                         std::span<Real> sy) {
  ShiftSummary summary;
  const std::size_t n = s.size();
  const Real cap = p.max_over_dx * dx, wall_layer = 0.5 * dx;
  for (std::size_t i = 0; i < n; ++i) {
    if (s.kind[i] != ParticleKind::Fluid) {
      sx[i] = sy[i] = 0.0;
      continue;
    }
    const Real len = std::hypot(sx[i], sy[i]);
    if (len == 0) continue;
    if (len > cap) {
      sx[i] *= cap / len;
      sy[i] *= cap / len;
      ++summary.capped;
    }
    const Real before = distance_to_solids(map, s.x[i], s.y[i]);
    const Real after = distance_to_solids(map, s.x[i] + sx[i], s.y[i] + sy[i]);
    if (after < wall_layer && after < before) {  // never into the wall layer
      sx[i] = sy[i] = 0.0;
      ++summary.held_at_walls;
    }
  }
  if (p.correct_velocity) {  // [Xu2009, Eq. (34)]: v_i += (grad v)_i . dr_s, from the unshifted positions
    std::vector<Real> dvx(n, 0.0), dvy(n, 0.0);
    for_each_particle_balanced(nl, n, [&](std::size_t i) {
      if (sx[i] == 0 && sy[i] == 0) return;
      Real dudx = 0, dudy = 0, dvdx = 0, dvdy = 0;
      for (const Index j : nl.of(i)) {
        const Real rx = s.x[i] - s.x[j], ry = s.y[i] - s.y[j];
        const Real c = volume(s, j) * kernel.dWdr_over_r(std::sqrt(rx * rx + ry * ry));
        const Real du = s.vx[j] - s.vx[i], dv = s.vy[j] - s.vy[i];
        dudx += c * du * rx;  // sum_j V_j (v_j - v_i) (x) grad_i W_ij
        dudy += c * du * ry;
        dvdx += c * dv * rx;
        dvdy += c * dv * ry;
      }
      dvx[i] = dudx * sx[i] + dudy * sy[i];
      dvy[i] = dvdx * sx[i] + dvdy * sy[i];
    });
    for (std::size_t i = 0; i < n; ++i) {
      s.vx[i] += dvx[i];
      s.vy[i] += dvy[i];
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (sx[i] == 0 && sy[i] == 0) continue;
    s.x[i] += sx[i];
    s.y[i] += sy[i];
    ++summary.shifted;
    summary.max_over_dx = std::max(summary.max_over_dx, std::hypot(sx[i], sy[i]) / dx);
  }
  return summary;
}

}  // namespace isph
