// bench_extraction_window — what ending the replay's extraction early does to the twin's
// adhesion peak, measured over seeds at the real extraction speed.
//
// Every seed is replayed once over the whole stroke at 5 mm/min (ending only when no
// particle touches the tool any more, which is exact: tests/sim/extraction_end_test.cpp).
// Because a windowed run is the same simulation up to its window (same test), the peak it
// would record is the full run's maximum tension over that much travel: every window of
// --windows is evaluated from the one full run per seed. Optionally the same beds are also
// replayed with the extraction sped up (--speedups), to show what that does instead.
//
// Prints, never asserts. Example (loam 20 %, the Δγ and f0 the ×100 calibration found):
//   bench_extraction_window --texture loam --water 20 --seeds 8
//     --set particle_tool.surface_energy_j_m2=0.836 --set particle_tool.pull_off_force_n=-0.513
//     --set particle_particle.surface_energy_j_m2=0.836 --set particle_particle.pull_off_force_n=-0.513
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "rig/common/reference.hpp"
#include "rig/common/descriptive.hpp"
#include "rig/common/method.hpp"
#include "rig/common/analysis.hpp"
#include "rig/sim/twin.hpp"

using namespace rig;

namespace {

struct StudyOptions {
  std::string texture = "loam", method_name = "paper-500";
  double water = 20;
  int n_seeds = 8, threads = 0;
  std::uint64_t first_seed = 1;
  std::vector<std::string> sets;
  std::vector<double> windows{1, 2, 3, 4, 5, 6, 8, 10};
  std::vector<double> speedups;
};

// The twin's parameters for the study: the specimen's set with --set applied, the whole
// extraction at real speed, ending when the tool is free.
sim::TwinParams study_params(const StudyOptions& o) {
  auto p = sim::TwinParams::named(o.texture == "sandy loam" ? "sandy-loam" : "cohesive");
  for (const auto& kv : o.sets) p.assign(kv);
  p.replay.extraction_speedup = 1;
  p.replay.extraction_window_mm = 0;
  p.replay.end_when_free_mm = 1.0;
  p.replay.progress_interval_s = 1e9;
  sim::validate(p);
  return p;
}

// One line per seed of its full-stroke run; returns the adhesion peaks.
std::vector<double> print_full_runs(const std::vector<sim::TwinRun>& runs, double stroke) {
  std::printf("\nseed  adhesion N  at travel mm  tool free at mm  steps      wall s\n");
  std::vector<double> full;
  for (const auto& r : runs) {
    full.push_back(r.peaks.adhesive_n);
    std::printf("%4llu  %10.4f  %12.3f  %15s  %9llu  %6.1f\n", static_cast<unsigned long long>(r.seed),
                r.peaks.adhesive_n, stroke - r.peaks.adhesive_at_mm,
                r.ended_when_free ? std::to_string(r.extraction_end_mm).substr(0, 6).c_str() : "never",
                static_cast<unsigned long long>(r.steps), r.wall_s);
  }
  return full;
}

// One line per extraction window: the peak each seed would have recorded within it,
// against the full stroke's.
void print_windows(const std::vector<sim::TwinRun>& runs, const std::vector<double>& full, const common::Summary& fs,
                   const common::TestMethod& m, const StudyOptions& o) {
  const double stroke = m.penetration_depth_mm;
  // Cost of a windowed run relative to the full one: steps are proportional to simulated
  // time (penetration + hold + window at the extraction speed).
  const double t_pen = stroke / (m.penetration_speed_mm_min / 60) + m.hold_s;
  std::printf("\nwindow mm  seed-mean N  bias %%   worst seed %%  seeds with peak beyond  steps vs full run\n");
  for (double w : o.windows) {
    std::vector<double> v;
    double worst = 0;
    int beyond = 0;
    double steps_ratio = 0;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const double x = common::adhesive_within_travel(runs[i].curve, stroke, w);
      v.push_back(x);
      if (full[i] > 0) worst = std::min(worst, (x - full[i]) / full[i]);
      if (stroke - runs[i].peaks.adhesive_at_mm > w + 1e-9) ++beyond;
      const double t_full = runs[i].steps * runs[i].dt_s;
      steps_ratio += std::min(1.0, (t_pen + std::min(w, stroke) / (m.extraction_speed_mm_min / 60)) / t_full);
    }
    const auto s = common::summarize(v);
    std::printf("%9.1f  %11.4f  %+6.2f  %12.2f  %10d of %-4d  %10.3f\n", w, s.mean, 100 * (s.mean - fs.mean) / fs.mean,
                100 * worst, beyond, o.n_seeds, steps_ratio / runs.size());
  }
}

