// Protocol replay (paper §2.6): the tool follows common::MotionProfile — the same protocol
// object the daemon runs — from the surface contact point; the axial force is recorded at
// every step and decimated on the fly.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <filesystem>
#include <limits>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "bed_internal.hpp"
#include "curve_recorder.hpp"
#include "rig/common/build_info.hpp"
#include "rig/common/csv.hpp"
#include "rig/common/motion.hpp"
#include "rig/sim/state.hpp"
#include "rig/sim/twin.hpp"
#include "rig/sim/vtk.hpp"

namespace rig::sim {

namespace {
using json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

// Bed-defining parameters must match between the bed and the replay (only the tool, the
// replay and the time step may differ): warn, do not refuse (a user may explore).
void check_bed_params(const Bed& bed, const TwinParams& p) {
  try {
    const json b = json::parse(bed.metadata_json).at("params");
    const json q = json::parse(p.to_json());
    for (const char* k : {"soil", "particle_particle", "particle_container", "bed"})
      if (b.at(k) != q.at(k))
        spdlog::warn("twin: replay parameters '{}' differ from those the bed (seed {}) was settled with", k, bed.seed);
  } catch (const std::exception&) {
  }
}

// The extraction as replayed: at the method's speed times replay.extraction_speedup, from
// the full depth back to the contact point, or only over the first
// replay.extraction_window_mm of travel when that is set.
struct ExtractionPlan {
  double stroke_mm = 0, window_mm = 0, v_mm_s = 0;
  double t_hold_end_s = 0, t_end_s = 0;
  common::MotionPoint at(double t, const common::MotionProfile& profile) const {
    if (t < t_hold_end_s) return profile.at(t);
    if (t >= t_end_s) return {stroke_mm - window_mm, 0.0, common::Phase::done};
    return {stroke_mm - v_mm_s * (t - t_hold_end_s), -v_mm_s, common::Phase::extraction};
  }
};

ExtractionPlan plan_extraction(const common::TestMethod& m, const common::MotionProfile& profile,
                               const ReplayParams& r) {
  ExtractionPlan e;
  e.stroke_mm = m.penetration_depth_mm;
  e.window_mm = r.extraction_window_mm > 0 ? std::min(r.extraction_window_mm, e.stroke_mm) : e.stroke_mm;
  e.v_mm_s = m.extraction_speed_mm_min / 60.0 * r.extraction_speedup;
  e.t_hold_end_s = profile.hold_end_s();
  e.t_end_s = e.t_hold_end_s + e.window_mm / e.v_mm_s;
  return e;
}
// Surface contact: the tool lowered along the axis first touches a particle here (tip z, m).
double first_touch_tip_z(const Simulation& sim) {
  const ToolSurface& tool = *sim.tool();
  const auto& P = sim.particles();
  double z_contact = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < P.size(); ++i)
    z_contact = std::max(z_contact, tool.first_touch_tip_z(P.x[i], P.y[i], P.z[i], P.r[i]));
  if (!std::isfinite(z_contact)) throw std::runtime_error("no particle under the tool: empty bed?");
  return z_contact;
}

// The tool's motion from the approach (t < 0) through the extraction plan.
struct ToolPath {
  const common::MotionProfile& profile;
  const ExtractionPlan& plan;
  double v_pen_mm_s = 0, t_start_s = 0;
  common::MotionPoint at(double t) const {
    if (t < 0) return common::MotionPoint{v_pen_mm_s * t, v_pen_mm_s, common::Phase::approach};
    return plan.at(t, profile);
  }
};

// Decimation buckets per phase: 45 % of the points to penetration, 10 % to the hold, 45 %
// to extraction.
struct PhaseBuckets {
  std::uint64_t penetration = 1, hold = 1, extraction = 1;
  PhaseBuckets(const ToolPath& path, double dt, std::size_t max_points) {
    auto bucket_for = [&](double duration_s, double share) {
      const double pts = std::max(2.0, share * static_cast<double>(max_points) / 2.0);
      return static_cast<std::uint64_t>(std::ceil(duration_s / dt / pts));
    };
    const auto& pr = path.profile;
    penetration = bucket_for(pr.penetration_end_s() - path.t_start_s, 0.45);
    hold = bucket_for(std::max(dt, pr.hold_end_s() - pr.penetration_end_s()), 0.10);
    extraction = bucket_for(path.plan.t_end_s - pr.hold_end_s(), 0.45);
  }
  std::uint64_t of(common::Phase p) const {
    return p == common::Phase::penetration ? penetration : p == common::Phase::hold ? hold : extraction;
  }
};

// Boxcar mean of the axial force over replay.force_average_s (the indicator's averaging).
class BoxcarMean {
 public:
  explicit BoxcarMean(std::size_t window) : ring_(window, 0.0) {}
  std::size_t window() const { return ring_.size(); }
  double push(double f) {
    const std::size_t window = ring_.size();
    sum_ += f - ring_[pos_];
    ring_[pos_] = f;
    pos_ = (pos_ + 1) % window;
    fill_ = std::min(fill_ + 1, window);
    if (pos_ == 0) {  // re-sum once per window: no drift of the running sum
      sum_ = 0.0;
      for (double v : ring_) sum_ += v;
    }
    return sum_ / static_cast<double>(fill_);
  }

