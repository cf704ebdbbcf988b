#include "rig/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <variant>

#include "cell_grid.hpp"
#include "contact_kernel.hpp"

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

bool Simulation::need_rebuild() const {
  if (!list_valid_) return true;
  const double lim2 = 0.25 * cfg_.skin_m * cfg_.skin_m;
  const std::size_t n = p_.size();
  for (std::size_t i = 0; i < n; ++i) {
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
  if (n < 2) { pairs_.swap(pairs_tmp_); return; }
  const detail::CellGrid grid = detail::cell_grid_over(p_, cfg_.skin_m);
  std::vector<std::uint32_t> cell_of(n);
  fill_cells(grid, cell_of);
  for (std::size_t i = 0; i < n; ++i) collect_pairs_of(i, grid, cell_of[i]);
  carry_histories();
  pairs_.swap(pairs_tmp_);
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

// i's partners j > i within r_i + r_j + skin in the 27 cells around i's, appended to
// pairs_tmp_ in increasing j.
void Simulation::collect_pairs_of(std::size_t i, const detail::CellGrid& grid, long c) {
  const long nx = grid.nx, ny = grid.ny, nz = grid.nz;
  const long cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
  const double skin = cfg_.skin_m;
  cand_.clear();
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
          if (ddx * ddx + ddy * ddy + ddz * ddz < cut * cut) cand_.push_back(j);
        }
      }
    }
  }
  std::sort(cand_.begin(), cand_.end());
  for (std::uint32_t j : cand_) {
    PairEntry e;
    e.i = static_cast<std::uint32_t>(i);
    e.j = j;
    pairs_tmp_.push_back(e);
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

void Simulation::compute_forces(double field_dt_s) {
  clear_forces();
  std::visit([&](const auto& pp) { pair_forces(pp); }, law_pp_);
  std::visit([&](const auto& pc, const auto& pt) { surface_forces(pc, pt); }, law_pc_, law_pt_);
  if (pore_) {
    const double tip = pore_tool_tip_z();
    pore_->advance(p_, tip, field_dt_s);
    tool_pore_fz_ = pore_->add_forces(p_, tip);
    tool_fz_ += tool_pore_fz_;
  }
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
  const std::size_t n = p_.size();
  double* __restrict fx = p_.fx.data();
  double* __restrict fy = p_.fy.data();
  double* __restrict fz = p_.fz.data();
  double* __restrict tx = p_.tx.data();
  double* __restrict ty = p_.ty.data();
  double* __restrict tz = p_.tz.data();
  const double *x = p_.x.data(), *y = p_.y.data(), *z = p_.z.data();
  const double *vx = p_.vx.data(), *vy = p_.vy.data(), *vz = p_.vz.data();
  const double *wx = p_.wx.data(), *wy = p_.wy.data(), *wz = p_.wz.data();
  const double* r = p_.r.data();
  detail::ContactInput c{};  // zeroed: every field used is set below (silences -Wmaybe-uninitialized)
  detail::ContactOutput o;
  c.dt = cfg_.dt_s;
  c.e_star = estar_pp_;
  c.g_star = gstar_pp_;
  // Monodisperse beds (the default): the pair constants are the same for every contact.
  const bool mono = uniform_;
  if (mono && n > 0) detail::pair_constants(c, model, 0.5 * r[0], 0.5 * p_.m[0]);
  for (auto& e : pairs_) {
    const std::uint32_t i = e.i, j = e.j;
    const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
    const double rs = r[i] + r[j];
    const double d2 = fused::dot3(dx, dy, dz, dx, dy, dz);
    if (d2 >= rs * rs) {  // separated: history dropped
      if (e.h.active) e.h.active = false;
      continue;
    }
    const double d = std::sqrt(d2);
    const double inv_d = 1.0 / d;
    c.nx = dx * inv_d; c.ny = dy * inv_d; c.nz = dz * inv_d;
    c.delta = rs - d;
    const double li = r[i] - 0.5 * c.delta, lj = r[j] - 0.5 * c.delta;
    // contact-point velocities: v + ω × l, with l = −li n for i, +lj n for j
    using fused::mul_add, fused::mul_sub_mul;
    const double ax = mul_sub_mul(wy[i], c.nz, wz[i], c.ny), ay = mul_sub_mul(wz[i], c.nx, wx[i], c.nz),
                 az = mul_sub_mul(wx[i], c.ny, wy[i], c.nx);  // ω_i × n
    const double bx = mul_sub_mul(wy[j], c.nz, wz[j], c.ny), by = mul_sub_mul(wz[j], c.nx, wx[j], c.nz),
                 bz = mul_sub_mul(wx[j], c.ny, wy[j], c.nx);  // ω_j × n
    c.vrx = mul_add(-lj, bx, mul_add(-li, ax, vx[i]) - vx[j]);
    c.vry = mul_add(-lj, by, mul_add(-li, ay, vy[i]) - vy[j]);
    c.vrz = mul_add(-lj, bz, mul_add(-li, az, vz[i]) - vz[j]);
    c.wrx = wx[i] - wx[j]; c.wry = wy[i] - wy[j]; c.wrz = wz[i] - wz[j];
    c.ri = r[i]; c.rj = r[j];
    if (!mono) detail::pair_constants(c, model, r[i] * r[j] / rs, p_.m[i] * p_.m[j] / (p_.m[i] + p_.m[j]));
    c.inv_ii = p_.inv_i[i]; c.inv_ij = p_.inv_i[j];
    detail::evaluate_contact(model, c, e.h, o);
    fx[i] += o.fx; fy[i] += o.fy; fz[i] += o.fz;
    fx[j] -= o.fx; fy[j] -= o.fy; fz[j] -= o.fz;
    // torque = l × Ft: i: (−li n) × Ft, j: (lj n) × (−Ft) = −lj n × Ft
    const double nxf = mul_sub_mul(c.ny, o.tfz, c.nz, o.tfy), nyf = mul_sub_mul(c.nz, o.tfx, c.nx, o.tfz),
                 nzf = mul_sub_mul(c.nx, o.tfy, c.ny, o.tfx);
    tx[i] += mul_add(-li, nxf, o.roll.mrx); ty[i] += mul_add(-li, nyf, o.roll.mry); tz[i] += mul_add(-li, nzf, o.roll.mrz);
    tx[j] += mul_add(-lj, nxf, o.roll.mjx); ty[j] += mul_add(-lj, nyf, o.roll.mjy); tz[j] += mul_add(-lj, nzf, o.roll.mjz);
  }
}

// One particle against a surface moving at (svx, svy, svz): R* = R, m* = m (constants `k`
// when the bed is monodisperse), E*, G* of soil and steel already in `c`.
template <class Model>
[[gnu::always_inline]] inline void Simulation::surface_contact(std::size_t i, const Model& model,
                                                               const detail::ContactInput& k, detail::ContactInput& c,
                                                               ContactHistory& h, double nx, double ny, double nz,
                                                               double delta, double svx, double svy, double svz) {
  const double* r = p_.r.data();
  const double *wx = p_.wx.data(), *wy = p_.wy.data(), *wz = p_.wz.data();
  c.nx = nx; c.ny = ny; c.nz = nz;
  c.delta = delta;
  const double li = r[i] - delta;
  using fused::mul_add, fused::mul_sub_mul;
  const double ax = mul_sub_mul(wy[i], nz, wz[i], ny), ay = mul_sub_mul(wz[i], nx, wx[i], nz),
               az = mul_sub_mul(wx[i], ny, wy[i], nx);
  c.vrx = mul_add(-li, ax, p_.vx[i]) - svx;
  c.vry = mul_add(-li, ay, p_.vy[i]) - svy;
  c.vrz = mul_add(-li, az, p_.vz[i]) - svz;
  c.wrx = wx[i]; c.wry = wy[i]; c.wrz = wz[i];
  c.ri = r[i];
  if (uniform_) {
    c.r_star = k.r_star; c.m_star = k.m_star; c.sqrt_r = k.sqrt_r; c.k1 = k.k1; c.kt0 = k.kt0;
    c.sqrt_mk1 = k.sqrt_mk1; c.sqrt_mkt0 = k.sqrt_mkt0;
  } else {
    detail::pair_constants(c, model, r[i], p_.m[i]);
  }
  c.inv_ii = p_.inv_i[i];
  detail::ContactOutput o;
  detail::evaluate_contact(model, c, h, o);
  p_.fx[i] += o.fx; p_.fy[i] += o.fy; p_.fz[i] += o.fz;
  const double nxf = mul_sub_mul(ny, o.tfz, nz, o.tfy), nyf = mul_sub_mul(nz, o.tfx, nx, o.tfz),
               nzf = mul_sub_mul(nx, o.tfy, ny, o.tfx);
  p_.tx[i] += mul_add(-li, nxf, o.roll.mrx); p_.ty[i] += mul_add(-li, nyf, o.roll.mry);
  p_.tz[i] += mul_add(-li, nzf, o.roll.mrz);
}

// Base, wall (family particle_container) and tool (particle_tool), particle by particle;
// the tool's axial reaction and contact count are summed on the way.
template <class ContainerModel, class ToolModel>
void Simulation::surface_forces(const ContainerModel& pc, const ToolModel& pt) {
  const std::size_t n = p_.size();
  const double *x = p_.x.data(), *y = p_.y.data(), *z = p_.z.data(), *r = p_.r.data();
  detail::ContactInput c{};  // zeroed: every field used is set below (silences -Wmaybe-uninitialized)
  c.dt = cfg_.dt_s;
  c.e_star = estar_pw_;
  c.g_star = gstar_pw_;
  c.rj = 0.0;
  c.inv_ij = 0.0;
  // Surface constants per family (R* = R, m* = m): cached for monodisperse beds.
  detail::ContactInput kpc = c, kpt = c;
  if (uniform_ && n > 0) {
    detail::pair_constants(kpc, pc, r[0], p_.m[0]);
    detail::pair_constants(kpt, pt, r[0], p_.m[0]);
  }
  const double rw = cfg_.wall_radius_m;
  tool_fz_ = 0.0;
  std::size_t tool_contacts = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (cfg_.base) {
      if (z[i] < r[i]) surface_contact(i, pc, kpc, c, base_h_[i], 0.0, 0.0, 1.0, r[i] - z[i], 0.0, 0.0, 0.0);
      else base_h_[i].active = false;
    }
    if (rw > 0.0) {
      const double rho2 = fused::mul_add(x[i], x[i], y[i] * y[i]);
      const double lim = rw - r[i];
      if (rho2 > lim * lim && rho2 > 0.0) {
        const double rho = std::sqrt(rho2);
        const double inv = 1.0 / rho;
        surface_contact(i, pc, kpc, c, wall_h_[i], -x[i] * inv, -y[i] * inv, 0.0, r[i] - (rw - rho), 0.0, 0.0, 0.0);
      } else {
        wall_h_[i].active = false;
      }
    }
    if (tool_) {
      bool touching = false;
      if (tool_->may_touch(x[i], y[i], z[i], r[i])) {
        const SurfacePoint s = tool_->closest(x[i], y[i], z[i]);
        if (s.dist_m < r[i]) {
          const double f0z = p_.fz[i];
          surface_contact(i, pt, kpt, c, tool_h_[i], s.nx, s.ny, s.nz, r[i] - s.dist_m, 0.0, 0.0, tool_vz_);
          tool_fz_ -= p_.fz[i] - f0z;  // reaction on the tool
          touching = true;
          ++tool_contacts;
        }
      }
      if (!touching) tool_h_[i].active = false;
    }
  }
  tool_contacts_ = tool_contacts;
}

