#pragma once
// The DEM engine: spheres, a Verlet neighbour list built with linked cells (skin, rebuilt
// when a particle has moved half the skin), per-contact history kept in a flat pair list
// that survives rebuilds, the container's base and wall and the tool as analytic
// surfaces, velocity-Verlet integration. One thread by default (seeds run in parallel);
// set_threads spreads one run's loops over several, with the same result bit for bit.
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "rig/sim/contact_laws.hpp"
#include "rig/sim/geometry.hpp"
#include "rig/sim/params.hpp"
#include "rig/sim/pore_field.hpp"
#include "rig/sim/state.hpp"

namespace rig::sim {

namespace detail {
struct ContactInput;  // contact_kernel.hpp
struct CellGrid;      // cell_grid.hpp
struct PairForce;     // simulation_kernels.hpp
class StepPool;       // step_pool.hpp
}

struct SimConfig {
  Material soil, steel;
  ContactParams particle_particle, particle_container, particle_tool;
  double dt_s = 1e-5;
  double gravity_m_s2 = 9.80665;
  double skin_m = 0.5e-3;
  bool base = true;                 // flat base at z = 0
  double wall_radius_m = 0.0;       // > 0: inner cylinder wall about the z axis
  std::optional<common::ConeGeometry> tool;  // the tool, if any
};

class Simulation {
 public:
  explicit Simulation(const SimConfig& cfg);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  // Threads for this run's loops (>= 1; 1, the default, is the plain serial code). The
  // contacts are evaluated in parallel into a buffer and each particle then sums its own in
  // pair-list order, the order of the serial loop, so every bit of the state is the same at
  // any count (tests/sim/golden_test.cpp runs the stored curves on more threads).
  // The threads are used only while the bed has min_particles_per_thread per thread. On
  // this 2-core machine no bed of the presets gains: the paper's 273 particles ran 0.53x as
  // fast on 2 threads (a 20 µs step does not pay for the hand-offs), the fine bed's 2,022 ran
  // its penetration 1.17x as fast but a whole replay 0.63x (sim/README.md "Threads within a
  // run"). So the rule keeps runs of up to 5,000 particles a thread serial.
  static constexpr std::size_t kMinParticlesPerThread = 5000;
  void set_threads(int threads, std::size_t min_particles_per_thread = kMinParticlesPerThread);
  // The threads the loops use now (1 below the particle count above).
  int threads() const;

  // Particles: density applies to all (the bed's tuned density).
  void set_density(double rho_kg_m3);
  std::size_t add_particle(double x, double y, double z, double r, double vx = 0, double vy = 0,
                           double vz = 0);
  void load(const Snapshot& s);
  Snapshot snapshot() const;

  // Tool kinematics: tip height and vertical velocity (m, m/s), set before each step.
  void set_tool(double tip_z_m, double vz_m_s);
  const ToolSurface* tool() const { return tool_ ? &*tool_ : nullptr; }

  // Renumber the particles in linked-cell order (memory locality for large beds); contact
  // histories follow their particles.
  void sort_spatially();

  void step();
  void run(std::uint64_t steps) { for (std::uint64_t k = 0; k < steps; ++k) step(); }

  // The excess pore pressure field (rig/sim/pore_field.hpp), from the present state on:
  // the solids' present volumes are its reference. Throws std::invalid_argument when its
  // stiffness on a particle would make this time step unstable (naming the key).
  void start_pore_field(const PoreFieldConfig& cfg);
  const PoreField* pore_field() const { return pore_ ? &*pore_ : nullptr; }

  // Axial force the soil exerts on the tool at the last step (+z = soil pushing it up):
  // the particles' contacts plus the pore pressure on its surface.
  double tool_force_z() const { return tool_fz_; }
  // The pore pressure's part of it (0 without a pore field).
  double tool_pore_force_z() const { return tool_pore_fz_; }
  // Particles overlapping the tool at the last step (0: the tool force is exactly zero).
  std::size_t tool_contacts() const { return tool_contacts_; }
  double time_s() const { return time_; }
  double dt_s() const { return cfg_.dt_s; }
  std::uint64_t steps() const { return steps_; }
  std::uint64_t list_builds() const { return builds_; }
  double kinetic_energy_j() const;      // translational + rotational
  double potential_energy_j() const;    // gravity (z = 0 reference)
  std::size_t active_pair_contacts() const;

  Particles& particles() { return p_; }
  const Particles& particles() const { return p_; }
  const std::vector<PairEntry>& pairs() const { return pairs_; }
  const SimConfig& config() const { return cfg_; }
  double density() const { return density_; }
  void set_gravity(double g) { cfg_.gravity_m_s2 = g; }
  // The soil's shear modulus times `factor` on every contact with a soil side (E* and G* of
  // the particle–particle, –container and –tool families), from the next step on; 1 restores
  // the configured soil (RateParams: the rate law's stiffening in the penetration). The time
  // step is the caller's: a factor above 1 needs a step shortened by its square root.
  void set_soil_stiffness_factor(double factor);
  double soil_stiffness_factor() const { return soil_factor_; }