// The same beds replayed with the whole extraction sped up, one line per --speedups factor.
void print_speedups(const std::vector<sim::Bed>& beds, const sim::TwinParams& p, const common::TestMethod& m,
                    const common::Summary& fs, const StudyOptions& o) {
  for (double k : o.speedups) {
    auto q = p;
    q.replay.extraction_speedup = k;
    q.replay.allow_unvalidated_speedup = true;
    const auto fast = sim::run_on_beds(beds, q, m, o.threads);
    std::vector<double> v;
    for (const auto& r : fast) v.push_back(r.peaks.adhesive_n);
    const auto s = common::summarize(v);
    std::printf("speed-up x%g (whole extraction): adhesion %.4f +- %.4f N, %+.1f %% vs real speed\n", k, s.mean, s.sd,
                100 * (s.mean - fs.mean) / fs.mean);
  }
}

void run_study(const StudyOptions& o) {
  const auto spec = common::reference_specimen(o.texture, o.water);
  const auto p = study_params(o);
  const auto mp = common::find_builtin_method(o.method_name);
  if (!mp) throw std::invalid_argument("no built-in method '" + o.method_name + "'");
  const common::TestMethod m = *mp;

  std::vector<std::uint64_t> seeds(static_cast<std::size_t>(o.n_seeds));
  for (std::size_t i = 0; i < seeds.size(); ++i) seeds[i] = o.first_seed + i;
  std::printf("%s %g %%, %s, %d seeds from %llu, real extraction speed %g mm/min\n", o.texture.c_str(), o.water,
              m.name.c_str(), o.n_seeds, static_cast<unsigned long long>(o.first_seed), m.extraction_speed_mm_min);
  const auto t0 = std::chrono::steady_clock::now();
  const auto beds = sim::settle_beds(p, spec, seeds, o.threads);
  const auto runs = sim::run_on_beds(beds, p, m, o.threads);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::vector<double> full = print_full_runs(runs, m.penetration_depth_mm);
  const auto fs = common::summarize(full);
  std::printf("full stroke: adhesion %.4f +- %.4f N (mean +- SD), standard error %.4f N (%.1f %%); %.0f s wall for "
              "settling and %d runs\n",
              fs.mean, fs.sd, fs.sd / std::sqrt(fs.n), 100 * fs.sd / std::sqrt(fs.n) / fs.mean, wall, o.n_seeds);
  print_windows(runs, full, fs, m, o);
  print_speedups(beds, p, m, fs, o);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_extraction_window: the twin's adhesion peak over the first X mm of the extraction vs the whole stroke"};
  StudyOptions o;
  app.add_option("--texture", o.texture, "paper specimen texture (Table 8)");
  app.add_option("--water", o.water, "water content, %");
  app.add_option("--method", o.method_name, "built-in test method");
  app.add_option("--seeds", o.n_seeds, "seeds")->check(CLI::Range(1, 1000));
  app.add_option("--first-seed", o.first_seed, "first seed");
  app.add_option("--threads", o.threads, "threads (0: all cores)");
  app.add_option("--set", o.sets, "twin parameter key=value (repeatable)");
  app.add_option("--windows", o.windows, "extraction windows to evaluate, mm")->delimiter(',');
  app.add_option("--speedups", o.speedups, "also replay with these (unvalidated) extraction speed-ups")->delimiter(',');
  CLI11_PARSE(app, argc, argv);

  try {
    run_study(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_extraction_window: %s\n", e.what());
    return 2;
  }
  return 0;
}
