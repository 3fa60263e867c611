/**
# Writing what a run computed

Files users already know: one VTK XML PolyData file (.vtp) per output time
with a ParaView series file (.pvd) that lists them, and CSV files for
gnuplot and spreadsheets. Every whole file is written atomically: first to
`name.tmp`, then renamed, so that an interrupted or failed run never leaves
a half-written file, only complete earlier ones.
*/
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "isph/diagnostics/flow_diagnostics.hpp"
#include "isph/sph/particles.hpp"

namespace isph {

/// Write `content` to `path` through a temporary file and a rename.
/// Throws std::runtime_error naming the path on failure.
void write_atomically(const std::filesystem::path& path, const std::string& content);

/// VTK XML PolyData (ASCII) of all particles: position, velocity,
/// pressure, density, kind (0 fluid, 1 wall, 2 dummy), free_surface.
/// `provenance` (one line: the scene, its hash, the tool and its version)
/// goes into a comment, here and in the CSVs below, so that a file names
/// what made it wherever it is copied.
[[nodiscard]] std::string vtk_polydata(const ParticleSet& s, double time, const std::string& provenance = "");

/// A ParaView series (.pvd) of (time, file) entries.
[[nodiscard]] std::string pvd_series(const std::vector<std::pair<double, std::string>>& entries);

/// "x,y" rows of a surface profile (y = nan where dry).
[[nodiscard]] std::string surface_csv(const SurfaceProfile& profile, double time, const std::string& provenance = "");

/// CSV of all particles: x,y,vx,vy,p,rho,kind,free_surface (kind as in the VTK file).
[[nodiscard]] std::string particles_csv(const ParticleSet& s, double time, const std::string& provenance = "");

}  // namespace isph
