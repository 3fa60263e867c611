#include "isph/pressure/pressure_laplacian.hpp"

#include <cmath>

#include "isph/sph/balanced_rows.hpp"

namespace isph {

namespace {
template <class Form>
void apply(const ParticleSet& s, const NeighbourList& nl, const CubicSplineKernel2D& kernel, Real eta,
           std::span<const Real> p, std::span<Real> out) {
  const Real eta2 = eta * eta;
  for_each_particle_balanced(nl, s.size(), [&](std::size_t i) {
    Real sum = 0;
    for (const Index j : nl.of(i)) {
      const Real dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      const Real r2 = dx * dx + dy * dy;
      const Real g = kernel.dWdr_over_r(std::sqrt(r2)) * r2 / (r2 + eta2);
      sum += Form::coefficient(s.m[j], s.rho[i], s.rho[j], g) * (p[i] - p[j]);
    }
    out[i] = sum;
  });
}
}  // namespace

void apply_pressure_laplacian(PressureLaplacian form, const ParticleSet& s, const NeighbourList& nl,
                              const CubicSplineKernel2D& kernel, Real eta, std::span<const Real> p,
                              std::span<Real> out) {
  if (form == PressureLaplacian::ShaoLo2003) {
    apply<PressureLaplacianShaoLo2003>(s, nl, kernel, eta, p, out);
  } else {
    apply<PressureLaplacianLee2008>(s, nl, kernel, eta, p, out);
  }
}

}  // namespace isph