 private:
  std::vector<double> ring_;
  std::size_t pos_ = 0, fill_ = 0;
  double sum_ = 0.0;
};

// VTK frames every replay.vtk_interval_s of simulated time (when asked for).
class VtkFrames {
 public:
  VtkFrames(const TwinParams& params, const detail::Geometry& g, double t_start) : p_(params.replay), cone_(params.cone),
                                                                                   next_(t_start) {
    on_ = p_.vtk_interval_s > 0 && !p_.vtk_dir.empty();
    if (!on_) return;
    std::filesystem::create_directories(p_.vtk_dir);
    write_vtk_container(p_.vtk_dir + "/container.vtk", g.diameter_mm * 0.5e-3, g.height_mm * 1e-3);
  }
  void maybe_write(double t, const Simulation& sim) {
    if (!on_ || t < next_) return;
    char name[64];
    std::snprintf(name, sizeof name, "%06d", frame_++);
    write_vtk_particles(p_.vtk_dir + "/particles_" + name + ".vtk", sim);
    write_vtk_tool(p_.vtk_dir + "/tool_" + name + ".vtk", *sim.tool(), cone_);
    next_ = t + p_.vtk_interval_s;
  }

 private:
  const ReplayParams& p_;
  const common::ConeGeometry& cone_;
  bool on_ = false;
  int frame_ = 0;
  double next_;
};

// Early end (replay.end_when_free_mm): extraction travel at the last step with a particle
// on the tool, and steps since then (the force average must have emptied too).
struct FreeToolWatch {
  double end_when_free_mm = 0, stroke_mm = 0;
  std::size_t window = 1;
  double last_touch_travel_mm = 0.0, travel_mm = 0.0;
  std::uint64_t free_steps = 0;
  // After an extraction step: true when the run may end here.
  // touched: anything acted on the tool at this step (a particle, or the pore pressure).
  bool done(double depth_mm, bool touched) {
    travel_mm = stroke_mm - depth_mm;
    if (touched) {
      last_touch_travel_mm = travel_mm;
      free_steps = 0;
    } else {
      ++free_steps;
    }
    return end_when_free_mm > 0 && free_steps > window && travel_mm - last_touch_travel_mm >= end_when_free_mm;
  }
};

// Progress reports about every replay.progress_interval_s of wall time.
class ProgressReporter {
 public:
  ProgressReporter(const ProgressFn& fn, std::uint64_t seed, double interval_s, Clock::time_point t0)
      : fn_(fn), seed_(seed), interval_s_(interval_s), t0_(t0), last_(t0) {}
  void step(std::uint64_t k, std::uint64_t total, double t, const common::MotionPoint& mp, double f) {
    if (!fn_ || (k & 1023) != 0) return;
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_).count() < interval_s_) return;
    last_ = now;
    Progress pr;
    pr.seed = seed_;
    pr.stage = std::string(common::to_string(mp.phase));
    pr.sim_time_s = t;
    pr.fraction = static_cast<double>(k) / static_cast<double>(total);
    pr.depth_mm = mp.depth_mm;
    pr.force_n = f;
    pr.wall_s = std::chrono::duration<double>(now - t0_).count();
    fn_(pr);
  }

 private:
  const ProgressFn& fn_;
  std::uint64_t seed_;
  double interval_s_;
  Clock::time_point t0_, last_;
};

