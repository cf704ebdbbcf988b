#include "rig/sim/simulation.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <variant>

#include "cell_grid.hpp"
#include "simulation_kernels.hpp"
#include "step_pool.hpp"

namespace rig::sim {

void Particles::resize(std::size_t n) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &r, &m,
                  &inv_m, &inv_i})
    v->resize(n, 0.0);
}

Simulation::Simulation(const SimConfig& cfg)
    : cfg_(cfg),
      law_pp_(make_law(cfg.particle_particle, "particle_particle", cfg.dt_s)),
      law_pc_(make_law(cfg.particle_container, "particle_container", cfg.dt_s)),
      law_pt_(make_law(cfg.particle_tool, "particle_tool", cfg.dt_s)),
      estar_pp_(effective_youngs_pa(cfg.soil, cfg.soil)),
      gstar_pp_(effective_shear_pa(cfg.soil, cfg.soil)),
      estar_pw_(effective_youngs_pa(cfg.soil, cfg.steel)),
      gstar_pw_(effective_shear_pa(cfg.soil, cfg.steel)),
      density_(cfg.soil.density_kg_m3) {
  if (!(cfg.dt_s > 0.0)) throw std::invalid_argument("simulation: dt must be > 0");
  if (!(cfg.skin_m >= 0.0)) throw std::invalid_argument("numerics.skin_m: must be >= 0");
  if (cfg.tool) tool_.emplace(*cfg.tool);
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::set_threads(int threads, std::size_t min_particles_per_thread) {
  if (threads < 1) throw std::invalid_argument("simulation: threads must be >= 1");
  pool_min_particles_ = min_particles_per_thread * static_cast<std::size_t>(threads);
  pair_index_valid_ = false;
  if (threads == (pool_ ? pool_->threads() : 1)) return;
  pool_.reset();
  if (threads > 1) pool_ = std::make_unique<detail::StepPool>(threads);
}

int Simulation::threads() const { return pooled() ? pool_->threads() : 1; }

void Simulation::set_soil_stiffness_factor(double factor) {
  if (!(factor > 0.0) || !std::isfinite(factor))
    throw std::invalid_argument("simulation: the soil's stiffness factor must be finite and > 0");
  soil_factor_ = factor;
  Material soil = cfg_.soil;
  soil.shear_modulus_pa *= factor;  // times exactly 1.0: the configured moduli, bit for bit
  estar_pp_ = effective_youngs_pa(soil, soil);
  gstar_pp_ = effective_shear_pa(soil, soil);
  estar_pw_ = effective_youngs_pa(soil, cfg_.steel);
  gstar_pw_ = effective_shear_pa(soil, cfg_.steel);
}

void Simulation::update_uniform() {
  uniform_ = true;
  for (std::size_t i = 1; i < p_.size(); ++i)
    if (p_.r[i] != p_.r[0] || p_.m[i] != p_.m[0]) { uniform_ = false; break; }
}

void Simulation::recompute_mass(std::size_t i) {
  const double r = p_.r[i];
  const double m = density_ * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  p_.m[i] = m;
  p_.inv_m[i] = 1.0 / m;
  p_.inv_i[i] = 1.0 / (0.4 * m * r * r);
}

void Simulation::set_density(double rho) {
  if (!(rho > 0.0)) throw std::invalid_argument("particle density must be > 0 kg/m^3");
  density_ = rho;
  for (std::size_t i = 0; i < p_.size(); ++i) recompute_mass(i);
  update_uniform();
}

std::size_t Simulation::add_particle(double x, double y, double z, double r, double vx, double vy,
                                     double vz) {
  if (!(r > 0.0)) throw std::invalid_argument("particle radius must be > 0 m");
  const std::size_t i = p_.size();
  p_.resize(i + 1);
  p_.x[i] = x; p_.y[i] = y; p_.z[i] = z; p_.r[i] = r;
  p_.vx[i] = vx; p_.vy[i] = vy; p_.vz[i] = vz;
  recompute_mass(i);
  update_uniform();
  base_h_.resize(i + 1);
  wall_h_.resize(i + 1);
  tool_h_.resize(i + 1);
  list_valid_ = false;
  forces_valid_ = false;
  return i;
}

void Simulation::load(const Snapshot& s) {
  p_ = s.p;
  density_ = s.density_kg_m3;
  for (std::size_t i = 0; i < p_.size(); ++i) recompute_mass(i);
  update_uniform();
  pairs_ = s.pairs;
  base_h_ = s.base;
  wall_h_ = s.wall;
  tool_h_ = s.tool;
  base_h_.resize(p_.size());
  wall_h_.resize(p_.size());
  tool_h_.resize(p_.size());
  time_ = s.time_s;
  list_valid_ = false;
  forces_valid_ = !p_.fx.empty();  // the snapshot carries the forces of its last step
}

Snapshot Simulation::snapshot() const {
  Snapshot s;
  s.p = p_;
  s.density_kg_m3 = density_;
  for (const auto& e : pairs_)
    if (e.h.active) s.pairs.push_back(e);
  s.base = base_h_;
  s.wall = wall_h_;
  s.tool = tool_h_;
  s.time_s = time_;
  return s;
}

void Simulation::set_tool(double tip_z_m, double vz_m_s) {
  if (!tool_) throw std::logic_error("simulation has no tool");
  tool_->set_tip_z(tip_z_m);
  tool_vz_ = vz_m_s;
}

bool Simulation::moved_half_skin(std::size_t begin, std::size_t end) const {
  const double lim2 = 0.25 * cfg_.skin_m * cfg_.skin_m;
  for (std::size_t i = begin; i < end; ++i) {
    const double dx = p_.x[i] - x0_[i], dy = p_.y[i] - y0_[i], dz = p_.z[i] - z0_[i];
    if (fused::dot3(dx, dy, dz, dx, dy, dz) > lim2) return true;
  }
  return false;
}

// Linked cells over the particles' bounding box (cell_grid.hpp); each i collects its j > i
// within r_i + r_j + skin, sorted, so the list is ordered by (i, j). Histories of the old
// list are carried over by a merge (both sorted).
void Simulation::build_list() {
  const std::size_t n = p_.size();
  ++builds_;
  x0_ = p_.x; y0_ = p_.y; z0_ = p_.z;
  list_valid_ = true;
  pairs_tmp_.clear();
  pair_index_valid_ = false;
  if (n < 2) { pairs_.swap(pairs_tmp_); return; }
  const detail::CellGrid grid = detail::cell_grid_over(p_, cfg_.skin_m);
  std::vector<std::uint32_t> cell_of(n);
  fill_cells(grid, cell_of);
  if (pooled()) {
    // Each chunk of i collects into its own vector; joined in chunk order, the list is the
    // serial one.
    const std::size_t slots = pool_->chunks(n);
    slot_pairs_.resize(slots);
    slot_cand_.resize(slots);
    auto collect = [&](std::size_t slot, std::size_t b, std::size_t e) {
      auto& out = slot_pairs_[slot];
      out.clear();
      for (std::size_t i = b; i < e; ++i) collect_pairs_of(i, grid, cell_of[i], slot_cand_[slot], out);
    };
    for (auto& v : slot_pairs_) v.clear();
    pool_->for_slots(n, collect);
    for (const auto& v : slot_pairs_) pairs_tmp_.insert(pairs_tmp_.end(), v.begin(), v.end());
  } else {
    for (std::size_t i = 0; i < n; ++i) collect_pairs_of(i, grid, cell_of[i], cand_, pairs_tmp_);
  }
  carry_histories();
  pairs_.swap(pairs_tmp_);
  pair_index_valid_ = false;
}

// cell_start_ (offsets per cell) and cell_items_ (particle indices, by cell, ascending).
void Simulation::fill_cells(const detail::CellGrid& grid, std::vector<std::uint32_t>& cell_of) {
  const std::size_t n = p_.size(), ncell = grid.count();
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const long c = grid.of(p_.x[i], p_.y[i], p_.z[i]);
    cell_of[i] = static_cast<std::uint32_t>(c);
    ++cell_start_[c + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) cell_items_[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
}

// i's partners j > i within r_i + r_j + skin in the 27 cells around i's, appended to `out`
// in increasing j (`cand` is scratch).
void Simulation::collect_pairs_of(std::size_t i, const detail::CellGrid& grid, long c,
                                  std::vector<std::uint32_t>& cand, std::vector<PairEntry>& out) const {
  const long nx = grid.nx, ny = grid.ny, nz = grid.nz;
  const long cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
  const double skin = cfg_.skin_m;
  cand.clear();
  for (long dz = -1; dz <= 1; ++dz) {
    const long z = cz + dz;
    if (z < 0 || z >= nz) continue;
    for (long dy = -1; dy <= 1; ++dy) {
      const long y = cy + dy;
      if (y < 0 || y >= ny) continue;
      for (long dx = -1; dx <= 1; ++dx) {
        const long x = cx + dx;
        if (x < 0 || x >= nx) continue;
        const long cc = (z * ny + y) * nx + x;
        for (std::uint32_t k = cell_start_[cc]; k < cell_start_[cc + 1]; ++k) {
          const std::uint32_t j = cell_items_[k];
          if (j <= i) continue;
          const double ddx = p_.x[i] - p_.x[j], ddy = p_.y[i] - p_.y[j], ddz = p_.z[i] - p_.z[j];
          const double cut = p_.r[i] + p_.r[j] + skin;
          if (ddx * ddx + ddy * ddy + ddz * ddz < cut * cut) cand.push_back(j);
        }
      }
    }
  }
  std::sort(cand.begin(), cand.end());
  for (std::uint32_t j : cand) {
    PairEntry e;
    e.i = static_cast<std::uint32_t>(i);
    e.j = j;
    out.push_back(e);
  }
}

// The new list's pairs take their history from the old list (both sorted by (i, j)).
void Simulation::carry_histories() {
  std::size_t k = 0;
  for (auto& e : pairs_tmp_) {
    while (k < pairs_.size() && (pairs_[k].i < e.i || (pairs_[k].i == e.i && pairs_[k].j < e.j))) ++k;
    if (k < pairs_.size() && pairs_[k].i == e.i && pairs_[k].j == e.j) e.h = pairs_[k].h;
  }
}

void Simulation::compute_forces(double field_dt_s, bool kick_after) {
  bool kicked = false;
  if (pooled()) {
    kicked = threaded_forces(kick_after && !pore_);
  } else {
    clear_forces();
    std::visit([&](const auto& pp) { pair_forces(pp); }, law_pp_);
    std::visit([&](const auto& pc, const auto& pt) { surface_forces(pc, pt); }, law_pc_, law_pt_);
  }
  if (pore_) {
    const double tip = pore_tool_tip_z();
    pore_->advance(p_, tip, field_dt_s);
    tool_pore_fz_ = pore_->add_forces(p_, tip);
    tool_fz_ += tool_pore_fz_;
  }
  if (kick_after && !kicked) for_particles([this](std::size_t b, std::size_t e) { half_kick(b, e); });
}

void Simulation::start_pore_field(const PoreFieldConfig& cfg) {
  PoreField field(cfg, tool_ ? &*tool_ : nullptr);
  field.reset_reference(p_, pore_tool_tip_z());  // first: it sets the bed's solid fraction the stiffness depends on
  // The field's stiffness on one particle must leave the explicit step stable: velocity
  // Verlet is stable for ω dt < 2, and particle_stiffness_n_m is an upper bound (the
  // smallest node, the steepest slope); ω dt <= 1 is required.
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double omega_dt = std::sqrt(field.particle_stiffness_n_m(p_.r[i]) * p_.inv_m[i]) * cfg_.dt_s;
    if (omega_dt > 1.0) {
      char why[240];
      std::snprintf(why, sizeof why,
                    "parameter 'pore.storage_modulus_pa': %g Pa makes the pore field too stiff for the time step "
                    "(omega dt = %.2f > 1 on particle %zu); lower it or coarsen pore.cell_mm",
                    cfg.storage_modulus_pa, omega_dt, i);
      throw std::invalid_argument(why);
    }
  }
  pore_.emplace(std::move(field));
  tool_pore_fz_ = 0.0;
}

// Gravity only; the contacts add to it.
void Simulation::clear_forces() {
  const std::size_t n = p_.size();
  const double g = cfg_.gravity_m_s2;
  for (std::size_t i = 0; i < n; ++i) {
    p_.fx[i] = 0.0; p_.fy[i] = 0.0; p_.fz[i] = -g * p_.m[i];
    p_.tx[i] = p_.ty[i] = p_.tz[i] = 0.0;
  }
}

// Particle–particle contacts of the pair list; a separated pair drops its history.
template <class Model>
void Simulation::pair_forces(const Model& model) {
  double* __restrict fx = p_.fx.data();
  double* __restrict fy = p_.fy.data();
  double* __restrict fz = p_.fz.data();
  double* __restrict tx = p_.tx.data();
  double* __restrict ty = p_.ty.data();
  double* __restrict tz = p_.tz.data();
  detail::ContactInput c{};  // zeroed: every field used is set below (silences -Wmaybe-uninitialized)
  pair_family_constants(model, c);  // monodisperse beds (the default): the same for every contact
  const bool mono = uniform_;
  detail::PairForce f;
  for (auto& e : pairs_) {
    if (!pair_force(model, e, c, mono, f)) continue;
    const std::uint32_t i = e.i, j = e.j;
    fx[i] += f.fx; fy[i] += f.fy; fz[i] += f.fz;
    fx[j] -= f.fx; fy[j] -= f.fy; fz[j] -= f.fz;
    tx[i] += f.tix; ty[i] += f.tiy; tz[i] += f.tiz;
    tx[j] += f.tjx; ty[j] += f.tjy; tz[j] += f.tjz;
  }
}

// Base, wall and tool, particle by particle; the tool's axial reaction and contact count
// are summed on the way.
template <class ContainerModel, class ToolModel>
void Simulation::surface_forces(const ContainerModel& pc, const ToolModel& pt) {
  detail::ContactInput c, kpc, kpt;
  surface_family_constants(pc, pt, c, kpc, kpt);
  tool_fz_ = 0.0;
  std::size_t tool_contacts = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    double dfz = 0.0;
    if (surfaces_of(i, pc, pt, kpc, kpt, c, dfz)) {
      tool_fz_ -= dfz;  // reaction on the tool
      ++tool_contacts;
    }
  }
  tool_contacts_ = tool_contacts;
}

