/**
# Basic types

Every quantity in the suite is in SI units (m, s, kg, Pa) and stored as `Real`
(double precision: the pressure Poisson equation of §4 is solved to a relative
residual of 1e-10 or better, which single precision cannot represent).
*/
#pragma once

#include <cstddef>
#include <cstdint>

namespace isph {

using Real = double;
using Index = std::uint32_t;  // particle index; 4e9 is far above the 1e6 target

/// A 2-D vector for small, local computations (never for particle storage,
/// which is a structure of arrays, see particles.hpp).
struct Vec2 {
  Real x = 0;
  Real y = 0;
};

}  // namespace isph
