#pragma once
// Legacy VTK (ASCII, "# vtk DataFile Version 3.0") files that ParaView opens: the particles
// as points with radius, velocity and force; the tool as a triangulated surface of
// revolution; the container as its wall and base.
#include <string>

#include "rig/sim/simulation.hpp"

namespace rig::sim {

void write_vtk_particles(const std::string& path, const Simulation& sim);
void write_vtk_tool(const std::string& path, const ToolSurface& tool, const common::ConeGeometry& g);
void write_vtk_container(const std::string& path, double radius_m, double height_m);

}  // namespace rig::sim
