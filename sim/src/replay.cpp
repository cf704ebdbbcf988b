// Protocol replay (paper §2.6): the tool follows common::MotionProfile — the same protocol
// object the daemon runs — from the surface contact point; the axial force is recorded at
// every step and decimated on the fly.
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <mutex>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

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
}  // namespace

TwinRun run_on_bed(const Bed& bed, const TwinParams& params, const common::TestMethod& method_in,
                   ProgressFn progress) {
  validate(params);
  if (!bed.state) throw std::invalid_argument("run_on_bed: the bed has no state (use settle_bed)");
  check_bed_params(bed, params);
  const auto t0 = std::chrono::steady_clock::now();
  const common::TestMethod& method = method_in;
  const common::MotionProfile profile(method);
  const ExtractionPlan plan = plan_extraction(method, profile, params.replay);

  detail::Geometry g{bed.container_diameter_mm, bed.container_height_mm};
  double rmin = std::numeric_limits<double>::infinity();
  for (double r : bed.state->p.r) rmin = std::min(rmin, r);
  const double dt = detail::time_step_s(params, bed.particle_density_kg_m3, rmin);
  Simulation sim(detail::sim_config(params, g, dt, true));
  sim.load(*bed.state);

  // Surface contact: the tool lowered along the axis first touches a particle here.
  const ToolSurface& tool = *sim.tool();
  const auto& P = sim.particles();
  double z_contact = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < P.size(); ++i)
    z_contact = std::max(z_contact, tool.first_touch_tip_z(P.x[i], P.y[i], P.z[i], P.r[i]));
  if (!std::isfinite(z_contact)) throw std::runtime_error("no particle under the tool: empty bed?");

  const double v_pen = method.penetration_speed_mm_min / 60.0;  // mm/s
  const double t_start = -params.replay.approach_gap_mm / v_pen;
  const double t_end = plan.t_end_s;
  auto point_at = [&](double t) {
    if (t < 0) return common::MotionPoint{v_pen * t, v_pen, common::Phase::approach};
    return plan.at(t, profile);
  };

  // Per-phase buckets: 45 % of the points to penetration, 10 % to the hold, 45 % to extraction.
  detail::CurveRecorder rec;
  const std::size_t maxp = params.replay.curve_max_points;
  auto bucket_for = [&](double duration_s, double share) {
    const double pts = std::max(2.0, share * static_cast<double>(maxp) / 2.0);
    return static_cast<std::uint64_t>(std::ceil(duration_s / dt / pts));
  };
  const std::uint64_t b_pen = bucket_for(profile.penetration_end_s() - t_start, 0.45);
  const std::uint64_t b_hold = bucket_for(std::max(dt, profile.hold_end_s() - profile.penetration_end_s()), 0.10);
  const std::uint64_t b_ext = bucket_for(t_end - profile.hold_end_s(), 0.45);

  const bool vtk = params.replay.vtk_interval_s > 0 && !params.replay.vtk_dir.empty();
  int vtk_frame = 0;
  double next_vtk = t_start;
  if (vtk) {
    std::filesystem::create_directories(params.replay.vtk_dir);
    write_vtk_container(params.replay.vtk_dir + "/container.vtk", g.diameter_mm * 0.5e-3, g.height_mm * 1e-3);
  }
  auto write_frame = [&](double t) {
    char name[64];
    std::snprintf(name, sizeof name, "%06d", vtk_frame++);
    write_vtk_particles(params.replay.vtk_dir + "/particles_" + name + ".vtk", sim);
    write_vtk_tool(params.replay.vtk_dir + "/tool_" + name + ".vtk", *sim.tool(), params.cone);
    next_vtk = t + params.replay.vtk_interval_s;
  };

  // Boxcar mean of the axial force over replay.force_average_s (the indicator's averaging).
  const std::size_t window = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(params.replay.force_average_s / dt)));
  std::vector<double> ring(window, 0.0);
  std::size_t ring_pos = 0, ring_fill = 0;
  double ring_sum = 0.0;
  auto averaged = [&](double f) {
    ring_sum += f - ring[ring_pos];
    ring[ring_pos] = f;
    ring_pos = (ring_pos + 1) % window;
    ring_fill = std::min(ring_fill + 1, window);
    if (ring_pos == 0) {  // re-sum once per window: no drift of the running sum
      ring_sum = 0.0;
      for (double v : ring) ring_sum += v;
    }
    return ring_sum / static_cast<double>(ring_fill);
  };

  double t = t_start;
  {
    const auto mp = point_at(t);
    sim.set_tool(z_contact - mp.depth_mm * 1e-3, -mp.velocity_mm_s * 1e-3);
  }
  if (vtk) write_frame(t);
  auto last_report = t0;
  // Early end (replay.end_when_free_mm): extraction travel at the last step with a particle
  // on the tool, and steps since then (the force average must have emptied too).
  double last_touch_travel_mm = 0.0, travel_mm = 0.0;
  std::uint64_t free_steps = 0;
  bool ended_free = false;
  std::uint64_t k = 0;
  const std::uint64_t total = static_cast<std::uint64_t>(std::ceil((t_end - t_start) / dt));
  for (; k < total; ++k) {
    t = t_start + static_cast<double>(k + 1) * dt;
    const auto mp = point_at(std::min(t, t_end - 1e-12));
    sim.set_tool(z_contact - mp.depth_mm * 1e-3, -mp.velocity_mm_s * 1e-3);
    sim.step();
    const double f = averaged(sim.tool_force_z());
    if (mp.phase != common::Phase::approach) {
      rec.set_bucket(mp.phase == common::Phase::penetration ? b_pen
                     : mp.phase == common::Phase::hold      ? b_hold
                                                            : b_ext);
      rec.push({t, mp.depth_mm, f, mp.phase});
    }
    if (vtk && t >= next_vtk) write_frame(t);
    if (mp.phase == common::Phase::extraction) {
      travel_mm = plan.stroke_mm - mp.depth_mm;
      if (sim.tool_contacts() > 0) {
        last_touch_travel_mm = travel_mm;
        free_steps = 0;
      } else {
        ++free_steps;
      }
      if (params.replay.end_when_free_mm > 0 && free_steps > window &&
          travel_mm - last_touch_travel_mm >= params.replay.end_when_free_mm) {
        ended_free = true;
        break;
      }
    }
    if (progress && (k & 1023) == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last_report).count() >= params.replay.progress_interval_s) {
        last_report = now;
        Progress pr;
        pr.seed = bed.seed;
        pr.stage = std::string(common::to_string(mp.phase));
        pr.sim_time_s = t;
        pr.fraction = static_cast<double>(k) / static_cast<double>(total);
        pr.depth_mm = mp.depth_mm;
        pr.force_n = f;
        pr.wall_s = std::chrono::duration<double>(now - t0).count();
        progress(pr);
      }
    }
  }
  // No particle may leave the container: the run is unphysical if one did (an unstable
  // contact or a tunnelling particle), and its forces are not to be used.
  const double rc = g.diameter_mm * 0.5e-3;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const double rho = std::hypot(P.x[i], P.y[i]);
    const bool finite = std::isfinite(P.x[i]) && std::isfinite(P.y[i]) && std::isfinite(P.z[i]);
    if (finite && P.z[i] >= -P.r[i] && rho <= rc + P.r[i]) continue;
    char where[200];
    std::snprintf(where, sizeof where, " (%s; centre at r = %.2f mm, z = %.2f mm, speed %.3g m/s; container radius %.1f mm)",
                  !finite ? "non-finite position" : P.z[i] < -P.r[i] ? "below the base" : "outside the wall",
                  rho * 1e3, P.z[i] * 1e3, std::sqrt(P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i] + P.vz[i] * P.vz[i]),
                  rc * 1e3);
    throw std::runtime_error("seed " + std::to_string(bed.seed) + ": particle " + std::to_string(i) +
                             " left the container during the replay" + where);
  }

  TwinRun run;
  run.seed = bed.seed;
  run.curve = rec.finish();
  run.peaks = common::analyse(run.curve);
  run.extraction_end_mm = ended_free ? travel_mm : plan.window_mm;
  run.ended_when_free = ended_free;
  run.extraction_window_mm = plan.window_mm;
  run.dt_s = dt;
  run.steps = sim.steps();
  run.contact_z_mm = z_contact * 1e3;
  run.bed = bed;
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  json j;
  j["kind"] = "dem_twin_run";
  j["seed"] = bed.seed;
  j["build_id"] = std::string(common::build_id());
  j["version"] = std::string(common::version());
  j["method"] = json::parse(common::to_json(method_in));
  j["extraction_speedup"] = params.replay.extraction_speedup;
  j["extraction_window_mm"] = plan.window_mm;
  j["ended_when_free"] = ended_free;
  j["extraction_end_mm"] = run.extraction_end_mm;
  j["force_average_s"] = params.replay.force_average_s;
  j["dt_s"] = dt;
  j["steps"] = run.steps;
  j["neighbour_list_builds"] = sim.list_builds();
  j["contact_tip_z_mm"] = run.contact_z_mm;
  j["wall_s"] = run.wall_s;
  j["bed_wall_s"] = bed.wall_s;
  j["peaks"] = {{"compressive_n", run.peaks.compressive_n}, {"compressive_at_mm", run.peaks.compressive_at_mm},
                {"adhesive_n", run.peaks.adhesive_n}, {"adhesive_at_mm", run.peaks.adhesive_at_mm},
                {"penetration_work_j", run.peaks.penetration_work_j},
                {"extraction_work_j", run.peaks.extraction_work_j}};
  j["bed"] = json::parse(bed.metadata_json);
  j["bed"].erase("params");
  j["params"] = json::parse(params.to_json());
  run.metadata_json = j.dump();
  return run;
}