// No particle may leave the container: the run is unphysical if one did (an unstable
// contact or a tunnelling particle), and its forces are not to be used.
void check_contained(const Particles& P, double rc, std::uint64_t seed) {
  for (std::size_t i = 0; i < P.size(); ++i) {
    const double rho = std::hypot(P.x[i], P.y[i]);
    const bool finite = std::isfinite(P.x[i]) && std::isfinite(P.y[i]) && std::isfinite(P.z[i]);
    if (finite && P.z[i] >= -P.r[i] && rho <= rc + P.r[i]) continue;
    char where[200];
    std::snprintf(where, sizeof where, " (%s; centre at r = %.2f mm, z = %.2f mm, speed %.3g m/s; container radius %.1f mm)",
                  !finite ? "non-finite position" : P.z[i] < -P.r[i] ? "below the base" : "outside the wall",
                  rho * 1e3, P.z[i] * 1e3, std::sqrt(P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i] + P.vz[i] * P.vz[i]),
                  rc * 1e3);
    throw std::runtime_error("seed " + std::to_string(seed) + ": particle " + std::to_string(i) +
                             " left the container during the replay" + where);
  }
}

// What the step loop hands back.
struct ReplayOutcome {
  common::Curve curve;
  bool ended_free = false;
  double travel_mm = 0.0;
  double pore_force_at_peak_n = 0.0, pore_pressure_at_peak_pa = 0.0;
};

// The step loop: move the tool, step, record the averaged axial force per phase.
// The rate law (RateParams): penetration_stiffness, its factor on the soil's stiffness in the
// approach and the penetration (the hold and the extraction run at the soil's own G);
// resistance, its factor on the compressive part of the axial force in every phase. 1: none.
ReplayOutcome replay_steps(Simulation& sim, const TwinParams& params, const ToolPath& path, double z_contact,
                           const detail::Geometry& g, std::uint64_t seed, const ProgressFn& progress,
                           Clock::time_point t0, double penetration_stiffness, double resistance) {
  const double dt = sim.dt_s();
  const double t_start = path.t_start_s, t_end = path.plan.t_end_s;
  const PhaseBuckets buckets(path, dt, params.replay.curve_max_points);
  detail::CurveRecorder rec;
  BoxcarMean mean(std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(params.replay.force_average_s / dt))));
  BoxcarMean pore_mean(mean.window());
  double push_peak_n = -std::numeric_limits<double>::infinity();
  VtkFrames vtk(params, g, t_start);
  ProgressReporter report(progress, seed, params.replay.progress_interval_s, t0);
  FreeToolWatch watch{params.replay.end_when_free_mm, path.plan.stroke_mm, mean.window()};
  auto place_tool = [&](const common::MotionPoint& mp) {
    sim.set_tool(z_contact - mp.depth_mm * 1e-3, -mp.velocity_mm_s * 1e-3);
  };
  place_tool(path.at(t_start));
  if (penetration_stiffness != 1.0) sim.set_soil_stiffness_factor(penetration_stiffness);
  vtk.maybe_write(t_start, sim);
  ReplayOutcome out;
  const std::uint64_t total = static_cast<std::uint64_t>(std::ceil((t_end - t_start) / dt));
  for (std::uint64_t k = 0; k < total; ++k) {
    const double t = t_start + static_cast<double>(k + 1) * dt;
    const auto mp = path.at(std::min(t, t_end - 1e-12));
    place_tool(mp);
    if (sim.soil_stiffness_factor() != 1.0 && mp.phase != common::Phase::approach &&
        mp.phase != common::Phase::penetration)
      sim.set_soil_stiffness_factor(1.0);  // the law acts in the penetration only
    sim.step();
    double f = mean.push(sim.tool_force_z());
    if (f > 0.0 && resistance != 1.0) f *= resistance;  // the tension is left as it is
    if (const PoreField* field = sim.pore_field()) {
      const double fp = pore_mean.push(sim.tool_pore_force_z());
      if (mp.phase == common::Phase::penetration && f > push_peak_n) {
        push_peak_n = f;
        out.pore_force_at_peak_n = fp;
        out.pore_pressure_at_peak_pa = field->mean_pressure_pa();
      }
    }
    if (mp.phase != common::Phase::approach) {
      rec.set_bucket(buckets.of(mp.phase));
      rec.push({t, mp.depth_mm, f, mp.phase});
    }
    vtk.maybe_write(t, sim);
    // A pore pressure still on the tool counts as a touch: the force is not yet zero.
    const bool touched = sim.tool_contacts() > 0 || sim.tool_pore_force_z() != 0.0;
    if (mp.phase == common::Phase::extraction && watch.done(mp.depth_mm, touched)) {
      out.ended_free = true;
      break;
    }
    report.step(k, total, t, mp, f);
  }
  out.travel_mm = watch.travel_mm;
  out.curve = rec.finish();
  return out;
}