void Simulation::half_kick(std::size_t begin, std::size_t end) {
  const double h = 0.5 * cfg_.dt_s;
  for (std::size_t i = begin; i < end; ++i) {
    const double a = h * p_.inv_m[i], b = h * p_.inv_i[i];
    p_.vx[i] = fused::mul_add(a, p_.fx[i], p_.vx[i]); p_.vy[i] = fused::mul_add(a, p_.fy[i], p_.vy[i]);
    p_.vz[i] = fused::mul_add(a, p_.fz[i], p_.vz[i]);
    p_.wx[i] = fused::mul_add(b, p_.tx[i], p_.wx[i]); p_.wy[i] = fused::mul_add(b, p_.ty[i], p_.wy[i]);
    p_.wz[i] = fused::mul_add(b, p_.tz[i], p_.wz[i]);
  }
}

void Simulation::drift(std::size_t begin, std::size_t end) {
  const double dt = cfg_.dt_s;
  for (std::size_t i = begin; i < end; ++i) {
    p_.x[i] = fused::mul_add(dt, p_.vx[i], p_.x[i]); p_.y[i] = fused::mul_add(dt, p_.vy[i], p_.y[i]);
    p_.z[i] = fused::mul_add(dt, p_.vz[i], p_.z[i]);
  }
}

