// bench_sim — particle-steps per second of the DEM twin for settling and penetration on the
// default bed (one thread), the wall time of a full replay, peak memory, and the scaling
// check (10× larger bed ≤ 11× slower per step), and the thread scaling of one run
// (Simulation::set_threads: 1 and --threads threads, alternated). Reference: LIGGGHTS 3.8.0, one
// core, G = 1e7 Pa, dt = 5.56e-5 s, 215 spheres: 4.5 M particle-steps/s in penetration.
// The machine is shared: every rate is the median of --repeat runs.
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "rig/common/reference.hpp"
#include "rig/common/method.hpp"
#include "rig/sim/resolution_scaling.hpp"
#include "rig/sim/simulation.hpp"
#include "rig/sim/state.hpp"
#include "rig/sim/twin.hpp"

using namespace rig;
using Clock = std::chrono::steady_clock;

namespace {

// CPU time of this thread: on a shared machine (load above the core count) wall-clock rates
// mostly measure the other users; both are printed.
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

struct Rate {
  double wall = 0, cpu = 0;  // particle-steps per second
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

// Settling rate: fresh insertion, `steps` steps of free fall and impact.
Rate settling_rate(const sim::TwinParams& p, const common::Specimen& s, int count, int steps) {
  sim::Simulation simu = sim::insertion_simulation(p, s, count, 99);
  const auto t0 = Clock::now();
  const double c0 = thread_cpu_s();
  simu.run(steps);
  const double w = std::chrono::duration<double>(Clock::now() - t0).count(), c = thread_cpu_s() - c0;
  return {steps * static_cast<double>(count) / w, steps * static_cast<double>(count) / c};
}

// Penetration rate: the tool moving down into the settled bed at the method's speed, on
// `threads` threads (the CPU rate is then per CPU-second of the calling thread alone: use
// the wall rate).
Rate penetration_rate(const sim::Bed& bed, const sim::TwinParams& p, double speed_mm_min, int steps, int threads = 1) {
  sim::Simulation simu = sim::bed_simulation(bed, p);
  simu.set_threads(threads, 0);  // raw scaling, also below the product's 1,000 particles a thread
  const auto& P = simu.particles();
  double zc = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < P.size(); ++i)
    zc = std::max(zc, simu.tool()->first_touch_tip_z(P.x[i], P.y[i], P.z[i], P.r[i]));
  const double v = speed_mm_min / 60000.0;
  // Warm up into the bed (5 mm), then time.
  const int warm = static_cast<int>(0.005 / v / bed.dt_s);
  double z = zc;
  for (int k = 0; k < warm; ++k) { z -= v * bed.dt_s; simu.set_tool(z, -v); simu.step(); }
  const auto t0 = Clock::now();
  const double c0 = thread_cpu_s();
  for (int k = 0; k < steps; ++k) { z -= v * bed.dt_s; simu.set_tool(z, -v); simu.step(); }
  const double w = std::chrono::duration<double>(Clock::now() - t0).count(), c = thread_cpu_s() - c0;
  return {steps * static_cast<double>(P.size()) / w, steps * static_cast<double>(P.size()) / c};
}

// The report line of one rate: medians of the CPU and wall rates, then every CPU run.
void print_rates(const char* what, const std::vector<Rate>& v, const char* goal) {
  std::vector<double> w, c;
  for (const auto& r : v) { w.push_back(r.wall); c.push_back(r.cpu); }
  std::printf("%-12s %6.2f M particle-steps/s per CPU-second, %6.2f per wall-second (medians of %zu; cpu runs:",
              what, median(c) / 1e6, median(w) / 1e6, v.size());
  for (double r : c) std::printf(" %.2f", r / 1e6);
  std::printf(")%s\n", goal);
}

struct BenchOptions {
  int repeat = 3, steps = 20000, threads = 2;
  bool full = true, scaling = true, bed_only = false;
  std::vector<std::string> sets;
  std::string texture = "sandy loam";
  double water = 10;
};

// Settling and penetration rates on one bed, `repeat` runs each.
void measure_bed(const sim::TwinParams& p, const common::Specimen& spec, const sim::Bed& b, const char* label,
                 const BenchOptions& o) {
  std::vector<Rate> rs, rp;
  for (int k = 0; k < o.repeat; ++k) {
    rs.push_back(settling_rate(p, spec, static_cast<int>(b.particle_count), o.steps));
    rp.push_back(penetration_rate(b, p, 500.0, o.steps));
  }
  std::printf("%s\n", label);
  print_rates("  settling:", rs, "");
  print_rates("  penetration:", rp, "  goal >= 13.5 (3 x LIGGGHTS 4.5)");
}

// One run on 1 and on o.threads threads, alternated (wall rates: the process's own threads
// are the work), and the ratio of the medians.
void measure_threads(const sim::TwinParams& p, const sim::Bed& b, const BenchOptions& o) {
  std::vector<double> one, many;
  for (int k = 0; k < o.repeat; ++k) {
    one.push_back(penetration_rate(b, p, 500.0, o.steps, 1).wall);
    many.push_back(penetration_rate(b, p, 500.0, o.steps, o.threads).wall);
  }
  std::printf("  threads:     one run, penetration, %.2f M particle-steps/s per wall-second on 1 thread, %.2f on %d "
              "(medians of %d, alternated): %.2fx\n",
              median(one) / 1e6, median(many) / 1e6, o.threads, o.repeat, median(many) / median(one));
}

// The LIGGGHTS reference configuration: 215 spheres, dt = 5.56e-5 s, G = 1e7 Pa.
void measure_reference_bed(const sim::TwinParams& p, const common::Specimen& spec, const BenchOptions& o) {
  auto q = p;
  q.bed.particle_count = 215;
  q.numerics.fixed_dt_s = 5.56e-5;
  const sim::Bed ref = sim::settle_bed(q, spec, 1);
  std::printf("reference bed: %zu particles, dt %.4g s, bed height %.1f mm\n", ref.particle_count, ref.dt_s, ref.height_mm);
  measure_bed(p, spec, ref, "reference bed (215 spheres, dt 5.56e-5 s), one thread:", o);
}

// 10x the particles: container diameter x sqrt(10), same height and density.
void measure_scaling(const sim::TwinParams& p, const common::Specimen& spec, const sim::Bed& bed, const BenchOptions& o) {
  auto big_spec = spec;
  big_spec.container.diameter_mm *= std::sqrt(10.0);
  big_spec.dry_mass_g *= 10.0;
  const auto t0 = Clock::now();
  const sim::Bed big = sim::settle_bed(p, big_spec, 1);
  std::printf("10x bed: %zu particles (%.0f mm container), settled in %.1f s wall\n", big.particle_count,
              big_spec.container.diameter_mm, std::chrono::duration<double>(Clock::now() - t0).count());
  std::vector<double> rb, rsm;
  for (int k = 0; k < o.repeat; ++k) {
    rsm.push_back(penetration_rate(bed, p, 500.0, o.steps).cpu);
    rb.push_back(penetration_rate(big, p, 500.0, o.steps / 4).cpu);
  }
  const double per_step_small = bed.particle_count / median(rsm), per_step_big = big.particle_count / median(rb);
  const double ratio = per_step_big / per_step_small, np = static_cast<double>(big.particle_count) / bed.particle_count;
  std::printf("scaling (CPU time): per step %.3g s (%zu particles) vs %.3g s (%zu): %.2fx slower for %.2fx particles, "
              "i.e. %.2fx per 10x particles (goal <= 11x)\n",
              per_step_small, bed.particle_count, per_step_big, big.particle_count, ratio, np, 10.0 * ratio / np);
}

// One whole replay of the paper-500 method at real speed, progress on stderr.
void measure_full_replay(const sim::TwinParams& p, const common::Specimen& spec) {
  const auto m = *common::find_builtin_method("paper-500");
  const auto t0 = Clock::now();
  const double c0 = thread_cpu_s();
  const auto run = sim::run_twin(p, m, spec, 1, [](const sim::Progress& pr) {
    std::fprintf(stderr, "\r  %-11s %5.1f %%  F %7.3f N  %.0f s   ", pr.stage.c_str(), 100 * pr.fraction, pr.force_n, pr.wall_s);
  });
  const double w = std::chrono::duration<double>(Clock::now() - t0).count(), c = thread_cpu_s() - c0;
  std::fprintf(stderr, "\n");
  std::printf("full replay (settle + 30 mm at 500 mm/min + 30 mm out at 5 mm/min, real speed): %.1f s wall, %.1f s CPU, "
              "%llu steps, %.2f M particle-steps/s per CPU-second; compressive %.3f N, adhesive %.4f N\n",
              w, c, static_cast<unsigned long long>(run.steps), run.steps * double(run.bed.particle_count) / c / 1e6,
              run.peaks.compressive_n, run.peaks.adhesive_n);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_sim: speed of the DEM twin"};
  BenchOptions o;
  app.add_option("--repeat", o.repeat, "runs per figure (median reported)");
  app.add_option("--steps", o.steps, "timed steps per rate measurement");
  app.add_flag("!--no-full", o.full, "skip the full replay (settle, 30 mm at 500 mm/min, 30 mm out at 5 mm/min)");
  app.add_flag("!--no-scaling", o.scaling, "skip the 10x bed");
  app.add_option("--texture", o.texture, "paper specimen texture");
  app.add_option("--water", o.water, "paper specimen water content, %");
  app.add_option("--threads", o.threads, "threads of one run for the thread-scaling figure (1: skip it)")
      ->check(CLI::Range(1, 256));
  app.add_option("--set", o.sets, "parameter override KEY=VALUE (repeatable)");
  app.add_option_function<std::string>(
         "--bed", [&](const std::string& v) { o.sets.insert(o.sets.begin(), sim::bed_preset_overlay(v)); },
         "the bed's resolution: paper (Table 6's 10 mm spheres) or fine (5 mm)")
      ->trigger_on_parse();
  app.add_flag("--bed-only", o.bed_only, "only the default bed's rates and thread scaling");
  CLI11_PARSE(app, argc, argv);

  auto p = sim::TwinParams::named(o.texture == "sandy loam" ? "sandy-loam" : "cohesive");
  for (const auto& kv : o.sets) p.assign(kv);
  const auto spec = common::reference_specimen(o.texture, o.water);
  std::printf("bench_sim: %s %g %% (height %.1f mm, dry bulk density %.3f g/cm3), G = %.3g Pa, params %s\n",
              o.texture.c_str(), o.water, spec.height_mm, spec.dry_bulk_density_g_cm3(), p.soil.shear_modulus_pa,
              p.name.c_str());
  const auto t0 = Clock::now();
  const sim::Bed bed = sim::settle_bed(p, spec, 1);
  const double settle_wall = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("default bed: %zu particles, dt %.4g s, settled %.3f s simulated in %.2f s wall (count + density iterations)\n",
              bed.particle_count, bed.dt_s, bed.settle_time_s, settle_wall);
  measure_bed(p, spec, bed, "default bed, one thread:", o);
  if (o.threads > 1) measure_threads(p, bed, o);
  if (o.bed_only) {
    std::printf("peak memory (max RSS): %.1f MB\n", peak_rss_mb());
    return 0;
  }
  measure_reference_bed(p, spec, o);
  if (o.scaling) measure_scaling(p, spec, bed, o);
  if (o.full) measure_full_replay(p, spec);
  std::printf("peak memory (max RSS): %.1f MB\n", peak_rss_mb());
  return 0;
}
