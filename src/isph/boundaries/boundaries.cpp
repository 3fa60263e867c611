#include "isph/boundaries/boundaries.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "isph/sph/balanced_rows.hpp"
#include "isph/sph/sph_operators.hpp"

namespace isph {

bool LatticeGeometry::is_solid(int a, int b) const {
  return std::any_of(solids.begin(), solids.end(), [&](const NodeBox& s) { return s.contains(a, b); });
}

namespace {

// Chebyshev distance (in nodes) from a solid node to the nearest flow node,
// looked up to `reach`; reach + 1 if none is that close.
int distance_to_flow(const LatticeGeometry& g, int a, int b, int reach) {
  for (int d = 1; d <= reach; ++d) {
    for (int da = -d; da <= d; ++da) {
      for (int db = -d; db <= d; ++db) {
        if (std::max(std::abs(da), std::abs(db)) == d && g.is_flow(a + da, b + db)) return d;
      }
    }
  }
  return reach + 1;
}

}  // namespace

BoundaryMap lay_particles(const LatticeGeometry& g, const FluidProperties& fluid, ParticleSet& s) {
  if (!(g.dx > 0.0)) throw std::invalid_argument("lay_particles: dx must be positive");
  if (g.flow.empty()) throw std::invalid_argument("lay_particles: the flow domain is empty");
  const Real mass = fluid.rho0 * g.dx * g.dx;
  const auto at = [&](int a, int b) {
    return Vec2{g.origin.x + a * g.dx, g.origin.y + b * g.dx};
  };

  // Fluid: the water boxes, node by node, each node once.
  std::vector<std::pair<int, int>> fluid_nodes;
  for (const auto& w : g.water) {
    for (int b = w.b0; b <= w.b1; ++b) {
      for (int a = w.a0; a <= w.a1; ++a) {
        if (!g.is_flow(a, b)) {
          std::ostringstream msg;
          msg << "lay_particles: water node (" << a << ", " << b << ") at (" << at(a, b).x << ", "
              << at(a, b).y << ") m lies " << (g.is_solid(a, b) ? "inside a solid" : "outside the flow domain");
          throw std::invalid_argument(msg.str());
        }
        fluid_nodes.emplace_back(a, b);
      }
    }
  }
  std::sort(fluid_nodes.begin(), fluid_nodes.end(),
            [](auto p, auto q) { return p.second != q.second ? p.second < q.second : p.first < q.first; });
  fluid_nodes.erase(std::unique(fluid_nodes.begin(), fluid_nodes.end()), fluid_nodes.end());
  for (const auto& [a, b] : fluid_nodes) s.add(at(a, b).x, at(a, b).y, mass, fluid.rho0, ParticleKind::Fluid);

  // Solids: classify every solid node by its distance to the flow domain.
  int amin = g.flow.a0, amax = g.flow.a1, bmin = g.flow.b0, bmax = g.flow.b1;
  for (const auto& box : g.solids) {
    amin = std::min(amin, box.a0);
    amax = std::max(amax, box.a1);
    bmin = std::min(bmin, box.b0);
    bmax = std::max(bmax, box.b1);
  }
  // book: wall_or_dummy
  std::vector<std::pair<int, int>> wall_nodes, dummy_nodes;
  for (int b = bmin; b <= bmax; ++b) {
    for (int a = amin; a <= amax; ++a) {
      if (!g.is_solid(a, b)) continue;
      const int d = distance_to_flow(g, a, b, 3);
      if (d == 1) wall_nodes.emplace_back(a, b);
      else if (d <= 3) dummy_nodes.emplace_back(a, b);
    }
  }
  // book: end wall_or_dummy
  const auto first_wall = static_cast<Index>(s.size());
  for (const auto& [a, b] : wall_nodes) s.add(at(a, b).x, at(a, b).y, mass, fluid.rho0, ParticleKind::Wall);
  const auto first_dummy = static_cast<Index>(s.size());
  for (const auto& [a, b] : dummy_nodes) s.add(at(a, b).x, at(a, b).y, mass, fluid.rho0, ParticleKind::Dummy);

  BoundaryMap map;
  map.dx = g.dx;
  map.mirror.resize(s.size());
  for (Index i = 0; i < s.size(); ++i) map.mirror[i] = i;
  // The candidate facing walls of a dummy: the wall particles within two
  // king moves (a dummy is at most 3 moves from the flow, so at least one
  // wall lies within 2), nearest first; the nearest is its mirror.
  const int span_a = amax - amin + 1;
  std::vector<long> wall_at(static_cast<std::size_t>(span_a) * static_cast<std::size_t>(bmax - bmin + 1), -1);
  const auto cell = [&](int a, int b) {
    return static_cast<std::size_t>(a - amin) + static_cast<std::size_t>(span_a) * static_cast<std::size_t>(b - bmin);
  };
  for (std::size_t w = 0; w < wall_nodes.size(); ++w) {
    wall_at[cell(wall_nodes[w].first, wall_nodes[w].second)] = static_cast<long>(w);
  }
  map.candidate_offset.assign(s.size() + 1, 0);
  std::vector<std::vector<Index>> per_dummy(dummy_nodes.size());
  for (std::size_t k = 0; k < dummy_nodes.size(); ++k) {
    const auto [a, b] = dummy_nodes[k];
    std::vector<std::pair<int, long>> found;  // (squared node distance, wall)
    for (int db = -2; db <= 2; ++db) {
      for (int da = -2; da <= 2; ++da) {
        const int aa = a + da, bb = b + db;
        if (aa < amin || aa > amax || bb < bmin || bb > bmax) continue;
        const long w = wall_at[cell(aa, bb)];
        if (w >= 0) found.emplace_back(da * da + db * db, w);
      }
    }
    if (found.empty()) throw std::logic_error("lay_particles: a dummy with no wall particle within 2 nodes");
    std::stable_sort(found.begin(), found.end(), [](auto p, auto q) { return p.first < q.first; });
    map.mirror[first_dummy + k] = static_cast<Index>(first_wall + static_cast<std::size_t>(found[0].second));
    for (const auto& f : found) {
      per_dummy[k].push_back(static_cast<Index>(first_wall + static_cast<std::size_t>(f.second)));
    }
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::size_t n = (i >= first_dummy) ? per_dummy[i - first_dummy].size() : 0;
    map.candidate_offset[i + 1] = map.candidate_offset[i] + static_cast<Index>(n);
  }
  for (const auto& list : per_dummy) map.candidates.insert(map.candidates.end(), list.begin(), list.end());
  for (const auto& box : g.solids) {
    map.solids_m.push_back({at(box.a0, box.b0).x, at(box.a0, box.b0).y, at(box.a1, box.b1).x,
                            at(box.a1, box.b1).y});
  }
  return map;
}

void apply_dummy_pressure(ParticleSet& s, const BoundaryMap& map) {
  for (Index i = 0; i < s.size(); ++i) {
    if (s.kind[i] == ParticleKind::Dummy) s.p[i] = s.p[map.mirror[i]];  // §3.5: P_d = P_w
  }
}

void pressure_gradient_with_walls(const ParticleSet& s, const NeighbourList& nl,
                                  const CubicSplineKernel2D& kernel, const BoundaryMap& map,
                                  std::span<Real> gx_out, std::span<Real> gy_out,
                                  std::span<const Real> pair_F) {
  pressure_gradient_over_rho_seen(
      s, nl, kernel, s.p,
      [&](std::size_t i, Index j) { return s.p[pressure_partner(s, map, j, s.x[i], s.y[i])]; },  // E-15
      gx_out, gy_out, pair_F);
}

namespace {
// [Monaghan1994, Eq. (3.4)]: |a| = D [(r0/r)^p1 - (r0/r)^p2] / r at distance
// r < r0 from the wall, capped so that one step does not carry the particle
// past r0 (E-08); at or behind the wall (r <= 0, wall lines only) the cap.
// book: capped_repulsion
Real capped_repulsion(const WallRepulsion& rep, Real r0, Real r, Real dt) {
  const Real cap = (r0 - r) / (dt * dt);
  if (r <= 0) return cap;
  const Real q = r0 / r;
  return std::min(rep.D * (std::pow(q, rep.p1) - std::pow(q, rep.p2)) / r, cap);
}
// book: end capped_repulsion
}  // namespace

void add_wall_repulsion(const ParticleSet& s, const NeighbourList& nl, const WallRepulsion& rep,
                        Real dx, Real dt, std::span<Real> ax, std::span<Real> ay) {
  const Real r0 = rep.r0_over_dx * dx;
  for_each_particle_balanced(nl, s.size(), [&](std::size_t i) {
    if (s.kind[i] != ParticleKind::Fluid) return;
    for (const Index j : nl.of(i)) {
      if (s.kind[j] != ParticleKind::Wall) continue;
      const Real dx_ij = s.x[i] - s.x[j], dy_ij = s.y[i] - s.y[j];
      const Real r2 = dx_ij * dx_ij + dy_ij * dy_ij;
      if (r2 >= r0 * r0 || r2 <= 0.0) continue;
      const Real r = std::sqrt(r2);
      const Real a = capped_repulsion(rep, r0, r, dt);  // along r_ij / r
      ax[i] += a * dx_ij / r;
      ay[i] += a * dy_ij / r;
    }
  });
}

void add_wall_line_repulsion(const ParticleSet& s, const BoundaryMap& map, const WallRepulsion& rep, Real dx,
                             Real dt, std::span<Real> ax, std::span<Real> ay) {
  const Real r0 = rep.r0_over_dx * dx;
  const auto n = static_cast<std::ptrdiff_t>(s.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    if (s.kind[i] != ParticleKind::Fluid) continue;
    const Real x = s.x[i], y = s.y[i];
    for (const auto& b : map.solids_m) {
      // book: wall_line_distance
      // Signed distance from the box and the outward normal there.
      const Real cx = std::clamp(x, b.x0, b.x1), cy = std::clamp(y, b.y0, b.y1);
      Real d, nx, ny;
      if (cx != x || cy != y) {  // outside: the nearest point is on a face or a corner
        d = std::hypot(x - cx, y - cy);
        if (d >= r0) continue;
        nx = (x - cx) / d;
        ny = (y - cy) / d;
      } else {  // inside: out through the nearest face
        const Real faces[4] = {x - b.x0, b.x1 - x, y - b.y0, b.y1 - y};
        const int k = static_cast<int>(std::min_element(faces, faces + 4) - faces);
        d = -faces[k];
        nx = k == 0 ? -1.0 : k == 1 ? 1.0 : 0.0;
        ny = k == 2 ? -1.0 : k == 3 ? 1.0 : 0.0;
      }
      // book: end wall_line_distance
      const Real a = capped_repulsion(rep, r0, d, dt);  // along the outward normal
      ax[i] += a * nx;
      ay[i] += a * ny;
    }
  }
}

void remove_fluid_particles(ParticleSet& s, BoundaryMap& map, const std::vector<char>& remove) {
  const std::size_t n = s.size();
  if (remove.size() != n) throw std::invalid_argument("remove_fluid_particles: wrong flag count");
  std::vector<Index> new_index(n), keep;
  keep.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (remove[i] && s.kind[i] != ParticleKind::Fluid) {
      throw std::invalid_argument("remove_fluid_particles: only fluid particles may leave the domain");
    }
    new_index[i] = static_cast<Index>(keep.size());
    if (!remove[i]) keep.push_back(static_cast<Index>(i));
  }
  if (keep.size() == n) return;
  // Keep the survivors in order (a permutation of the survivors onto 0..k-1).
  ParticleSet t;
  t.reserve(keep.size());
  BoundaryMap m;
  m.dx = map.dx;
  m.solids_m = map.solids_m;
  m.candidate_offset.push_back(0);
  for (const Index i : keep) {
    const Index k = t.add(s.x[i], s.y[i], s.m[i], s.rho[i], s.kind[i]);
    t.vx[k] = s.vx[i];
    t.vy[k] = s.vy[i];
    t.p[k] = s.p[i];
    t.free_surface[k] = s.free_surface[i];
    m.mirror.push_back(new_index[map.mirror[i]]);
    for (Index c = map.candidate_offset[i]; c < map.candidate_offset[i + 1]; ++c) {
      m.candidates.push_back(new_index[map.candidates[c]]);
    }
    m.candidate_offset.push_back(static_cast<Index>(m.candidates.size()));
  }
  s = std::move(t);
  map = std::move(m);
}

