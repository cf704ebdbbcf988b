#pragma once
// The excess pore pressure of the specimen's water, on a coarse axisymmetric grid over the
// container: the bed-scale mechanism of the twin's rate behaviour (sim/README.md "Rate
// behaviour").
//
// A wet soil compressed faster than its water can drain carries part of the load in its
// pore water. Biot's consolidation (Biot 1941; Terzaghi 1943 in one dimension) with
// incompressible grains and a pore fluid of storage modulus M (water with occluded air;
// 1/M the mixture's storage per unit pressure):
//
//     ∂u/∂t = −M ε̇_v + c_v ∇²u,        c_v = k M / γ_w,
//
// u the excess pore pressure, ε̇_v the skeleton's volumetric strain rate (compression
// negative). The grid takes it from the solid volume in each node, deposited from the
// particles and from the tool with bilinear hat functions w_k in (r, z): a node's pressure
// rises by M ΔS_k / V_k (V_k = ∫ w_k dV) and drains by Darcy flow (the c_v term,
// conservative fluxes between nodes). A particle deposits its volume over the bed's solid
// fraction φ0 (its grains and their share of the pores: the skeleton's strain is Δφ/φ0;
// the advection of φ is left out, as the confined bed does not translate); the
// impermeable tool its own volume. The nodes sit at the cells' centres (r = (a + ½) h,
// z = (j + ½) h) and on the free surface: u = 0 there and above (drained); the wall
// (r = R) and the base (z = 0) are impermeable, as the steel container is.
//
// On the skeleton the pressure acts as −∇u per unit volume (buoyancy −φ∇u plus the drag of
// the seeping water −n∇u), so −(V_p/φ0) ∇u on a particle; on the tool −∮ u n dA = −V ∇u.
// ∇u comes from the same hat functions, so the work done on the field is exactly the energy
// it stores, Σ V_k u_k² / (2M), until drainage dissipates it (tests/sim/pore_field_test.cpp).
//
// The rate effect follows from the drainage number V = v d / c (Randolph & Hope 2004;
// d the cone's base diameter, v its speed, c = c_v K / (K + M) the bed's consolidation
// coefficient with K the skeleton's constrained modulus, which the coupling brings in):
// penetration far faster than the water drains (V ≫ 1) meets the undrained mixture; far
// slower (V ≪ 1) the skeleton alone. What that does in the twin's bed is measured in
// sim/README.md "Rate behaviour".
//
// The cells are coarse on purpose, about two particle diameters: the field is the
// mixture's, a continuum over several particles. On cells finer than a particle the
// field would resist the motion of single particles (its stiffness on one particle grows
// as h⁻⁵), which pore water does not: it drains around one grain at once.
//
// The pressure acts on each solid as −V ∇u (the buoyancy of an excess pressure field;
// over the tool this is −∮ u n dA), with ∇u taken from the same hat functions. So the work
// done on the field is exactly the energy it stores, Σ V_k u_k² / (2M), until drainage
// dissipates it (tests/sim/pore_field_test.cpp).
//
// The rate effect follows from the drainage number V = v d / c (Randolph & Hope 2004;
// d the cone's base diameter, v its speed, c = c_v K / (K + M) the bed's consolidation
// coefficient with K the skeleton's constrained modulus, which the coupling brings in):
// penetration far faster than the water drains (V ≫ 1) meets the undrained mixture; far
// slower (V ≪ 1) the skeleton alone. What that does in the twin's bed is measured in
// sim/README.md "Rate behaviour".
#include <cstddef>
#include <vector>

#include "rig/sim/geometry.hpp"
#include "rig/sim/state.hpp"

namespace rig::sim {

struct PoreFieldConfig {
  double storage_modulus_pa = 0.0;     // M > 0
  double consolidation_m2_s = 1e-4;    // c_v > 0
  double radius_m = 0.044;             // the container's inner radius (no-flow wall)
  double drained_level_m = 0.04;       // u = 0 at and above (the bed's free surface)
  double cell_m = 11e-3;               // target cell size (both directions)
};

class PoreField {
 public:
  // tool: the tool's solid (may be null: no tool). Throws std::invalid_argument on a
  // nonsensical configuration, naming the pore.* key.
  PoreField(const PoreFieldConfig& cfg, const ToolSurface* tool);

