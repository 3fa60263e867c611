/**
# Writing what a run computed

Files users already know: one VTK XML PolyData file (.vtp) per output time
with a ParaView series file (.pvd) that lists them, and CSV files for
gnuplot and spreadsheets. Every whole file is written atomically: first to
`name.tmp`, then renamed, so that an interrupted or failed run never leaves
a half-written file, only complete earlier ones.
*/
#pragma once

#include <functional>
#include <ostream>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "isph/diagnostics/flow_diagnostics.hpp"
#include "isph/sph/particles.hpp"

namespace isph {

/// The positions and velocities of the particles at the start of a step,
/// kept so that an output time inside the step can be written at that time.
struct StepStart {
  double t = 0;
  std::vector<Real> x, y, vx, vy;
  void take(const ParticleSet& s, double time);
};

/// The state written for an output time t that a step passes, t_start < t <=
/// t_end: each particle at the point of the straight line from its position
/// at the start of the step to its position at the end that is as far along
/// as t is along the step, its velocity interpolated alike; pressure,
/// density and the free-surface flags are those of the step (they are not
/// defined in between). The step itself is not changed: an output is an
/// observation, and asking for another never changes a run (a run whose
/// steps were shortened to land on the output times would diverge from the
/// same run with other outputs, and a marginal run, Fig. 5's, can then fail
/// where the other reaches its end: errata E-24). Requires the same particles
/// at both ends (no outflow, no push-out in the step); throws
/// std::invalid_argument otherwise, or if t is outside the step.
[[nodiscard]] ParticleSet state_within_step(const StepStart& start, const ParticleSet& end, double t_end, double t);

/// Write `content` to `path` through a temporary file and a rename.
/// Throws std::runtime_error naming the path on failure.
void write_atomically(const std::filesystem::path& path, const std::string& content);
/// The same for content streamed by `write` into the temporary file (a
/// large file need not be held in memory first).
void write_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

/// A number as every CSV and VTK file here writes it: the text of
/// `out << std::setprecision(9) << v` (printf's %.9g), made by std::to_chars,
/// which is several times faster than the stream's own formatting (that
/// formatting was most of the cost of writing a particle file).
void write_number(std::ostream& out, double v);

/// VTK XML PolyData (ASCII) of all particles: position, velocity,
/// pressure, density, kind (0 fluid, 1 wall, 2 dummy), free_surface.
/// `provenance` (one line: the scene, its hash, the tool and its version)
/// goes into a comment, here and in the CSVs below, so that a file names
/// what made it wherever it is copied.
[[nodiscard]] std::string vtk_polydata(const ParticleSet& s, double time, const std::string& provenance = "");
/// The same written to a stream (a run streams it to the file: at 1e6
/// particles the text is about 100 MB).
void write_vtk_polydata(std::ostream& out, const ParticleSet& s, double time, const std::string& provenance = "");

/// A ParaView series (.pvd) of (time, file) entries.
[[nodiscard]] std::string pvd_series(const std::vector<std::pair<double, std::string>>& entries);

/// "x,y" rows of a surface profile (y = nan where dry).
[[nodiscard]] std::string surface_csv(const SurfaceProfile& profile, double time, const std::string& provenance = "");

/// CSV of all particles: x,y,vx,vy,p,rho,kind,free_surface (kind as in the VTK file).
[[nodiscard]] std::string particles_csv(const ParticleSet& s, double time, const std::string& provenance = "");
/// The same written to a stream.
void write_particles_csv(std::ostream& out, const ParticleSet& s, double time, const std::string& provenance = "");

}  // namespace isph
