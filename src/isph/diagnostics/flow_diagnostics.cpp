#include "isph/diagnostics/flow_diagnostics.hpp"

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <cmath>
#include <limits>

#include "isph/sph/neighbour_search.hpp"

namespace isph {

SurfaceProfile free_surface_profile(const ParticleSet& s, const CubicSplineKernel2D& kernel,
                                    Real rho0, Real x0, Real x1, Real spacing,
                                    const std::vector<std::pair<Real, Real>>& skip) {
  SurfaceProfile out;
  const Real support = kernel.support_radius();
  // Fluid particles sorted by x, so each station reads only its column.
  std::vector<Index> fluid;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] == ParticleKind::Fluid) fluid.push_back(static_cast<Index>(i));
  }
  std::sort(fluid.begin(), fluid.end(), [&](Index a, Index b) { return s.x[a] < s.x[b]; });
  std::vector<Index> column;
  const auto n_stations = static_cast<long>(std::floor((x1 - x0) / spacing + 1e-9)) + 1;
  for (long k = 0; k < n_stations; ++k) {
    const Real xs = x0 + static_cast<Real>(k) * spacing;
    if (std::any_of(skip.begin(), skip.end(), [&](auto r) { return xs >= r.first && xs <= r.second; })) continue;
    column.clear();
    auto it = std::lower_bound(fluid.begin(), fluid.end(), xs - support,
                               [&](Index a, Real v) { return s.x[a] < v; });
    for (; it != fluid.end() && s.x[*it] <= xs + support; ++it) column.push_back(*it);
    auto phi = [&](Real y) {
      Real sum = 0;
      for (const Index j : column) sum += (s.m[j] / rho0) * kernel.W(std::hypot(xs - s.x[j], y - s.y[j]));
      return sum;
    };
    Real y_surface = std::numeric_limits<Real>::quiet_NaN();
    if (!column.empty()) {
      Real ytop = -std::numeric_limits<Real>::infinity(), ybot = std::numeric_limits<Real>::infinity();
      for (const Index j : column) {
        ytop = std::max(ytop, s.y[j]);
        ybot = std::min(ybot, s.y[j]);
      }
      // Scan down from above the highest particle in steps of h/8; the
      // first crossing of 1/2 is the highest one. Linear interpolation.
      const Real step = kernel.h() / 8;
      Real y_prev = ytop + support, phi_prev = phi(y_prev);
      for (Real y = y_prev - step; y >= ybot - support; y -= step) {
        const Real ph = phi(y);
        if (ph >= 0.5 && phi_prev < 0.5) {
          y_surface = y + step * (ph - 0.5) / (ph - phi_prev);
          break;
        }
        y_prev = y;
        phi_prev = ph;
      }
    }
    out.x.push_back(xs);
    out.y.push_back(y_surface);
  }
  return out;
}

Real front_position(const ParticleSet& s, Real bed_y, Real dx) {
  Real front = -std::numeric_limits<Real>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] == ParticleKind::Fluid && s.y[i] < bed_y + 2.5 * dx) front = std::max(front, s.x[i]);
  }
  return front;
}

Real discharge(const ParticleSet& s, Real x_section, Real dx, Real rho0) {
  Real q = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] == ParticleKind::Fluid && std::abs(s.x[i] - x_section) < dx) q += (s.m[i] / rho0) * s.vx[i];
  }
  return q / (2 * dx);
}

Real profile_rms_difference(const SurfaceProfile& a, const SurfaceProfile& b) {
  if (b.x.size() < 2) return std::numeric_limits<Real>::quiet_NaN();
  auto interpolate = [&](Real x, bool& inside) {
    inside = x >= b.x.front() && x <= b.x.back();
    if (!inside) return std::numeric_limits<Real>::quiet_NaN();
    const auto it = std::upper_bound(b.x.begin(), b.x.end(), x);
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(it - b.x.begin()), b.x.size() - 1);
    const std::size_t k0 = k - 1;
    const Real y0 = b.y[k0], y1 = b.y[k];
    const Real w = (x - b.x[k0]) / (b.x[k] - b.x[k0]);
    if (std::isnan(y0) || std::isnan(y1)) return w < 0.5 ? y0 : y1;  // at a wet/dry edge: the nearer column
    return y0 + w * (y1 - y0);
  };
  Real sum = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < a.x.size(); ++k) {
    bool inside = false;
    const Real yb = interpolate(a.x[k], inside);
    if (!inside) continue;
    const bool wet_a = !std::isnan(a.y[k]), wet_b = !std::isnan(yb);
    if (!wet_a && !wet_b) continue;
    const Real d = (wet_a ? a.y[k] : 0.0) - (wet_b ? yb : 0.0);
    sum += d * d;
    ++n;
  }
  return n == 0 ? std::numeric_limits<Real>::quiet_NaN() : std::sqrt(sum / static_cast<Real>(n));
}

SurfaceProfile read_surface_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  SurfaceProfile p;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line == "x,y") continue;
    const auto comma = line.find(',');
    if (comma == std::string::npos) throw std::runtime_error(path + ": not an x,y row: " + line);
    const std::string ys = line.substr(comma + 1);
    p.x.push_back(std::stod(line.substr(0, comma)));
    p.y.push_back(ys == "nan" ? std::numeric_limits<Real>::quiet_NaN() : std::stod(ys));
  }
  return p;
}

Real pressure_noise(const ParticleSet& s, const CubicSplineKernel2D& kernel, Real reference_pressure) {
  // noise = sqrt((1/N) sum_i (P_i - <P>_i)^2) / P_ref, <P>_i the W-weighted
  // mean of the fluid neighbours of i, i excluded (its own weight would pull
  // the mean towards P_i and hide the scatter).
  const Real support = kernel.support_radius();
  CellLinkedList cells(support);
  cells.build(s.x, s.y);
  NeighbourList nl;
  cells.find_neighbours(s.x, s.y, nl);
  Real sum2 = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] != ParticleKind::Fluid || s.free_surface[i]) continue;
    Real sw = 0, swp = 0;
    for (const Index j : nl.of(i)) {
      if (j == i || s.kind[j] != ParticleKind::Fluid) continue;
      const Real w = kernel.W(std::hypot(s.x[i] - s.x[j], s.y[i] - s.y[j]));
      sw += w;
      swp += w * s.p[j];
    }
    if (!(sw > 0)) continue;
    const Real e = s.p[i] - swp / sw;
    sum2 += e * e;
    ++n;
  }
  if (n == 0) return std::numeric_limits<Real>::quiet_NaN();
  return std::sqrt(sum2 / static_cast<Real>(n)) / reference_pressure;
}

}  // namespace isph
