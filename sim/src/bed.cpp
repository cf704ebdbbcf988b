// Beds (paper §2.5, §2.6, Table 9): random non-overlapping insertion from a seed, gravity
// settling until the mean kinetic energy stays below 1 % of its peak, particle count chosen
// to reach the specimen height, particle density tuned to the dry bulk density.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "bed_internal.hpp"
#include "rig/common/build_info.hpp"
#include "rig/sim/contact/viscous_overstress.hpp"
#include "rig/sim/resolution_scaling.hpp"
#include "rig/sim/state.hpp"
#include "rig/sim/twin.hpp"
#include "rng.hpp"

namespace rig::sim {
namespace detail {

Geometry geometry_of(const TwinParams& p, const common::Specimen& s) {
  Geometry g;
  g.diameter_mm = p.container.diameter_mm > 0 ? p.container.diameter_mm : s.container.diameter_mm;
  g.height_mm = p.container.height_mm > 0 ? p.container.height_mm : s.container.height_mm;
  return g;
}

SimConfig sim_config(const TwinParams& p, const Geometry& g, double dt_s, bool with_tool) {
  SimConfig c;
  c.soil = p.soil;
  c.steel = p.steel;
  // The parameters are stated at bed.parameters_radius_m; the bed's particles may be finer.
  const double size_factor = resolution_factor(p.bed);
  c.particle_particle = scaled_to_resolution(p.particle_particle, size_factor);
  c.particle_container = scaled_to_resolution(p.particle_container, size_factor);
  c.particle_tool = scaled_to_resolution(p.particle_tool, size_factor);
  c.dt_s = dt_s;
  c.gravity_m_s2 = p.numerics.gravity_m_s2;
  c.skin_m = p.numerics.skin_m;
  c.base = true;
  c.wall_radius_m = g.diameter_mm * 0.5e-3;
  if (with_tool) c.tool = p.cone;
  return c;
}

// The settling's contacts: the test's, or with bed.frictionless_settling the soil's and the
// container's without friction, rolling friction and adhesion (a dense pack).
SimConfig settle_config(const TwinParams& p, const Geometry& g, double dt_s) {
  SimConfig c = sim_config(p, g, dt_s, false);
  if (p.bed.frictionless_settling)
    for (ContactParams* f : {&c.particle_particle, &c.particle_container}) {
      f->friction = 0.0;
      f->rolling_friction = 0.0;
      f->surface_energy_j_m2 = 0.0;
      f->pull_off_force_n = 0.0;
    }
  return c;
}

double time_step_s(const TwinParams& p, double density_kg_m3, double r_min_m) {
  if (p.numerics.fixed_dt_s > 0) return p.numerics.fixed_dt_s;
  // A viscous overstress stiffens the unloading line from k2 to k2 + κ k1: the step
  // shortens as √ of that ratio (contact/viscous_overstress.hpp).
  double stiffness = 1.0;
  for (const ContactParams* c : {&p.particle_particle, &p.particle_container, &p.particle_tool})
    stiffness = std::max(stiffness, contact::ViscousOverstress::stiffness_factor(*c));
  return p.numerics.rayleigh_fraction *
         rayleigh_time_step_s(r_min_m, density_kg_m3, p.soil.shear_modulus_pa, p.soil.poisson) /
         std::sqrt(stiffness);
}

// Random sequential insertion in the container column (the wall continues upwards as a
// collar), no overlaps, radii uniform in [r(1−s), r(1+s)], then sorted by height so that
// neighbours are close in memory.
void insert_particles(Simulation& sim, const TwinParams& p, const Geometry& g, int count,
                      std::uint64_t seed) {
  Rng rng(seed);
  const double rc = g.diameter_mm * 0.5e-3;
  const double r0 = p.bed.particle_radius_m, spread = p.bed.radius_spread;
  std::vector<double> radii(count);
  double vol = 0.0;
  for (auto& r : radii) {
    r = spread > 0 ? r0 * (1.0 + spread * (2.0 * rng.uniform() - 1.0)) : r0;
    vol += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  const double rmax = r0 * (1.0 + spread);
  if (rc <= rmax * 1.05) throw std::invalid_argument("container diameter is smaller than a particle");
  const double area = std::numbers::pi * (rc - rmax) * (rc - rmax);
  double column = vol / (p.bed.insertion_packing * area);
  // Grid hash for the overlap test.
  const double cell = 2.0 * rmax;
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> grid;
  auto key = [&](long ix, long iy, long iz) {
    return (static_cast<std::int64_t>(iz) << 40) ^ (static_cast<std::int64_t>(iy + 1000) << 20) ^ (ix + 1000);
  };
  std::vector<double> X, Y, Z, R;
  for (int k = 0; k < count; ++k) {
    const double r = radii[k];
    int tries = 0;
    for (;;) {
      if (++tries % 2000 == 0) column *= 1.1;  // too dense: lengthen the column
      const double a = 2.0 * std::numbers::pi * rng.uniform();
      const double rho = (rc - r - 1e-6) * std::sqrt(rng.uniform());
      const double x = rho * std::cos(a), y = rho * std::sin(a);
      const double z = r + 1e-6 + column * rng.uniform();
      const long ix = std::lround(std::floor(x / cell)), iy = std::lround(std::floor(y / cell)),
                 iz = std::lround(std::floor(z / cell));
      bool ok = true;
      for (long dz = -1; dz <= 1 && ok; ++dz)
        for (long dy = -1; dy <= 1 && ok; ++dy)
          for (long dx = -1; dx <= 1 && ok; ++dx) {
            auto it = grid.find(key(ix + dx, iy + dy, iz + dz));
            if (it == grid.end()) continue;
            for (std::uint32_t j : it->second) {
              const double ddx = x - X[j], ddy = y - Y[j], ddz = z - Z[j], rr = r + R[j];
              if (ddx * ddx + ddy * ddy + ddz * ddz < rr * rr) { ok = false; break; }
            }
          }
      if (!ok) continue;
      grid[key(ix, iy, iz)].push_back(static_cast<std::uint32_t>(X.size()));
      X.push_back(x); Y.push_back(y); Z.push_back(z); R.push_back(r);
      break;
    }
  }
  std::vector<std::size_t> order(X.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return Z[a] < Z[b]; });
  for (std::size_t k : order) sim.add_particle(X[k], Y[k], Z[k], R[k]);
}

double settle(Simulation& sim, const BedParams& b, double peak_in, std::uint64_t seed,
              const ProgressFn& progress, double min_s, std::chrono::steady_clock::time_point t0) {
  const double start = sim.time_s();
  const std::size_t n = std::max<std::size_t>(1, sim.particles().size());
  double peak = peak_in, below_since = -1.0;
  auto last_report = std::chrono::steady_clock::now();
  const int check_every = 10;
  for (std::uint64_t k = 0;; ++k) {
    sim.step();
    if (k % check_every) continue;
    const double t = sim.time_s() - start;
    const double ke = sim.kinetic_energy_j() / static_cast<double>(n);
    peak = std::max(peak, ke);
    if (ke < b.settle_ke_fraction * peak) {
      if (below_since < 0) below_since = t;
    } else {
      below_since = -1.0;
    }
    if (t >= min_s && below_since >= 0 && t - below_since >= b.settle_hold_s) return peak;
    if (t > b.settle_max_s)
      throw std::runtime_error("bed did not settle within bed.settle_max_s = " + std::to_string(b.settle_max_s) +
                               " s (mean KE " + std::to_string(ke) + " J, peak " + std::to_string(peak) + " J)");
    if (progress && (k % 1000) == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last_report).count() >= 1.0) {
        last_report = now;
        Progress pr;
        pr.seed = seed;
        pr.stage = "settle";
        pr.sim_time_s = t;
        pr.fraction = std::min(1.0, t / b.settle_max_s);
        pr.wall_s = std::chrono::duration<double>(now - t0).count();
        progress(pr);
      }
    }
  }
}

