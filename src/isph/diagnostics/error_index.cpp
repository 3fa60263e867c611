#include "isph/diagnostics/error_index.hpp"

#include "isph/sph/sph_operators.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace isph {

namespace {

// The sums of Eq. (24)'s variants over some fluid particles.
struct ErrorSums {
  Real in_cont = 0, all_cont = 0, in_sum = 0, all_sum = 0, in_abs = 0;
  std::size_t n_in = 0, n_all = 0;
  ErrorSums& operator+=(const ErrorSums& o) {
    in_cont += o.in_cont;
    all_cont += o.all_cont;
    in_sum += o.in_sum;
    all_sum += o.all_sum;
    in_abs += o.in_abs;
    n_in += o.n_in;
    n_all += o.n_all;
    return *this;
  }
};

// Particles per block of the sum: each block is summed in index order by one
// thread, and the block sums are added in block order (as the dot products
// of team_linear_algebra.hpp). An OpenMP reduction(+) instead adds the
// threads' partial sums in the order they arrive, so at 3 threads or more
// the mean could change in its last bits from one run to the next, and at
// any two thread counts it differed (steps.csv would not be reproducible).
constexpr std::size_t kSumBlock = 1024;

}  // namespace

DensityErrorIndex density_error_index(const ParticleSet& s, const NeighbourList& nl,
                                      const CubicSplineKernel2D& kernel,
                                      std::span<const Real> summation_density, Real rho0, Real dt) {
  std::vector<Real> rate(s.size());
  continuity_rate(s, nl, kernel, rate);  // d rho_i / dt, Eq. (20)
  return density_error_index_from_rates(s, rate, summation_density, rho0, dt);
}

DensityErrorIndex density_error_index_from_rates(const ParticleSet& s, std::span<const Real> continuity_rate,
                                                 std::span<const Real> summation_density, Real rho0, Real dt) {
  const std::size_t n = s.size();
  std::vector<ErrorSums> blocks((n + kSumBlock - 1) / kSumBlock);
  const auto block_count = static_cast<std::ptrdiff_t>(blocks.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < block_count; ++b) {
    ErrorSums sums;
    const std::size_t first = static_cast<std::size_t>(b) * kSumBlock;
    const std::size_t last = std::min(n, first + kSumBlock);
    for (std::size_t i = first; i < last; ++i) {
      if (s.kind[i] != ParticleKind::Fluid) continue;
      const Real e_cont = dt * continuity_rate[i] / rho0;  // (rho_{t+1} - rho0)/rho0, Eq. (24) with Eq. (20)
      const Real e_sum = (summation_density[i] - rho0) / rho0;
      sums.all_cont += e_cont;
      sums.all_sum += e_sum;
      ++sums.n_all;
      if (!s.free_surface[i]) {
        sums.in_cont += e_cont;
        sums.in_sum += e_sum;
        sums.in_abs += std::abs(e_sum);
        ++sums.n_in;
      }
    }
    blocks[static_cast<std::size_t>(b)] = sums;
  }
  ErrorSums total;
  for (const ErrorSums& b : blocks) total += b;

  DensityErrorIndex e;
  e.interior_count = total.n_in;
  e.fluid_count = total.n_all;
  if (total.n_in > 0) {
    e.interior_continuity = total.in_cont / static_cast<Real>(total.n_in);
    e.interior_summation = total.in_sum / static_cast<Real>(total.n_in);
    e.interior_mean_abs_summation = total.in_abs / static_cast<Real>(total.n_in);
  }
  if (total.n_all > 0) {
    e.all_continuity = total.all_cont / static_cast<Real>(total.n_all);
    e.all_summation = total.all_sum / static_cast<Real>(total.n_all);
  }
  return e;
}

}  // namespace isph