// f(begin, end) over the particles: on the pool's threads when there is one.
template <class F> void Simulation::for_particles(F&& f) {
  if (pooled()) pool_->for_ranges(p_.size(), f);
  else f(std::size_t{0}, p_.size());
}

// Velocity Verlet: half kick, drift, forces, half kick. With the pool, the list's check
// rides on the drift's pass and the last kick on the forces' (three calls a step).
void Simulation::step() {
  if (!forces_valid_) {  // first step after adding particles: forces of the start state
    build_list();
    compute_forces(0.0, false);
    forces_valid_ = true;
  }
  bool rebuild = !list_valid_;
  if (pooled()) {
    std::atomic<bool> moved{false};
    auto first_half = [&](std::size_t b, std::size_t e) {
      half_kick(b, e);
      drift(b, e);
      if (!rebuild && moved_half_skin(b, e)) moved.store(true, std::memory_order_relaxed);
    };
    pool_->for_ranges(p_.size(), first_half);
    rebuild = rebuild || moved.load(std::memory_order_relaxed);
  } else {
    half_kick(0, p_.size());
    drift(0, p_.size());
    rebuild = rebuild || moved_half_skin(0, p_.size());
  }
  if (rebuild) build_list();
  compute_forces(cfg_.dt_s, true);
  time_ += cfg_.dt_s;
  ++steps_;
}

