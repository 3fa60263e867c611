// Tests of src/io/output.hpp: the text of the output files.
#include "io/output.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace isph {
namespace {

std::string stream_text(double v) {
  std::ostringstream o;
  o << std::setprecision(9) << v;
  return o.str();
}

std::string number_text(double v) {
  std::ostringstream o;
  write_number(o, v);
  return o.str();
}

// Property: write_number writes the text the stream wrote before it
// (`<< std::setprecision(9)`), so that no output file changes: over random
// bit patterns (every magnitude, subnormals included), random values of the
// sizes a run writes (positions, speeds, pressures, densities), integers
// and round numbers where %g switches between its fixed and exponent forms
// (1e-5, 1e9), the ties of the ninth digit, and +-0, +-inf and NaN. Exact
// text, because files written before and after must compare equal.
TEST(Output, NumbersHaveTheTextOfTheStream) {
  std::vector<double> values{0.0, -0.0, 1.0, -1.0, 1e-5, 9.99999999e-5, 1e-4, 1e9, 999999999.0, 1e10,
                             123456789.5, 0.1, 1000.5, 2.5e-9, 0.000123456785, 5e-324,
                             std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN()};
  std::mt19937_64 rng(17);
  for (int k = 0; k < 20000; ++k) {
    const double v = std::bit_cast<double>(rng());
    if (!std::isnan(v)) values.push_back(v);  // a NaN's payload and sign: one case above is enough
  }
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 20000; ++k) {
    const double scale = std::pow(10.0, static_cast<double>(k % 12) - 6.0);
    values.push_back(u(rng) * scale);
  }
  for (int k = -20; k <= 20; ++k) values.push_back(std::ldexp(1.0, k) * 3.0);
  for (const double v : values) EXPECT_EQ(number_text(v), stream_text(v)) << std::hexfloat << v;
}

}  // namespace
}  // namespace isph
