// Parameter recovery of the rate law: series made by the twin itself with a known β at 500
// and 50 mm/min (the 50 mm/min one replayed at its own speed, as `rig replay` does), stored as
// reference series, then `run_calibration` at both speeds on the same beds. β must come back
// within what the calibration's own tolerances allow, and a calibration that ignored the slow
// speed (β = 0) or took the wrong law would fail: the tolerance is far below the true β.
//
// The tolerance, stated: the compression search stops at 5 % of the seed mean at each speed.
// The truth's own ratio, 77.1 / 49.1 N = 1.57 for a stiffness ratio 10^0.3, says F ∝ G^0.65 on
// these beds, so 5 % of force moves ln G by up to ln(1.05)/0.65 = 0.075 per speed and β by up
// to 2 · 0.075 / ln 10 = 0.065 (with Δγ and f0 at the truth's, below); the slower speed's G is
// fitted on replays at the reference speed (the skeleton is rate-independent: 3 % between 50
// and 500 mm/min on the same beds, sim/README.md "Rate law"), which adds up to
// 0.03 / 0.65 / ln 10 = 0.02. The beds are the same in the truth and in the calibration
// (seeds 1-4), so the seeds' spread does not enter. 0.085 in all; the true β
// is 0.3. Cost: about 2 minutes on 2 cores (label slow).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "rig/calibration/twin_params.hpp"
#include "rig/calibration/twin_setup.hpp"
#include "rig/calibration/workflows.hpp"
#include "rig/common/descriptive.hpp"
#include "rig/common/method.hpp"
#include "rig/common/reference.hpp"
#include "rig/db/store.hpp"
#include "rig/sim/twin.hpp"

namespace fs = std::filesystem;
using namespace rig;

namespace {

constexpr double kTrueBeta = 0.3, kTrueG = 2.5e6, kDgamma = 0.6, kF0 = -0.45;
constexpr double kTolerance = 0.085;

calibration::TwinOptions quick_twin() {
  calibration::TwinOptions t;
  t.extraction_speedup = 10;       // validated as quasi-static (sim/README.md)
  t.extraction_window_mm = 10;     // the calibration's default window, for the truth too
  t.threads = 2;
  return t;
}

// The truth: the calibrated parameter set of sandy loam with known G, Δγ, f0 (soil and tool)
// and β, replayed at `speed` on seeds 1-4.
db::ReferenceSeries truth_at(double speed, const std::vector<std::uint64_t>& seeds) {
  const calibration::ToolParameters tool{kDgamma, kF0, false, kTrueG, std::nullopt, kTrueBeta, 500.0 / 60.0 / 32.0};
  const auto spec = common::reference_specimen("sandy loam", 15);
  // As the calibration runs the twin: beds settled with the texture's set, replays with the
  // tool parameters on them.
  const auto batch =
      calibration::run_condition("sandy loam", spec, common::paper_method_at_speed(speed), quick_twin(), tool, seeds);
  EXPECT_TRUE(batch.failed.empty());
  std::vector<double> comp, adh;
  for (const auto& r : batch.runs) {
    comp.push_back(r.peaks.compressive_n);
    adh.push_back(r.peaks.adhesive_n);
  }
  db::ReferenceSeries s;
  s.texture = "sandy loam";
  s.water_content_pct = 15;
  s.penetration_speed_mm_min = speed;
  s.extraction_speed_mm_min = 5;
  s.compressive_n = common::summarize(comp).mean;
  s.adhesive_n = common::summarize(adh).mean;
  s.n = static_cast<int>(seeds.size());
  s.source = "twin truth beta 0.3";
  s.kind = "reference";
  return s;
}

}  // namespace

TEST(EndToEnd, CalibrationAtTwoSpeedsRecoversTheTwinsOwnRateExponent) {
  static_assert(kTolerance < kTrueBeta / 2, "the test must be able to tell beta = 0 from the truth");
  const fs::path dir = fs::temp_directory_path() / ("rig_e2e_rate_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto store = db::Store::open((dir / "t.db").string());
  const std::vector<std::uint64_t> seeds{1, 2, 3, 4};
  const auto fast = truth_at(500, seeds), slow = truth_at(50, seeds);
  // The law at work in the truth: compression at 50 mm/min well below 500's (G × 0.5 there).
  ASSERT_LT(slow.compressive_n, 0.8 * fast.compressive_n) << slow.compressive_n << " vs " << fast.compressive_n;
  store.add_reference_series({fast, slow});

  calibration::CalibrateOptions o;
  o.name = "recovery";
  o.speed_mm_min = 500;
  o.other_speeds_mm_min = {50};
  o.seeds = seeds.size();
  o.source = "reference";
  o.twin = quick_twin();
  o.twin.set = {};
  // Δγ and f0 pinned to the truth's. With them on the soil's contacts they carry part of the
  // compression, so β depends on them: left free, the 4-seed adhesion search ended at
  // (1.0 J/m², −0.40 N) and gave β = 0.218, at (1.0, −0.54) β = 0.258 (measured). This test is
  // about the rate law's recovery; the adhesion's is the bar test's.
  o.search.bounds.surface_energy_min_j_m2 = o.search.bounds.surface_energy_max_j_m2 = kDgamma;
  o.search.bounds.pull_off_min_n = o.search.bounds.pull_off_max_n = kF0;
  o.search.max_evaluations_per_condition = 1;
  o.search.rel_tol = 0.05;
  o.compression.first_shear_modulus_pa = 1.5e6;  // not the truth: the search has to find it
  std::ostringstream log;
  const auto cal = calibration::run_calibration(store, o, log);
  std::cout << log.str();

  ASSERT_EQ(cal.conditions.size(), 1u) << log.str();
  const auto& k = cal.conditions.front();
  ASSERT_TRUE(k.rate) << log.str();
  EXPECT_NEAR(k.rate->exponent, kTrueBeta, kTolerance) << log.str();
  // G itself is not compared with the truth: with Δγ and f0 on the soil's contacts too, another
  // (Δγ, f0) of the same adhesion comes with another G. β is a ratio of stiffnesses at one
  // (Δγ, f0) and does not depend on which.
  ASSERT_TRUE(k.bed_shear_modulus_pa);
  ASSERT_EQ(cal.speeds_mm_min, (std::vector<double>{50, 500}));
  // The mapping and the replay's parameters carry it.
  const auto tool = cal.at("sandy loam", 15);
  ASSERT_TRUE(tool.rate_exponent);
  EXPECT_DOUBLE_EQ(*tool.rate_exponent, k.rate->exponent);
  fs::remove_all(dir);
}