  // Take the solids' present volumes as the reference (no pressure change from them) and
  // the particles' solid fraction below the surface as φ0.
  void reset_reference(const Particles& p, double tool_tip_z_m);
  // One time step: the solids' volume changes since the last call raise the pressure,
  // then the water drains over dt.
  void advance(const Particles& p, double tool_tip_z_m, double dt_s);
  // Drainage alone over dt (explicit, sub-stepped below the stability limit).
  void drain(double dt_s);
  // Adds −V ∇u to the particles' forces; returns the axial force on the tool (+z: up).
  double add_forces(Particles& p, double tool_tip_z_m) const;

  // Radial nodes nr (cell centres); axial nodes nz + 1 (nz cell centres, then the drained
  // surface, j = nz).
  std::size_t radial_nodes() const { return nr_; }
  std::size_t axial_nodes() const { return nz_ + 1; }
  double dr_m() const { return dr_; }
  double dz_m() const { return dz_; }
  double pressure_pa(std::size_t a, std::size_t j) const { return u_[index(a, j)]; }
  double node_volume_m3(std::size_t a, std::size_t j) const { return vol_[index(a, j)]; }
  double node_z_m(std::size_t j) const { return zn_[j]; }
  // Sets u on every undrained node (tests: consolidation from a uniform excess pressure).
  void set_uniform_pressure(double u_pa);
  // Σ V_k u_k / M: the water volume the field holds back (m³); Σ V_k u_k² / (2M): its energy (J).
  double stored_volume_m3() const;
  double stored_energy_j() const;
  // Volume-weighted mean excess pressure over the undrained nodes, Pa.
  double mean_pressure_pa() const;
  // The tool's volume below the drained level at this tip height, as the field sees it;
  // and the part of it on the undrained nodes (what the surface node gets drains at once).
  double tool_volume_below_m3(double tool_tip_z_m) const;
  double tool_volume_held_m3(double tool_tip_z_m) const;
  // The largest stiffness the field gives one particle of radius r against a displacement
  // (N/m): the time-step check of Simulation::start_pore_field.
  double particle_stiffness_n_m(double radius_m) const;

 private:
  struct ToolRow {             // a slice of the tool at height h above the tip
    double h_m;
    std::vector<double> q_m3;  // Σ over the slice of V · w_a(r), per radial node a
  };
  // Where a coordinate falls between two nodes: w = 1 − t on node i, t on node i + 1; the
  // hat's slope 1/(x_{i+1} − x_i), 0 beyond the outermost nodes (the hats are flat there).
  struct Hat {
    std::size_t i;
    double t, inv_len;
  };
  static Hat locate(const std::vector<double>& nodes, double x);
  // Rows j < nz_ come first, so the undrained nodes are k < undrained_nodes().
  std::size_t index(std::size_t a, std::size_t j) const { return j * nr_ + a; }
  std::size_t undrained_nodes() const { return nr_ * nz_; }
  // The mixture volume a particle of radius r stands for (its grains over φ0).
  double mixture_volume_m3(double r) const;
  // Where particle i sits on the grid (its hats) and how far it is from the axis; false
  // when it is in the drained layer (no deposit, no force).
  struct ParticleHats {
    Hat a, j;
    double r_m;
  };
  bool hats_of(const Particles& p, std::size_t i, ParticleHats& out) const;
  // f(row, hat) for each slice of the tool below the drained surface (and above the base).
  template <class F> void for_tool_rows_below(double tool_tip_z_m, F&& f) const {
    for (const ToolRow& row : tool_rows_) {
      const double z = tool_tip_z_m + row.h_m;
      if (!(z < cfg_.drained_level_m)) break;  // slices go upwards
      if (z >= 0) f(row, locate(zn_, z));
    }
  }
  void deposit(const Particles& p, double tool_tip_z_m, std::vector<double>& s) const;

  PoreFieldConfig cfg_;
  std::size_t nr_ = 0, nz_ = 0;   // radial nodes; axial cells (node nz_ is the drained surface)
  double dr_ = 0, dz_ = 0;
  std::vector<double> rn_, zn_;   // node positions
  std::vector<double> vr_, vz_;   // node volume = vr_[a] · vz_[j] = ∫ w_a(r) w_j(z) dV
  std::vector<double> vol_;       // that product per node k
  // c_v times the conductance of the face from node k to its radial neighbour a + 1 (0 at
  // the wall) and to the node above (the drained row for j = nz_ − 1), m³/s.
  std::vector<double> g_radial_, g_axial_;
  std::vector<double> u_, s_prev_, s_now_, scratch_;
  std::vector<ToolRow> tool_rows_;
  double dt_stable_s_ = 0;
  double grain_weight_ = 1.0;     // 1/φ0 (1 with no particles at the reference)
};

}  // namespace rig::sim
