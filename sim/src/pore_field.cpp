#include "rig/sim/pore_field.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rig::sim {
namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kToolRowM = 0.25e-3;  // the tool's slices: far finer than the grid
constexpr int kToolRings = 64;         // radial sub-rings per slice
constexpr int kQuadrature = 4096;      // sub-intervals for the node volumes ∫ w dV

void require(bool ok, const char* key, const std::string& why) {
  if (!ok) throw std::invalid_argument(std::string("parameter '") + key + "': " + why);
}
}  // namespace

PoreField::Hat PoreField::locate(const std::vector<double>& x, double q) {
  if (!(q > x.front())) return {0, 0.0, 0.0};
  const std::size_t last = x.size() - 1;
  if (!(q < x[last])) return {last - 1, 1.0, 0.0};
  std::size_t i = std::min(last - 1, static_cast<std::size_t>((q - x.front()) / (x[1] - x[0])));
  while (i + 1 < last && q >= x[i + 1]) ++i;  // the last interval may be shorter
  while (i > 0 && q < x[i]) --i;
  const double len = x[i + 1] - x[i];
  return {i, (q - x[i]) / len, 1.0 / len};
}

PoreField::PoreField(const PoreFieldConfig& c, const ToolSurface* tool) : cfg_(c) {
  require(std::isfinite(c.storage_modulus_pa) && c.storage_modulus_pa > 0, "pore.storage_modulus_pa",
          "must be > 0 Pa for a pore-pressure field");
  require(std::isfinite(c.consolidation_m2_s) && c.consolidation_m2_s > 0, "pore.consolidation_m2_s",
          "must be > 0 m^2/s");
  require(std::isfinite(c.cell_m) && c.cell_m > 0, "pore.cell_mm", "must be > 0 mm");
  require(std::isfinite(c.radius_m) && c.radius_m > 0, "container.diameter_mm", "must be > 0 mm");
  require(std::isfinite(c.drained_level_m) && c.drained_level_m > 0, "bed height (the pore field's drained surface)",
          "must be > 0 mm");
  nr_ = std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(c.radius_m / c.cell_m)));
  nz_ = std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(c.drained_level_m / c.cell_m)));
  dr_ = c.radius_m / static_cast<double>(nr_);
  dz_ = c.drained_level_m / static_cast<double>(nz_);
  for (std::size_t a = 0; a < nr_; ++a) rn_.push_back((static_cast<double>(a) + 0.5) * dr_);
  for (std::size_t j = 0; j < nz_; ++j) zn_.push_back((static_cast<double>(j) + 0.5) * dz_);
  zn_.push_back(c.drained_level_m);
  // Node volumes ∫ w_k dV (midpoint rule); the hats are a partition of unity, so they sum
  // to the container's volume below the surface.
  vr_.assign(nr_, 0.0);
  vz_.assign(nz_ + 1, 0.0);
  for (int m = 0; m < kQuadrature; ++m) {
    const double r = (m + 0.5) * c.radius_m / kQuadrature, dv = 2.0 * kPi * r * c.radius_m / kQuadrature;
    const Hat h = locate(rn_, r);
    vr_[h.i] += (1 - h.t) * dv;
    vr_[h.i + 1] += h.t * dv;
    const double z = (m + 0.5) * c.drained_level_m / kQuadrature, dz = c.drained_level_m / kQuadrature;
    const Hat g = locate(zn_, z);
    vz_[g.i] += (1 - g.t) * dz;
    vz_[g.i + 1] += g.t * dz;
  }
  const std::size_t n = nr_ * (nz_ + 1);
  u_.assign(n, 0.0);
  s_prev_.assign(n, 0.0);
  s_now_.assign(n, 0.0);
  scratch_.assign(n, 0.0);
  vol_.assign(n, 0.0);
  g_radial_.assign(n, 0.0);
  g_axial_.assign(n, 0.0);
  for (std::size_t j = 0; j <= nz_; ++j)
    for (std::size_t a = 0; a < nr_; ++a) vol_[index(a, j)] = vr_[a] * vz_[j];
  // Conservative fluxes: a radial face halfway between two nodes, as tall as the node's hat
  // (vz); an axial face as wide as the ring's hat (vr).
  for (std::size_t j = 0; j < nz_; ++j)
    for (std::size_t a = 0; a < nr_; ++a) {
      const std::size_t k = index(a, j);
      if (a + 1 < nr_) g_radial_[k] = c.consolidation_m2_s * 2 * kPi * static_cast<double>(a + 1) * dr_ * vz_[j] / dr_;
      g_axial_[k] = c.consolidation_m2_s * vr_[a] / (zn_[j + 1] - zn_[j]);
    }
  // Explicit drainage is stable while dt · 2 Σ(conductances) / V <= 1 at every node
  // (Gershgorin bound of the conservative flux operator); 0.9 of it is used.
  double rate_max = 0;
  for (std::size_t j = 0; j < nz_; ++j)
    for (std::size_t a = 0; a < nr_; ++a) {
      const std::size_t k = index(a, j);
      double g = g_radial_[k] + g_axial_[k];
      if (a > 0) g += g_radial_[k - 1];
      if (j > 0) g += g_axial_[index(a, j - 1)];
      rate_max = std::max(rate_max, 2.0 * g / vol_[k]);
    }
  dt_stable_s_ = 0.9 / rate_max;

  if (tool) {
    // The tool's solid as horizontal slices; per slice and radial node, ∫ w_a(r) 2πr dr dz
    // over the slice's disc (rig/sim/geometry.hpp: a cone of base radius Rb and height Hc,
    // then the cylinder).
    const double rb = tool->base_radius_m(), hc = tool->cone_height_m(), top = tool->total_height_m();
    const std::size_t rows = static_cast<std::size_t>(std::ceil(top / kToolRowM));
    for (std::size_t i = 0; i < rows; ++i) {
      const double h = (static_cast<double>(i) + 0.5) * kToolRowM;
      const double rho = h < hc ? rb * h / hc : rb;
      ToolRow row{h, std::vector<double>(nr_, 0.0)};
      const double dring = rho / kToolRings;
      for (int m = 0; m < kToolRings; ++m) {
        const double r = (m + 0.5) * dring;
        const double vol = 2.0 * kPi * r * dring * kToolRowM;
        const Hat w = locate(rn_, r);
        row.q_m3[w.i] += (1.0 - w.t) * vol;
        row.q_m3[w.i + 1] += w.t * vol;
      }
      tool_rows_.push_back(std::move(row));
    }
  }
}