TwinRun run_twin(const TwinParams& params, const common::TestMethod& method, const common::Specimen& specimen,
                 std::uint64_t seed, ProgressFn progress) {
  const auto t0 = std::chrono::steady_clock::now();
  Bed bed = settle_bed(params, specimen, seed, progress);
  TwinRun r = run_on_bed(bed, params, method, progress);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

namespace {
// Runs job(k) for k in [0, n) on `threads` threads; each job writes only its own slot, so
// the results do not depend on the thread count. The first exception is rethrown.
template <class F> void parallel_for(std::size_t n, int threads, F&& job) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads), std::max<std::size_t>(n, 1)));
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex mu;
  auto worker = [&] {
    for (;;) {
      const std::size_t k = next++;
      if (k >= n) return;
      try {
        job(k);
      } catch (...) {
        std::lock_guard lock(mu);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

ProgressFn locked(ProgressFn p, std::mutex& mu) {
  if (!p) return {};
  return [p, &mu](const Progress& pr) {
    std::lock_guard lock(mu);
    p(pr);
  };
}
}  // namespace

std::vector<TwinRun> run_seeds(const TwinParams& params, const common::TestMethod& method,
                               const common::Specimen& specimen, std::span<const std::uint64_t> seeds,
                               int threads, ProgressFn progress) {
  std::vector<TwinRun> out(seeds.size());
  std::mutex mu;
  auto pr = locked(progress, mu);
  parallel_for(seeds.size(), threads, [&](std::size_t k) { out[k] = run_twin(params, method, specimen, seeds[k], pr); });
  return out;
}

std::vector<Bed> settle_beds(const TwinParams& params, const common::Specimen& specimen,
                             std::span<const std::uint64_t> seeds, int threads, ProgressFn progress) {
  std::vector<Bed> out(seeds.size());
  std::mutex mu;
  auto pr = locked(progress, mu);
  parallel_for(seeds.size(), threads, [&](std::size_t k) { out[k] = settle_bed(params, specimen, seeds[k], pr); });
  return out;
}

std::vector<TwinRun> run_on_beds(std::span<const Bed> beds, const TwinParams& params,
                                 const common::TestMethod& method, int threads, ProgressFn progress) {
  std::vector<TwinRun> out(beds.size());
  std::mutex mu;
  auto pr = locked(progress, mu);
  parallel_for(beds.size(), threads, [&](std::size_t k) { out[k] = run_on_bed(beds[k], params, method, pr); });
  return out;
}

BedRuns try_run_on_beds(std::span<const Bed> beds, const TwinParams& params, const common::TestMethod& method,
                        int threads, ProgressFn progress) {
  std::vector<std::optional<TwinRun>> done(beds.size());
  std::vector<std::string> why(beds.size());
  std::mutex mu;
  auto pr = locked(progress, mu);
  parallel_for(beds.size(), threads, [&](std::size_t k) {
    try {
      done[k] = run_on_bed(beds[k], params, method, pr);
    } catch (const std::invalid_argument&) {
      throw;  // a parameter or method the twin refuses: every seed would fail the same way
    } catch (const std::exception& e) {
      why[k] = e.what();
    }
  });
  BedRuns out;
  for (std::size_t k = 0; k < beds.size(); ++k) {
    if (done[k]) out.runs.push_back(std::move(*done[k]));
    else out.failed.push_back({beds[k].seed, why[k]});
  }
  return out;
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