// Mean height of the bed's top surface: a grid of vertical probes (spacing
// bed.surface_probe_mm) over the container; each probe takes the highest sphere surface
// above it. Like a ruler laid on a levelled specimen.
double bed_height_m(const Particles& p, double rc, double probe_m) {
  double sum = 0.0;
  std::size_t count = 0;
  const int nk = static_cast<int>(std::ceil(rc / probe_m));
  for (int a = -nk; a <= nk; ++a)
    for (int b = -nk; b <= nk; ++b) {
      const double x = (a + 0.5) * probe_m, y = (b + 0.5) * probe_m;
      if (x * x + y * y > rc * rc) continue;
      double top = 0.0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double dx = x - p.x[i], dy = y - p.y[i];
        const double d2 = dx * dx + dy * dy, r2 = p.r[i] * p.r[i];
        if (d2 < r2) top = std::max(top, p.z[i] + std::sqrt(r2 - d2));
      }
      sum += top;
      ++count;
    }
  return count ? sum / count : 0.0;
}

double particle_volume_m3(const Particles& p) {
  double v = 0.0;
  for (double r : p.r) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return v;
}

}  // namespace detail

Simulation bed_simulation(const Bed& bed, const TwinParams& params) {
  if (!bed.state) throw std::invalid_argument("bed_simulation: the bed has no state (use settle_bed)");
  const detail::Geometry g{bed.container_diameter_mm, bed.container_height_mm};
  Simulation sim(detail::sim_config(params, g, bed.dt_s, true));
  sim.load(*bed.state);
  return sim;
}