double PoreField::mixture_volume_m3(double r) const { return grain_weight_ * 4.0 / 3.0 * kPi * r * r * r; }

bool PoreField::hats_of(const Particles& p, std::size_t i, ParticleHats& out) const {
  if (!(p.z[i] < cfg_.drained_level_m)) return false;  // in the drained layer
  out.r_m = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i]);
  out.a = locate(rn_, out.r_m);
  out.j = locate(zn_, p.z[i]);
  return true;
}

void PoreField::deposit(const Particles& p, double tip_z, std::vector<double>& s) const {
  std::fill(s.begin(), s.end(), 0.0);
  ParticleHats h;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!hats_of(p, i, h)) continue;
    const double v = mixture_volume_m3(p.r[i]);
    const Hat &a = h.a, &j = h.j;
    s[index(a.i, j.i)] += v * (1 - a.t) * (1 - j.t);
    s[index(a.i + 1, j.i)] += v * a.t * (1 - j.t);
    s[index(a.i, j.i + 1)] += v * (1 - a.t) * j.t;
    s[index(a.i + 1, j.i + 1)] += v * a.t * j.t;
  }
  for_tool_rows_below(tip_z, [&](const ToolRow& row, const Hat& j) {
    for (std::size_t a = 0; a < nr_; ++a) {
      s[index(a, j.i)] += row.q_m3[a] * (1 - j.t);
      s[index(a, j.i + 1)] += row.q_m3[a] * j.t;
    }
  });
}

void PoreField::reset_reference(const Particles& p, double tip_z) {
  // The bed's solid fraction below the surface: a particle stands for its grains and
  // their share of the pores (Biot: the skeleton's strain is Δφ / φ0).
  double v = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.z[i] < cfg_.drained_level_m) v += 4.0 / 3.0 * kPi * p.r[i] * p.r[i] * p.r[i];
  const double phi = v / (kPi * cfg_.radius_m * cfg_.radius_m * cfg_.drained_level_m);
  grain_weight_ = phi > 0.05 ? 1.0 / std::min(phi, 1.0) : 1.0;
  deposit(p, tip_z, s_prev_);
}

void PoreField::advance(const Particles& p, double tip_z, double dt_s) {
  deposit(p, tip_z, s_now_);
  const double m = cfg_.storage_modulus_pa;
  for (std::size_t k = 0; k < undrained_nodes(); ++k) u_[k] += m * (s_now_[k] - s_prev_[k]) / vol_[k];
  s_prev_.swap(s_now_);
  drain(dt_s);
}

