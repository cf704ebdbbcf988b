#pragma once
// The public face of the DEM twin: settle a bed, replay a test method on it, many seeds in
// parallel. This is what `rig sim`, `rig replay` and `rig calibrate` call; the names here
// are stable (extend, do not rename).
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "rig/common/analysis.hpp"
#include "rig/common/curve.hpp"
#include "rig/common/method.hpp"
#include "rig/common/specimen.hpp"
#include "rig/sim/simulation.hpp"
#include "rig/sim/params.hpp"

namespace rig::sim {

struct Snapshot;  // rig/sim/state.hpp: particles and contact histories

// A progress report (about every ReplayParams::progress_interval_s of wall time).
struct Progress {
  std::uint64_t seed = 0;
  std::string stage;          // "settle", "penetration", "hold", "extraction", "done"
  double sim_time_s = 0.0;    // simulated time in the stage
  double fraction = 0.0;      // 0..1 of the stage (settling: of settle_max_s)
  double depth_mm = 0.0;      // tool tip below the contact point
  double force_n = 0.0;       // axial tool force, compression positive
  double wall_s = 0.0;        // wall time since the run started
};
using ProgressFn = std::function<void(const Progress&)>;

// A settled bed: reusable for several tool parameter sets (the calibration varies only
// TwinParams::particle_tool; the bed depends on soil, particle_particle, particle_container,
// bed and numerics).
struct Bed {
  std::uint64_t seed = 0;
  std::shared_ptr<const Snapshot> state;
  std::size_t particle_count = 0;
  double particle_radius_m = 0.0;          // mean radius
  double particle_density_kg_m3 = 0.0;     // tuned (Table 9)
  double particle_mass_kg = 0.0;           // mean particle mass (Table 9 prints it in "µg": kg)
  double height_mm = 0.0;                  // settled bed height (mean of surface probes)
  double target_height_mm = 0.0;           // the specimen's height
  double bulk_density_g_cm3 = 0.0;         // particle mass / (container area × height)
  double target_bulk_density_g_cm3 = 0.0;  // the specimen's dry bulk density
  double bulk_density_error_pct = 0.0;     // 100 (sim − target) / target
  double solid_fraction = 0.0;             // particle volume / (container area × height)
  double container_diameter_mm = 0.0;
  double container_height_mm = 0.0;
  double settle_time_s = 0.0;              // simulated settling time (last settle)
  double dt_s = 0.0;
  double wall_s = 0.0;                     // wall time spent settling
  std::string metadata_json;               // parameters, seed, build, figures above
};

// The result of one simulated trial.
struct TwinRun {
  common::Curve curve;           // decimated (common::decimate semantics: per-bucket min/max kept)
  common::TrialResults peaks;    // common::analyse(curve): the same code as for experiments
  std::string metadata_json;     // parameters, seed, build id, wall time, bed figures, dt, steps
  double wall_s = 0.0;
  std::uint64_t seed = 0;
  // Extras (added after the first commit).
  double dt_s = 0.0;
  std::uint64_t steps = 0;
  double contact_z_mm = 0.0;     // tool tip height at the surface contact, above the base
  Bed bed;                       // the bed it ran on (state shared, not copied)
  // The extraction as run (ReplayParams::extraction_window_mm, end_when_free_mm).
  double extraction_window_mm = 0.0;  // travel the extraction was to cover (the stroke, or the window)
  double extraction_end_mm = 0.0;     // travel when it ended
  bool ended_when_free = false;       // ended before that: no particle on the tool any more
  // With a pore field (TwinParams::pore): at the step where the recorded (averaged) force
  // was largest in the push-in, the water's part of it (N, averaged alike) and the bed's
  // volume-mean excess pore pressure (Pa). 0 without a field.
  double pore_force_at_compressive_peak_n = 0.0;
  double pore_pressure_at_compressive_peak_pa = 0.0;
  // The inertial number I = γ̇ d √(ρ/p) at each peak (γ̇: the tool's speed over the cone's
  // diameter; ρ the particles' density as run, scaled by numerics.density_scale; p the peak
  // force over the cone's projected area); 0 where the peak is 0.
  double inertial_number_compressive = 0.0;
  double inertial_number_adhesive = 0.0;
};

// Random insertion from `seed`, gravity settling, count and density tuned to the specimen
// (height, dry bulk density). Throws std::invalid_argument on bad parameters and
// std::runtime_error if the bed does not settle within bed.settle_max_s.
// `threads` (>= 1) spreads this one bed's loops over threads (Simulation::set_threads,
// which uses them from min_particles_per_thread a thread on): the bed is the same bit for
// bit at any count.
Bed settle_bed(const TwinParams& params, const common::Specimen& specimen, std::uint64_t seed,
               ProgressFn progress = {}, int threads = 1,
               std::size_t min_particles_per_thread = Simulation::kMinParticlesPerThread);

// Replay the method on a settled bed (which is not modified): surface contact, penetration,
// hold, extraction. `params` supplies everything; the bed supplies particles, their tuned
// density and contact histories. `threads` as for settle_bed: the same run at any count.
TwinRun run_on_bed(const Bed& bed, const TwinParams& params, const common::TestMethod& method,
                   ProgressFn progress = {}, int threads = 1,
                   std::size_t min_particles_per_thread = Simulation::kMinParticlesPerThread);

// The engine as the twin sets it up, for benchmarks and studies that time or inspect it
// without the protocol: the settled bed with the tool above it, at the bed's time step and
// with its state loaded; and the specimen's container with `count` particles inserted from
// `seed` as settle_bed inserts them, at the particles' Rayleigh step, before any settling.
Simulation bed_simulation(const Bed& bed, const TwinParams& params);
Simulation insertion_simulation(const TwinParams& params, const common::Specimen& specimen, int count,
                                std::uint64_t seed);

// settle_bed + run_on_bed.
TwinRun run_twin(const TwinParams& params, const common::TestMethod& method,
                 const common::Specimen& specimen, std::uint64_t seed, ProgressFn progress = {},
                 int threads = 1);

// The batches below use `threads` (<= 0: std::thread::hardware_concurrency()) as runs side
// by side, one thread each, and give what is left over to each run's own loops: 2 threads
// and 1 seed is one run on 2 threads, 2 threads and 4 seeds two runs at a time on one each.
// Results are in seed order and do not depend on the thread count.
int threads_per_run(std::size_t runs, int threads);

// One run per seed.
std::vector<TwinRun> run_seeds(const TwinParams& params, const common::TestMethod& method,
                               const common::Specimen& specimen,
                               std::span<const std::uint64_t> seeds, int threads,
                               ProgressFn progress = {});

// Settle one bed per seed in parallel, and replay several tool parameter sets on the same
// beds (calibration): result[k][s] is parameter set k on seed s.
std::vector<Bed> settle_beds(const TwinParams& params, const common::Specimen& specimen,
                             std::span<const std::uint64_t> seeds, int threads,
                             ProgressFn progress = {});
std::vector<TwinRun> run_on_beds(std::span<const Bed> beds, const TwinParams& params,
                                 const common::TestMethod& method, int threads,
                                 ProgressFn progress = {});

// A replay that did not complete (a particle left the container, a non-finite state): the
// seed and what happened.
struct FailedRun {
  std::uint64_t seed = 0;
  std::string error;
};
struct BedRuns {
  std::vector<TwinRun> runs;       // the completed runs, in bed order
  std::vector<FailedRun> failed;   // the others, in bed order
};
// run_on_beds that goes on when one bed's replay fails (std::runtime_error), so that one
// unstable bed does not end a calibration of ten; std::invalid_argument (parameters or a
// method the twin refuses, the same for every bed) still propagates.
BedRuns try_run_on_beds(std::span<const Bed> beds, const TwinParams& params, const common::TestMethod& method,
                        int threads, ProgressFn progress = {});

// CSV of a curve: t_s,displacement_mm,force_n,phase (RFC 4180 via rig/common/csv.hpp).
std::string curve_csv(const common::Curve& c);

}  // namespace rig::sim