std::string run_metadata_json(const TwinRun& run, const Bed& bed, const TwinParams& params,
                              const common::TestMethod& method, std::uint64_t list_builds, int threads) {
  json j;
  j["kind"] = "dem_twin_run";
  j["seed"] = bed.seed;
  j["build_id"] = std::string(common::build_id());
  j["version"] = std::string(common::version());
  j["method"] = json::parse(common::to_json(method));
  j["extraction_speedup"] = params.replay.extraction_speedup;
  j["extraction_window_mm"] = run.extraction_window_mm;
  j["ended_when_free"] = run.ended_when_free;
  j["extraction_end_mm"] = run.extraction_end_mm;
  j["force_average_s"] = params.replay.force_average_s;
  if (params.rate.active()) {
    const double s = params.rate.factor(method.penetration_speed_mm_min, params.cone.base_diameter_mm);
    j[params.rate.acts_on == RateLaw::soil_stiffness ? "penetration_stiffness_factor" : "compressive_resistance_factor"] = s;
  }
  j["dt_s"] = run.dt_s;
  j["steps"] = run.steps;
  j["neighbour_list_builds"] = list_builds;
  j["threads"] = threads;  // this run's own loops (the result is the same at any count)
  j["inertial_number"] = {{"compressive_peak", run.inertial_number_compressive},
                          {"adhesive_peak", run.inertial_number_adhesive},
                          {"density_scale", params.numerics.density_scale},
                          {"max", params.numerics.inertial_number_max}};
  j["contact_tip_z_mm"] = run.contact_z_mm;
  j["wall_s"] = run.wall_s;
  j["bed_wall_s"] = bed.wall_s;
  j["peaks"] = {{"compressive_n", run.peaks.compressive_n}, {"compressive_at_mm", run.peaks.compressive_at_mm},
                {"adhesive_n", run.peaks.adhesive_n}, {"adhesive_at_mm", run.peaks.adhesive_at_mm},
                {"penetration_work_j", run.peaks.penetration_work_j},
                {"extraction_work_j", run.peaks.extraction_work_j}};
  if (params.pore.enabled())
    j["pore_at_compressive_peak"] = {{"tool_force_n", run.pore_force_at_compressive_peak_n},
                                     {"mean_excess_pressure_pa", run.pore_pressure_at_compressive_peak_pa}};
  j["bed"] = json::parse(bed.metadata_json);
  j["bed"].erase("params");
  j["params"] = json::parse(params.to_json());
  return j.dump();
}
}  // namespace

namespace {
// I = γ̇ d √(ρ/p) (GDR MiDi 2004): γ̇ = the tool's speed over the cone's diameter, d the
// particles' diameter, ρ their (scaled) density, p the peak force over the cone's projected
// area. 0 without a force (no stress to compare the inertia with).
double inertial_number(const TwinParams& params, double density_kg_m3, double r_m, double speed_mm_s, double force_n) {
  const double d_cone_m = params.cone.base_diameter_mm * 1e-3;
  const double p_pa = std::abs(force_n) / (std::numbers::pi * 0.25 * d_cone_m * d_cone_m);
  if (!(p_pa > 0.0)) return 0.0;
  return std::abs(speed_mm_s) * 1e-3 / d_cone_m * 2.0 * r_m * std::sqrt(density_kg_m3 / p_pa);
}

// A density-scaled run must stay quasi-static at both peaks, or its forces carry inertia the
// soil does not have: it fails (a failed seed), naming the figures and the keys.
void check_quasi_static(const TwinRun& run, const TwinParams& params, std::uint64_t seed) {
  const double bound = params.numerics.inertial_number_max;
  if (params.numerics.density_scale == 1.0) return;
  for (const auto& [what, value] : {std::pair{"compressive", run.inertial_number_compressive},
                                    std::pair{"adhesive", run.inertial_number_adhesive}}) {
    if (value <= bound) continue;
    char why[300];
    std::snprintf(why, sizeof why,
                  "seed %llu: inertial number %.3g at the %s peak exceeds numerics.inertial_number_max %.3g with "
                  "numerics.density_scale %g: the run is not quasi-static; lower the scale",
                  static_cast<unsigned long long>(seed), value, what, bound, params.numerics.density_scale);
    throw std::runtime_error(why);
  }
}
}  // namespace

