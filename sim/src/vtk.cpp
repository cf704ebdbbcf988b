#include "rig/sim/vtk.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace rig::sim {

namespace {
std::ofstream open(const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write VTK file '" + path + "'");
  f.precision(9);
  return f;
}

// A surface of revolution about z from a profile (rho, z), as quads split into triangles.
void write_revolution(const std::string& path, const std::vector<std::pair<double, double>>& prof,
                      const char* title) {
  const int seg = 48;
  auto f = open(path);
  f << "# vtk DataFile Version 3.0\n" << title << "\nASCII\nDATASET POLYDATA\n";
  f << "POINTS " << prof.size() * seg << " double\n";
  for (const auto& [rho, z] : prof)
    for (int k = 0; k < seg; ++k) {
      const double a = 2.0 * std::numbers::pi * k / seg;
      f << rho * std::cos(a) << ' ' << rho * std::sin(a) << ' ' << z << '\n';
    }
  const std::size_t ntri = (prof.size() - 1) * seg * 2;
  f << "POLYGONS " << ntri << ' ' << ntri * 4 << '\n';
  for (std::size_t p = 0; p + 1 < prof.size(); ++p)
    for (int k = 0; k < seg; ++k) {
      const std::size_t a = p * seg + k, b = p * seg + (k + 1) % seg;
      const std::size_t c = a + seg, d = b + seg;
      f << "3 " << a << ' ' << b << ' ' << d << "\n3 " << a << ' ' << d << ' ' << c << '\n';
    }
}
}  // namespace

void write_vtk_particles(const std::string& path, const Simulation& sim) {
  const Particles& p = sim.particles();
  auto f = open(path);
  f << "# vtk DataFile Version 3.0\nSoilRig DEM twin particles t=" << sim.time_s()
    << " s\nASCII\nDATASET POLYDATA\n";
  f << "POINTS " << p.size() << " double\n";
  for (std::size_t i = 0; i < p.size(); ++i) f << p.x[i] << ' ' << p.y[i] << ' ' << p.z[i] << '\n';
  f << "VERTICES " << p.size() << ' ' << 2 * p.size() << '\n';
  for (std::size_t i = 0; i < p.size(); ++i) f << "1 " << i << '\n';
  f << "POINT_DATA " << p.size() << "\nSCALARS radius double 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < p.size(); ++i) f << p.r[i] << '\n';
  f << "VECTORS velocity double\n";
  for (std::size_t i = 0; i < p.size(); ++i) f << p.vx[i] << ' ' << p.vy[i] << ' ' << p.vz[i] << '\n';
  // Contact force (total force minus gravity).
  const double g = sim.config().gravity_m_s2;
  f << "VECTORS force double\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    f << p.fx[i] << ' ' << p.fy[i] << ' ' << p.fz[i] + g * p.m[i] << '\n';
}

void write_vtk_tool(const std::string& path, const ToolSurface& tool, const common::ConeGeometry&) {
  const double z0 = tool.tip_z();
  std::vector<std::pair<double, double>> prof;
  const int n = 12;
  for (int k = 0; k <= n; ++k)
    prof.emplace_back(tool.base_radius_m() * k / n, z0 + tool.cone_height_m() * k / n);
  prof.emplace_back(tool.base_radius_m(), z0 + tool.total_height_m());
  prof.emplace_back(0.0, z0 + tool.total_height_m());
  write_revolution(path, prof, "SoilRig tool (cone on cylinder)");
}

void write_vtk_container(const std::string& path, double radius_m, double height_m) {
  write_revolution(path, {{0.0, 0.0}, {radius_m, 0.0}, {radius_m, height_m}}, "SoilRig container");
}

}  // namespace rig::sim