void Simulation::step() {
  const std::size_t n = p_.size();
  const double dt = cfg_.dt_s, h = 0.5 * cfg_.dt_s;
  if (!forces_valid_) {  // first step after adding particles: forces of the start state
    build_list();
    compute_forces(0.0);
    forces_valid_ = true;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double a = h * p_.inv_m[i], b = h * p_.inv_i[i];
    p_.vx[i] = fused::mul_add(a, p_.fx[i], p_.vx[i]); p_.vy[i] = fused::mul_add(a, p_.fy[i], p_.vy[i]);
    p_.vz[i] = fused::mul_add(a, p_.fz[i], p_.vz[i]);
    p_.wx[i] = fused::mul_add(b, p_.tx[i], p_.wx[i]); p_.wy[i] = fused::mul_add(b, p_.ty[i], p_.wy[i]);
    p_.wz[i] = fused::mul_add(b, p_.tz[i], p_.wz[i]);
    p_.x[i] = fused::mul_add(dt, p_.vx[i], p_.x[i]); p_.y[i] = fused::mul_add(dt, p_.vy[i], p_.y[i]);
    p_.z[i] = fused::mul_add(dt, p_.vz[i], p_.z[i]);
  }
  if (need_rebuild()) build_list();
  compute_forces(dt);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = h * p_.inv_m[i], b = h * p_.inv_i[i];
    p_.vx[i] = fused::mul_add(a, p_.fx[i], p_.vx[i]); p_.vy[i] = fused::mul_add(a, p_.fy[i], p_.vy[i]);
    p_.vz[i] = fused::mul_add(a, p_.fz[i], p_.vz[i]);
    p_.wx[i] = fused::mul_add(b, p_.tx[i], p_.wx[i]); p_.wy[i] = fused::mul_add(b, p_.ty[i], p_.wy[i]);
    p_.wz[i] = fused::mul_add(b, p_.tz[i], p_.wz[i]);
  }
  time_ += dt;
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