TwinRun run_on_bed(const Bed& bed, const TwinParams& params, const common::TestMethod& method,
                   ProgressFn progress, int threads, std::size_t min_particles_per_thread) {
  validate(params);
  if (!bed.state) throw std::invalid_argument("run_on_bed: the bed has no state (use settle_bed)");
  check_bed_params(bed, params);
  const auto t0 = Clock::now();
  const common::MotionProfile profile(method);
  const ExtractionPlan plan = plan_extraction(method, profile, params.replay);

  const detail::Geometry g{bed.container_diameter_mm, bed.container_height_mm};
  double rmin = std::numeric_limits<double>::infinity();
  for (double r : bed.state->p.r) rmin = std::min(rmin, r);
  // The rate law stiffens (or softens) the soil in the penetration; a stiffer soil needs the
  // Rayleigh step shortened by the square root of the factor, a softer one keeps the step of G.
  const double penetration_stiffness =
      params.rate.stiffness_factor(method.penetration_speed_mm_min, params.cone.base_diameter_mm);
  // Density scaling (NumericsParams::density_scale): inertia × s, weight kept, so the
  // Rayleigh step of the scaled density.
  const double mass_scale = params.numerics.density_scale;
  double dt = detail::time_step_s(params, mass_scale * bed.particle_density_kg_m3, rmin);
  if (penetration_stiffness > 1.0 && params.numerics.fixed_dt_s <= 0) dt /= std::sqrt(penetration_stiffness);
  Simulation sim(detail::sim_config(params, g, dt, true));
  sim.set_threads(threads, min_particles_per_thread);
  sim.load(*bed.state);
  if (mass_scale != 1.0) {
    sim.set_density(mass_scale * bed.particle_density_kg_m3);
    sim.set_gravity(params.numerics.gravity_m_s2 / mass_scale);
  }
  const double z_contact = first_touch_tip_z(sim);
  if (params.pore.enabled()) {
    // The water table at the settled bed's surface; the settled bed is the field's
    // reference (no excess pressure before the tool arrives).
    PoreFieldConfig pc;
    pc.storage_modulus_pa = params.pore.storage_modulus_pa;
    pc.consolidation_m2_s = params.pore.consolidation_m2_s;
    pc.cell_m = params.pore.cell_mm * 1e-3;
    pc.radius_m = g.diameter_mm * 0.5e-3;
    pc.drained_level_m = bed.height_mm * 1e-3;
    sim.start_pore_field(pc);
  }

  const double v_pen = method.penetration_speed_mm_min / 60.0;  // mm/s
  const ToolPath path{profile, plan, v_pen, -params.replay.approach_gap_mm / v_pen};
  ReplayOutcome o = replay_steps(sim, params, path, z_contact, g, bed.seed, progress, t0, penetration_stiffness,
                                 params.rate.resistance_factor(method.penetration_speed_mm_min, params.cone.base_diameter_mm));
  check_contained(sim.particles(), g.diameter_mm * 0.5e-3, bed.seed);

  TwinRun run;
  run.seed = bed.seed;
  run.curve = std::move(o.curve);
  run.peaks = common::analyse(run.curve);
  run.extraction_end_mm = o.ended_free ? o.travel_mm : plan.window_mm;
  run.ended_when_free = o.ended_free;
  run.pore_force_at_compressive_peak_n = o.pore_force_at_peak_n;
  run.pore_pressure_at_compressive_peak_pa = o.pore_pressure_at_peak_pa;
  run.extraction_window_mm = plan.window_mm;
  run.inertial_number_compressive = inertial_number(params, mass_scale * bed.particle_density_kg_m3, rmin,
                                                    v_pen, run.peaks.compressive_n);
  run.inertial_number_adhesive = inertial_number(params, mass_scale * bed.particle_density_kg_m3, rmin,
                                                 plan.v_mm_s, run.peaks.adhesive_n);
  check_quasi_static(run, params, bed.seed);
  run.dt_s = dt;
  run.steps = sim.steps();
  run.contact_z_mm = z_contact * 1e3;
  run.bed = bed;
  run.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  run.metadata_json = run_metadata_json(run, bed, params, method, sim.list_builds(), sim.threads());
  return run;
}

TwinRun run_twin(const TwinParams& params, const common::TestMethod& method, const common::Specimen& specimen,
                 std::uint64_t seed, ProgressFn progress, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  Bed bed = settle_bed(params, specimen, seed, progress, threads);
  TwinRun r = run_on_bed(bed, params, method, progress, threads);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}


std::string curve_csv(const common::Curve& c) {
  std::ostringstream os;
  common::CsvWriter w(os);
  w.row({"t_s", "displacement_mm", "force_n", "phase"});
  for (const auto& s : c)
    w.row({common::csv_number(s.t_s, 9), common::csv_number(s.displacement_mm, 9), common::csv_number(s.force_n, 9),
           std::string(common::to_string(s.phase))});
  return os.str();
}

}  // namespace rig::sim