 private:
  void build_list();
  void fill_cells(const detail::CellGrid& grid, std::vector<std::uint32_t>& cell_of);
  void collect_pairs_of(std::size_t i, const detail::CellGrid& grid, long cell, std::vector<std::uint32_t>& cand,
                        std::vector<PairEntry>& out) const;
  void carry_histories();
  bool moved_half_skin(std::size_t begin, std::size_t end) const;
  void half_kick(std::size_t begin, std::size_t end);
  void drift(std::size_t begin, std::size_t end);
  template <class F> void for_particles(F&& f);
  // Gravity plus every contact's force and torque, and the pore pressure's; one step's
  // force evaluation (the pore field advances by field_dt_s).
  // kick_after: and the step's last half kick (simulation.cpp's step).
  void compute_forces(double field_dt_s, bool kick_after);
  void clear_forces();
  template <class Model> void pair_forces(const Model& model);
  template <class ContainerModel, class ToolModel> void surface_forces(const ContainerModel& pc, const ToolModel& pt);
  // simulation_kernels.hpp: one pair's force and torques (false: separated, history
  // dropped); one particle's base, wall and tool contacts (true: it touches the tool, whose
  // reaction gains −dfz_tool).
  template <class Model>
  bool pair_force(const Model& model, PairEntry& e, detail::ContactInput& c, bool mono, detail::PairForce& f);
  template <class Model> void pair_family_constants(const Model& model, detail::ContactInput& c) const;
  template <class ContainerModel, class ToolModel>
  void surface_family_constants(const ContainerModel& pc, const ToolModel& pt, detail::ContactInput& c,
                                detail::ContactInput& kpc, detail::ContactInput& kpt) const;
  template <class ContainerModel, class ToolModel>
  bool surfaces_of(std::size_t i, const ContainerModel& pc, const ToolModel& pt, const detail::ContactInput& kpc,
                   const detail::ContactInput& kpt, detail::ContactInput& c, double& dfz_tool);
  template <class Model>
  void surface_contact(std::size_t i, const Model& model, const detail::ContactInput& k, detail::ContactInput& c,
                       ContactHistory& h, double nx, double ny, double nz, double delta, double svx, double svy,
                       double svz);
  // simulation_threads.cpp: the same forces with the pool (set_threads > 1).
  // kick: each particle's half kick right after its force (no pore field); returns kick.
  bool threaded_forces(bool kick);
  template <class PP, class PC, class PT> void threaded_forces(const PP& pp, const PC& pc, const PT& pt, bool kick);
  void build_pair_index();
  void recompute_mass(std::size_t i);
  // The tip height the pore field sees: above everything when there is no tool.
  double pore_tool_tip_z() const { return tool_ ? tool_->tip_z() : std::numeric_limits<double>::infinity(); }
  void update_uniform();

  SimConfig cfg_;
  ContactLaw law_pp_, law_pc_, law_pt_;
  double estar_pp_, gstar_pp_, estar_pw_, gstar_pw_;
  double soil_factor_ = 1.0;
  Particles p_;
  double density_ = 2700.0;
  std::vector<PairEntry> pairs_, pairs_tmp_;
  std::vector<ContactHistory> base_h_, wall_h_, tool_h_;
  std::vector<double> x0_, y0_, z0_;
  std::vector<std::uint32_t> cell_start_, cell_items_, cand_;
  std::optional<ToolSurface> tool_;
  std::optional<PoreField> pore_;
  double tool_vz_ = 0.0, tool_fz_ = 0.0, tool_pore_fz_ = 0.0;
  std::size_t tool_contacts_ = 0;
  double time_ = 0.0;
  std::uint64_t steps_ = 0, builds_ = 0;
  bool list_valid_ = false;
  bool forces_valid_ = false;
  bool uniform_ = true;  // all radii and masses equal: per-family contact constants
  // Threads (set_threads > 1): the pool, each pair's result, and per particle its pairs in
  // list order (k << 1 | 1 where it is the pair's j), rebuilt with the list.
  std::unique_ptr<detail::StepPool> pool_;
  std::size_t pool_min_particles_ = 0;
  bool pooled() const { return pool_ && p_.size() >= pool_min_particles_; }
  std::vector<detail::PairForce> pair_out_;
  std::vector<std::uint8_t> pair_touching_, tool_touching_;
  std::vector<double> tool_dfz_;
  std::vector<std::uint32_t> pair_index_start_, pair_index_;
  std::vector<std::vector<PairEntry>> slot_pairs_;  // the list's build, per range
  std::vector<std::vector<std::uint32_t>> slot_cand_;
  bool pair_index_valid_ = false;
};

}  // namespace rig::sim
