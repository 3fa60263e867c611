#include "isph/pressure/pressure_laplacian.hpp"

#include <cmath>

namespace isph {

namespace {
template <class Form>
void apply(const ParticleSet& s, const NeighbourList& nl, const CubicSplineKernel2D& kernel, Real eta,
           std::span<const Real> p, std::span<Real> out) {
  const Real eta2 = eta * eta;
  const auto n = static_cast<std::ptrdiff_t>(s.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    Real sum = 0;
    for (const Index j : nl.of(i)) {
      const Real dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      const Real r2 = dx * dx + dy * dy;
      const Real g = kernel.dWdr_over_r(std::sqrt(r2)) * r2 / (r2 + eta2);
      sum += Form::coefficient(s.m[j], s.rho[i], s.rho[j], g) * (p[i] - p[j]);
    }
    out[i] = sum;
  }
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