void Simulation::sort_spatially() {
  const std::size_t n = p_.size();
  if (n < 2) return;
  double rmax = 0, xlo = p_.x[0], ylo = p_.y[0], zlo = p_.z[0];
  for (std::size_t i = 0; i < n; ++i) {
    rmax = std::max(rmax, p_.r[i]);
    xlo = std::min(xlo, p_.x[i]); ylo = std::min(ylo, p_.y[i]); zlo = std::min(zlo, p_.z[i]);
  }
  const double cell = 2.0 * rmax;
  auto key = [&](std::size_t i) {
    // Non-finite positions sort first (key 0) instead of reaching an integer conversion.
    auto c = [&](double v, double lo) {
      const double q = (v - lo) / cell;
      return q >= 0.0 && q < 1048575.0 ? static_cast<std::uint64_t>(q) : std::uint64_t{0};
    };
    return (c(p_.z[i], zlo) << 40) | (c(p_.y[i], ylo) << 20) | c(p_.x[i], xlo);
  };
  std::vector<std::uint32_t> order(n), rank(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
  for (std::size_t k = 0; k < n; ++k) rank[order[k]] = static_cast<std::uint32_t>(k);
  auto permute = [&](auto& v) {
    auto old = v;
    for (std::size_t k = 0; k < n; ++k) v[k] = old[order[k]];
  };
  for (auto* v : {&p_.x, &p_.y, &p_.z, &p_.vx, &p_.vy, &p_.vz, &p_.wx, &p_.wy, &p_.wz, &p_.fx, &p_.fy, &p_.fz,
                  &p_.tx, &p_.ty, &p_.tz, &p_.r, &p_.m, &p_.inv_m, &p_.inv_i})
    permute(*v);
  permute(base_h_);
  permute(wall_h_);
  permute(tool_h_);
  for (auto& e : pairs_) {
    std::uint32_t a = rank[e.i], b = rank[e.j];
    if (a > b) {  // the history is symmetric except the springs' directions (i relative to j)
      std::swap(a, b);
      e.h.shear.sx = -e.h.shear.sx; e.h.shear.sy = -e.h.shear.sy; e.h.shear.sz = -e.h.shear.sz;
      e.h.roll.mx = -e.h.roll.mx; e.h.roll.my = -e.h.roll.my; e.h.roll.mz = -e.h.roll.mz;
    }
    e.i = a;
    e.j = b;
  }
  std::sort(pairs_.begin(), pairs_.end(),
            [](const PairEntry& a, const PairEntry& b) { return a.i < b.i || (a.i == b.i && a.j < b.j); });
  list_valid_ = false;  // rebuilt (and histories merged) at the next step
}

double Simulation::kinetic_energy_j() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    e += 0.5 * p_.m[i] * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i]);
    e += 0.5 / p_.inv_i[i] * (p_.wx[i] * p_.wx[i] + p_.wy[i] * p_.wy[i] + p_.wz[i] * p_.wz[i]);
  }
  return e;
}

double Simulation::potential_energy_j() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) e += p_.m[i] * cfg_.gravity_m_s2 * p_.z[i];
  return e;
}

std::size_t Simulation::active_pair_contacts() const {
  std::size_t k = 0;
  for (const auto& e : pairs_) k += e.h.active ? 1 : 0;
  return k;
}

}  // namespace rig::sim
