#include "io/output.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace isph {

void StepStart::take(const ParticleSet& s, double time) {
  t = time;
  x = s.x;
  y = s.y;
  vx = s.vx;
  vy = s.vy;
}

ParticleSet state_within_step(const StepStart& start, const ParticleSet& end, double t_end, double t) {
  if (start.x.size() != end.size()) {
    throw std::invalid_argument("state_within_step: the particles changed in the step (outflow)");
  }
  if (!(t >= start.t && t <= t_end && t_end > start.t)) {
    throw std::invalid_argument("state_within_step: t = " + std::to_string(t) + " s is outside the step from " +
                                std::to_string(start.t) + " to " + std::to_string(t_end) + " s");
  }
  const double theta = (t - start.t) / (t_end - start.t);
  ParticleSet s = end;
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.x[i] = start.x[i] + theta * (end.x[i] - start.x[i]);
    s.y[i] = start.y[i] + theta * (end.y[i] - start.y[i]);
    s.vx[i] = start.vx[i] + theta * (end.vx[i] - start.vx[i]);
    s.vy[i] = start.vy[i] + theta * (end.vy[i] - start.vy[i]);
  }
  return s;
}

void write_atomically(const std::filesystem::path& path, const std::string& content) {
  write_atomically(path, [&](std::ostream& out) { out << content; });
}

void write_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    write(out);
    out.flush();
    if (!out) throw std::runtime_error("writing " + tmp.string() + " failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
}

namespace {
std::string comment_line(const std::string& provenance) {
  return provenance.empty() ? "" : "# " + provenance + "\n";
}

void write_count(std::ostream& o, std::size_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  o.write(buf, r.ptr - buf);
}

// One line per particle: "v\n" (a scalar) or "x y 0\n" (a 2-D vector as VTK's 3-D).
void write_scalar_lines(std::ostream& o, const std::vector<Real>& v) {
  for (const Real a : v) {
    write_number(o, a);
    o << '\n';
  }
}
void write_vector_lines(std::ostream& o, const std::vector<Real>& x, const std::vector<Real>& y) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    write_number(o, x[i]);
    o << ' ';
    write_number(o, y[i]);
    o << " 0\n";
  }
}
}  // namespace

void write_number(std::ostream& o, double v) {
  char buf[32];  // %.9g needs at most 16: "-1.23456789e-308"
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 9);
  o.write(buf, r.ptr - buf);
}

std::string vtk_polydata(const ParticleSet& s, double time, const std::string& provenance) {
  std::ostringstream o;
  write_vtk_polydata(o, s, time, provenance);
  return std::move(o).str();
}

void write_vtk_polydata(std::ostream& o, const ParticleSet& s, double time, const std::string& provenance) {
  const auto precision = o.precision();
  o << std::setprecision(9);
  const std::size_t n = s.size();
  o << "<?xml version=\"1.0\"?>\n";
  // An XML comment may not hold "--": such runs of dashes become one.
  std::string text = provenance;
  for (std::size_t k; (k = text.find("--")) != std::string::npos;) text.erase(k, 1);
  if (!text.empty()) o << "<!-- " << text << " -->\n";
  o << "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
       "<PolyData>\n"
       "<FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">"
    << time << "</DataArray></FieldData>\n"
    << "<Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
    << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
       "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  write_vector_lines(o, s.x, s.y);
  o << "</DataArray></Points>\n<Verts>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) {
    write_count(o, i);
    o << '\n';
  }
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) {
    write_count(o, i + 1);
    o << '\n';
  }
  o << "</DataArray>\n</Verts>\n<PointData Scalars=\"pressure\" Vectors=\"velocity\">\n"
       "<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  write_vector_lines(o, s.vx, s.vy);
  o << "</DataArray>\n<DataArray type=\"Float64\" Name=\"pressure\" format=\"ascii\">\n";
  write_scalar_lines(o, s.p);
  o << "</DataArray>\n<DataArray type=\"Float64\" Name=\"density\" format=\"ascii\">\n";
  write_scalar_lines(o, s.rho);
  o << "</DataArray>\n<DataArray type=\"Int32\" Name=\"kind\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << static_cast<int>(s.kind[i]) << '\n';
  o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"free_surface\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << static_cast<int>(s.free_surface[i]) << '\n';
  o << "</DataArray>\n</PointData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  o.precision(precision);
}

std::string pvd_series(const std::vector<std::pair<double, std::string>>& entries) {
  std::ostringstream o;
  o << std::setprecision(9)
    << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, file] : entries) o << "<DataSet timestep=\"" << t << "\" file=\"" << file << "\"/>\n";
  o << "</Collection>\n</VTKFile>\n";
  return o.str();
}

std::string surface_csv(const SurfaceProfile& profile, double time, const std::string& provenance) {
  std::ostringstream o;
  o << std::setprecision(9) << comment_line(provenance) << "# free-surface elevation (fluid fraction 1/2, paper/errata.md E-16) at t = "
    << time << " s\nx,y\n";
  for (std::size_t k = 0; k < profile.x.size(); ++k) {
    o << profile.x[k] << ',';
    if (std::isnan(profile.y[k])) o << "nan";
    else o << profile.y[k];
    o << '\n';
  }
  return o.str();
}

std::string particles_csv(const ParticleSet& s, double time, const std::string& provenance) {
  std::ostringstream o;
  write_particles_csv(o, s, time, provenance);
  return std::move(o).str();
}

void write_particles_csv(std::ostream& o, const ParticleSet& s, double time, const std::string& provenance) {
  const auto precision = o.precision();
  o << std::setprecision(9) << comment_line(provenance) << "# particles at t = " << time
    << " s; kind 0 fluid, 1 wall, 2 dummy; SI units\nx,y,vx,vy,p,rho,kind,free_surface\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (const double v : {s.x[i], s.y[i], s.vx[i], s.vy[i], s.p[i], s.rho[i]}) {
      write_number(o, v);
      o << ',';
    }
    o << static_cast<int>(s.kind[i]) << ',' << static_cast<int>(s.free_surface[i]) << '\n';
  }
  o.precision(precision);
}

}  // namespace isph
