#pragma once
#include <chrono>

#include "rig/common/specimen.hpp"
#include "rig/sim/simulation.hpp"
#include "rig/sim/twin.hpp"

namespace rig::sim::detail {

struct Geometry {
  double diameter_mm = 88.0, height_mm = 40.0;
};
Geometry geometry_of(const TwinParams& p, const common::Specimen& s);
SimConfig sim_config(const TwinParams& p, const Geometry& g, double dt_s, bool with_tool);
SimConfig settle_config(const TwinParams& p, const Geometry& g, double dt_s);
double time_step_s(const TwinParams& p, double density_kg_m3, double r_min_m);
void insert_particles(Simulation& sim, const TwinParams& p, const Geometry& g, int count, std::uint64_t seed);
double settle(Simulation& sim, const BedParams& b, double peak_in, std::uint64_t seed, const ProgressFn& progress,
              double min_s, std::chrono::steady_clock::time_point t0);
double bed_height_m(const Particles& p, double rc, double probe_m);
double particle_volume_m3(const Particles& p);

}  // namespace rig::sim::detail