Simulation insertion_simulation(const TwinParams& params, const common::Specimen& specimen, int count,
                                std::uint64_t seed) {
  validate(params);
  const detail::Geometry g = detail::geometry_of(params, specimen);
  const double rho = params.soil.density_kg_m3;
  Simulation sim(detail::sim_config(params, g, detail::time_step_s(params, rho, params.bed.particle_radius_m), false));
  sim.set_density(rho);
  detail::insert_particles(sim, params, g, count, seed);
  return sim;
}

Bed settle_bed(const TwinParams& params, const common::Specimen& specimen, std::uint64_t seed,
               ProgressFn progress, int threads, std::size_t min_particles_per_thread) {
  using namespace detail;
  validate(params);
  common::validate(specimen);
  const auto t0 = std::chrono::steady_clock::now();
  const Geometry g = geometry_of(params, specimen);
  const double rc = g.diameter_mm * 0.5e-3;
  const double area = std::numbers::pi * rc * rc;
  const double h_target = specimen.height_mm * 1e-3;
  const double rho_b = specimen.dry_bulk_density_g_cm3() * 1000.0;  // kg/m^3
  const double r0 = params.bed.particle_radius_m;
  const double rmin = r0 * (1.0 - params.bed.radius_spread);
  const double v1 = 4.0 / 3.0 * std::numbers::pi * r0 * r0 * r0;
  const double dt_settle = time_step_s(params, params.soil.density_kg_m3, rmin);
  const bool auto_count = params.bed.particle_count <= 0;
  int count = auto_count ? static_cast<int>(std::lround(params.bed.packing_fraction_guess * area * h_target / v1))
                         : params.bed.particle_count;
  count = std::max(count, 1);
  std::unique_ptr<Simulation> sim;
  double peak = 0.0, h = 0.0;
  std::vector<std::string> log;
  for (int it = 0; it < (auto_count ? params.bed.count_iterations : 1); ++it) {
    sim = std::make_unique<Simulation>(settle_config(params, g, dt_settle));
    sim->set_threads(threads, min_particles_per_thread);
    sim->set_density(params.soil.density_kg_m3);
    insert_particles(*sim, params, g, count, seed);
    peak = settle(*sim, params.bed, 0.0, seed, progress, params.bed.settle_min_s, t0);
    h = bed_height_m(sim->particles(), rc, params.bed.surface_probe_mm * 1e-3);
    log.push_back("count " + std::to_string(count) + " -> height " + std::to_string(h * 1e3) + " mm");
    if (!auto_count) break;
    const int next = std::max(1, static_cast<int>(std::lround(count * h_target / h)));
    if (next == count) break;
    if (it + 1 < params.bed.count_iterations) count = next;
  }
  // Density tuned so that particle mass / (container area × bed height) is the specimen's
  // dry bulk density (Table 9); the bed re-settles under its new weight, then is measured
  // again (repeat while outside half the tolerance).
  double rho_p = sim->density();
  double bulk = rho_p * particle_volume_m3(sim->particles()) / (area * h);
  if (params.bed.tune_density) {
    for (int it = 0; it < 4; ++it) {
      rho_p = rho_b * area * h / particle_volume_m3(sim->particles());
      sim->set_density(rho_p);
      peak = settle(*sim, params.bed, peak, seed, progress, params.bed.settle_hold_s, t0);
      h = bed_height_m(sim->particles(), rc, params.bed.surface_probe_mm * 1e-3);
      bulk = rho_p * particle_volume_m3(sim->particles()) / (area * h);
      if (std::abs(bulk - rho_b) <= 0.5 * params.bed.density_tolerance * rho_b) break;
    }
    if (std::abs(bulk - rho_b) > params.bed.density_tolerance * rho_b)
      throw std::runtime_error("bed bulk density " + std::to_string(bulk / 1000) + " g/cm^3 is outside +-" +
                               std::to_string(100 * params.bed.density_tolerance) + " % of the specimen's " +
                               std::to_string(rho_b / 1000));
  }
  // The bed must be inside the container (the collar above it is only for insertion).
  const auto& P = sim->particles();
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.z[i] < -P.r[i] || std::hypot(P.x[i], P.y[i]) > rc + P.r[i])
      throw std::runtime_error("particle " + std::to_string(i) + " left the container while settling");

  sim->sort_spatially();  // locality for the replay (matters for large beds)
  Bed bed;
  bed.seed = seed;
  bed.particle_count = P.size();
  bed.particle_radius_m = P.size() ? std::accumulate(P.r.begin(), P.r.end(), 0.0) / P.size() : 0;
  bed.particle_density_kg_m3 = rho_p;
  bed.particle_mass_kg = P.size() ? std::accumulate(P.m.begin(), P.m.end(), 0.0) / P.size() : 0;
  bed.height_mm = h * 1e3;
  bed.target_height_mm = specimen.height_mm;
  bed.bulk_density_g_cm3 = bulk / 1000.0;
  bed.target_bulk_density_g_cm3 = rho_b / 1000.0;
  bed.bulk_density_error_pct = 100.0 * (bulk - rho_b) / rho_b;
  bed.solid_fraction = particle_volume_m3(P) / (area * h);
  bed.container_diameter_mm = g.diameter_mm;
  bed.container_height_mm = g.height_mm;
  bed.settle_time_s = sim->time_s();
  bed.dt_s = time_step_s(params, rho_p, rmin);
  bed.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto snap = std::make_shared<Snapshot>(sim->snapshot());
  snap->time_s = 0.0;
  bed.state = snap;
  nlohmann::ordered_json j;
  j["kind"] = "dem_twin_bed";
  j["seed"] = seed;
  j["build_id"] = std::string(common::build_id());
  j["version"] = std::string(common::version());
  j["specimen"] = {{"label", specimen.label}, {"texture", specimen.texture},
                   {"water_content_pct", specimen.water_content_pct}, {"height_mm", specimen.height_mm},
                   {"dry_bulk_density_g_cm3", specimen.dry_bulk_density_g_cm3()}};
  j["particle_count"] = bed.particle_count;
  j["particle_density_kg_m3"] = bed.particle_density_kg_m3;
  j["particle_mass_kg"] = bed.particle_mass_kg;
  j["height_mm"] = bed.height_mm;
  j["bulk_density_g_cm3"] = bed.bulk_density_g_cm3;
  j["bulk_density_error_pct"] = bed.bulk_density_error_pct;
  j["solid_fraction"] = bed.solid_fraction;
  j["settle_time_s"] = bed.settle_time_s;
  j["settle_dt_s"] = dt_settle;
  j["count_iterations"] = log;
  j["wall_s"] = bed.wall_s;
  j["params"] = nlohmann::ordered_json::parse(params.to_json());
  bed.metadata_json = j.dump();
  return bed;
}

}  // namespace rig::sim
