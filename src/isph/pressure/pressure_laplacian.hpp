/**
# §5 The two SPH forms of the pressure Laplacian, Eqs. (27) and (28)

Both projections solve div((1/rho) grad P) = source. The paper compares two
SPH forms of the left-hand side. Writing P_ij = P_i - P_j, r = |r_ij| and
F_ij r^2 = r_ij . grad_i W_ij (negative inside the support):

    Eq. (27) [ShaoLo2003]:
      div((1/rho) grad P)_i = sum_j  8 m_j / (rho_i + rho_j)^2  P_ij (r_ij . grad_i W_ij) / (r^2 + eta^2)

    Eq. (28) [Lee2008, after CumminsRudman1999]:
      lap P_i = (2/rho_i) sum_j m_j P_ij (r_ij . grad_i W_ij) / (r^2 + eta^2)

Eq. (28) is printed as lap P, not div((1/rho) grad P); used in the PPE it
is divided by rho_i (the 1/rho of the operator taken at particle i), so its
coefficient is 2 m_j / rho_i^2 (errata E-09). Then the two coincide when
all densities are equal (8/(2 rho)^2 = 2/rho^2) and differ at first order
in the density variation: with rho_j = rho_i (1 + e),
8/(rho_i + rho_j)^2 = (2/rho_i^2)(1 - e + O(e^2)).
tests/pressure/pressure_laplacian_test.cpp measures both facts.

Each form is a tiny policy with one static function, the coefficient a_ij
with L(P)_i = sum_j a_ij (P_i - P_j); the PPE assembly is a template on the
policy, so the choice costs nothing per pair.
*/
#pragma once

#include <span>
#include <string_view>

#include "isph/sph/kernel.hpp"
#include "isph/sph/named_choice.hpp"
#include "isph/sph/neighbour_search.hpp"
#include "isph/sph/particles.hpp"
#include "isph/sph/types.hpp"

namespace isph {

/// The Laplacian forms, chosen by name: "shao_lo_2003", "lee_2008".
enum class PressureLaplacian { ShaoLo2003, Lee2008 };
inline constexpr NameTable<PressureLaplacian, 2> kPressureLaplacians{
    {{"shao_lo_2003", PressureLaplacian::ShaoLo2003}, {"lee_2008", PressureLaplacian::Lee2008}}};
[[nodiscard]] inline PressureLaplacian pressure_laplacian_from_name(std::string_view name) {
  return choose_by_name("pressure Laplacian", name, kPressureLaplacians);
}
[[nodiscard]] inline const char* to_string(PressureLaplacian l) { return name_of(l, kPressureLaplacians); }

/// Eq. (27). `rdotgrad_over_r2eta2` is (r_ij . grad_i W_ij) / (r^2 + eta^2).
struct PressureLaplacianShaoLo2003 {
  static Real coefficient(Real m_j, Real rho_i, Real rho_j, Real rdotgrad_over_r2eta2) {
    const Real rho_sum = rho_i + rho_j;
    return 8.0 * m_j / (rho_sum * rho_sum) * rdotgrad_over_r2eta2;  // Eq. (27)
  }
};

/// Eq. (28), divided by rho_i (errata E-09).
struct PressureLaplacianLee2008 {
  static Real coefficient(Real m_j, Real rho_i, Real /*rho_j*/, Real rdotgrad_over_r2eta2) {
    return 2.0 * m_j / (rho_i * rho_i) * rdotgrad_over_r2eta2;  // Eq. (28) / rho_i
  }
};

/// Apply a Laplacian form to a field p, matrix-free, for every particle:
/// out_i = sum_j a_ij (p_i - p_j), densities from s.rho. For tests and
/// diagnostics; the PPE assembles the same coefficients into a matrix.
void apply_pressure_laplacian(PressureLaplacian form, const ParticleSet& s, const NeighbourList& nl,
                              const CubicSplineKernel2D& kernel, Real eta, std::span<const Real> p,
                              std::span<Real> out);

}  // namespace isph