void PoreField::drain(double dt_s) {
  if (!(dt_s > 0)) return;
  const int sub = std::max(1, static_cast<int>(std::ceil(dt_s / dt_stable_s_)));
  const double h = dt_s / sub;
  for (int s = 0; s < sub; ++s) {
    std::fill(scratch_.begin(), scratch_.end(), 0.0);  // net inflow per node, m³·Pa/s
    for (std::size_t k = 0; k < undrained_nodes(); ++k) {
      if (g_radial_[k] > 0) {
        const double f = g_radial_[k] * (u_[k + 1] - u_[k]);
        scratch_[k] += f;
        scratch_[k + 1] -= f;
      }
      const double f = g_axial_[k] * (u_[k + nr_] - u_[k]);
      scratch_[k] += f;
      scratch_[k + nr_] -= f;
    }
    for (std::size_t k = 0; k < undrained_nodes(); ++k) u_[k] += h * scratch_[k] / vol_[k];
  }
}

double PoreField::add_forces(Particles& p, double tip_z) const {
  ParticleHats h;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!hats_of(p, i, h)) continue;
    const double v = mixture_volume_m3(p.r[i]), r = h.r_m;
    const Hat &a = h.a, &j = h.j;
    const double u00 = u_[index(a.i, j.i)], u10 = u_[index(a.i + 1, j.i)];
    const double u01 = u_[index(a.i, j.i + 1)], u11 = u_[index(a.i + 1, j.i + 1)];
    const double dudr = ((u10 - u00) * (1 - j.t) + (u11 - u01) * j.t) * a.inv_len;
    const double dudz = ((u01 - u00) * (1 - a.t) + (u11 - u10) * a.t) * j.inv_len;
    if (r > 0) {
      p.fx[i] -= v * dudr * p.x[i] / r;
      p.fy[i] -= v * dudr * p.y[i] / r;
    }
    p.fz[i] -= v * dudz;
  }
  double fz = 0;  // radial parts cancel over the axisymmetric tool
  for_tool_rows_below(tip_z, [&](const ToolRow& row, const Hat& j) {
    for (std::size_t a = 0; a < nr_; ++a)
      fz -= row.q_m3[a] * (u_[index(a, j.i + 1)] - u_[index(a, j.i)]) * j.inv_len;
  });
  return fz;
}

void PoreField::set_uniform_pressure(double u_pa) {
  std::fill(u_.begin(), u_.begin() + static_cast<std::ptrdiff_t>(undrained_nodes()), u_pa);
}

double PoreField::stored_volume_m3() const {
  double s = 0;
  for (std::size_t k = 0; k < undrained_nodes(); ++k) s += vol_[k] * u_[k];
  return s / cfg_.storage_modulus_pa;
}

double PoreField::stored_energy_j() const {
  double s = 0;
  for (std::size_t k = 0; k < undrained_nodes(); ++k) s += vol_[k] * u_[k] * u_[k];
  return s / (2.0 * cfg_.storage_modulus_pa);
}

double PoreField::mean_pressure_pa() const {
  double s = 0, v = 0;
  for (std::size_t k = 0; k < undrained_nodes(); ++k) {
    s += vol_[k] * u_[k];
    v += vol_[k];
  }
  return s / v;
}

double PoreField::tool_volume_below_m3(double tip_z) const {
  double v = 0;
  for_tool_rows_below(tip_z, [&](const ToolRow& row, const Hat&) {
    for (double q : row.q_m3) v += q;
  });
  return v;
}

double PoreField::tool_volume_held_m3(double tip_z) const {
  double v = 0;
  for_tool_rows_below(tip_z, [&](const ToolRow& row, const Hat& j) {
    const double held = (1 - j.t) + (j.i + 1 < nz_ ? j.t : 0.0);  // the surface node drains at once
    for (double q : row.q_m3) v += q * held;
  });
  return v;
}

double PoreField::particle_stiffness_n_m(double radius_m) const {
  // A displacement dx moves V_p dx / h of solid between the (at most four) nodes under the
  // particle; the smallest node reacts the most, and the top cell's half-length slope is
  // the steepest.
  const double v = mixture_volume_m3(radius_m);
  const double v_min = *std::min_element(vol_.begin(), vol_.begin() + static_cast<std::ptrdiff_t>(undrained_nodes()));
  const double hz = zn_[nz_] - zn_[nz_ - 1];
  return 4.0 * cfg_.storage_modulus_pa * v * v * (1.0 / (dr_ * dr_) + 1.0 / (hz * hz)) / v_min;
}

}  // namespace rig::sim