bool inside_a_solid(const ParticleSet& s, const BoundaryMap& map, std::size_t i) {
  if (s.kind[i] != ParticleKind::Fluid) return false;
  const Real half = 0.5 * map.dx;
  for (const auto& b : map.solids_m) {
    if (s.x[i] > b.x0 + half && s.x[i] < b.x1 - half && s.y[i] > b.y0 + half && s.y[i] < b.y1 - half) return true;
  }
  return false;
}

std::size_t count_wall_penetrations(const ParticleSet& s, const BoundaryMap& map) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < s.size(); ++i) count += inside_a_solid(s, map, i) ? 1 : 0;
  return count;
}

// Mirror across the wall line: a particle d inside a face ends d outside
// it, with its normal velocity into the face removed (E-22). The face is
// the nearest of the solid that holds the particle; where two solids meet
// (a corner of the tank: the bed and a side wall) the image can land in
// the other one, and the mirror is taken again from there (at most four
// times; a particle still inside a solid after that stays, and fails the
// penetration check).
std::size_t push_out_of_solids(ParticleSet& s, const BoundaryMap& map) {
  std::size_t moved = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!inside_a_solid(s, map, i)) continue;
    for (int pass = 0; pass < 4; ++pass) {
      Real depth = std::numeric_limits<Real>::infinity(), nx = 0, ny = 0;
      for (const auto& b : map.solids_m) {
        if (!(s.x[i] > b.x0 && s.x[i] < b.x1 && s.y[i] > b.y0 && s.y[i] < b.y1)) continue;
        const Real d[4] = {s.x[i] - b.x0, b.x1 - s.x[i], s.y[i] - b.y0, b.y1 - s.y[i]};
        const Real n[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
        for (int f = 0; f < 4; ++f) {
          if (d[f] < depth) {
            depth = d[f];
            nx = n[f][0];
            ny = n[f][1];
          }
        }
      }
      if (!std::isfinite(depth)) break;  // in no solid: out
      s.x[i] += 2 * depth * nx;
      s.y[i] += 2 * depth * ny;
      const Real vn = s.vx[i] * nx + s.vy[i] * ny;
      if (vn < 0) {
        s.vx[i] -= vn * nx;
        s.vy[i] -= vn * ny;
      }
    }
    ++moved;
  }
  return moved;
}

}  // namespace isph
