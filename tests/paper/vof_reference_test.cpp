// The committed VOF reference (verification/vof/reference/): every profile
// parses, its stations increase, its times increase, the water upstream of
// the gate only drains (its area under the profile does not grow), and for
// the gate, whose jet runs on the bed, the area under the whole profile is
// the initial water to 5 % (the surface is known to about a cell, 2.5 mm,
// over a 0.47 m domain: 0.0012 m^2 of 0.0227 m^2). (Under the free jet of the
// orifice the area under the profile also counts the air below the jet.)
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <regex>
#include <string>

#include "isph/diagnostics/flow_diagnostics.hpp"

namespace isph {
namespace {

namespace fs = std::filesystem;
const fs::path kRef = fs::path(ISPH_SOURCE_DIR) / "verification/vof/reference";

// Water area under a profile (dry = 0), trapezoidal in x, up to x_max.
Real area(const SurfaceProfile& p, Real x_max = 1e300) {
  Real a = 0;
  for (std::size_t k = 1; k < p.x.size() && p.x[k] <= x_max; ++k) {
    const Real y0 = std::isnan(p.y[k - 1]) ? 0.0 : p.y[k - 1], y1 = std::isnan(p.y[k]) ? 0.0 : p.y[k];
    a += 0.5 * (y0 + y1) * (p.x[k] - p.x[k - 1]);
  }
  return a;
}

TEST(VofReference, ProfilesParseAndHoldTheWater) {
  ASSERT_TRUE(fs::exists(kRef));
  int files = 0;
  for (const auto& dir : fs::directory_iterator(kRef)) {
    if (!dir.is_directory()) continue;
    const SurfaceProfile p0 = read_surface_csv((dir.path() / "surface_t0.csv").string());
    const Real a0 = area(p0);
    const Real gate_face = 0.154;  // x of the gate's upstream face in the shipped scenes
    Real upstream_previous = area(p0, gate_face);
    const bool attached_jet = dir.path().filename().string().rfind("gate_", 0) == 0;
    ASSERT_GT(a0, 0.0) << dir.path();
    double previous_t = -1;
    std::vector<std::pair<double, fs::path>> by_time;
    for (const auto& f : fs::directory_iterator(dir.path())) {
      std::smatch m;
      const std::string name = f.path().filename().string();
      if (std::regex_match(name, m, std::regex(R"(surface_t([0-9.]+)\.csv)"))) by_time.emplace_back(std::stod(m[1]), f.path());
    }
    std::sort(by_time.begin(), by_time.end());
    for (const auto& [t, path] : by_time) {
      SCOPED_TRACE(path.string());
      EXPECT_GT(t, previous_t);
      previous_t = t;
      const SurfaceProfile p = read_surface_csv(path.string());
      ASSERT_GT(p.x.size(), 10U);
      for (std::size_t k = 1; k < p.x.size(); ++k) EXPECT_GT(p.x[k], p.x[k - 1]);
      if (attached_jet) {
        EXPECT_NEAR(area(p) / a0, 1.0, 0.05);
      }
      const Real upstream = area(p, gate_face);
      EXPECT_LE(upstream, upstream_previous * (1 + 1e-9));
      upstream_previous = upstream;
      ++files;
    }
  }
  EXPECT_GE(files, 4);
}

}  // namespace
}  // namespace isph
