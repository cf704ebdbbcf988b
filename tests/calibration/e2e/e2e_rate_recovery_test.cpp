// Parameter recovery of the rate law: series made by the twin itself with a known β at 500
// and 50 mm/min (the 50 mm/min one replayed at its own speed, as `rig replay` does), stored as
// reference series, then `run_calibration` at both speeds on the same beds. β must come back
// within what the calibration's own tolerances allow, and a calibration that ignored the slow
// speed (β = 0) or took the wrong law would fail: the tolerance is far below the true β.
//
// The tolerance, stated: the compression search stops at 5 % of the seed mean at the reference
// speed, and β is ln(F_50 / F̄_500) / ln(1/10) on the twin's seed mean F̄_500 there
// (rate_fit.hpp), so 5 % of force moves β by up to ln(1.05) / ln 10 = 0.021. The truth's
// slow series is replayed at its own speed and the calibration's law is applied to the
// reference speed's replays: the skeleton's own rate dependence (3 % between 50 and
// 500 mm/min on the same beds, sim/README.md "Rate law") adds up to ln(1.03) / ln 10 = 0.013.
// The beds are the same in the truth and in the calibration (seeds 1-4), so the seeds'
// spread does not enter. 0.035 in all; the true β is 0.3. Cost: about 1 minute on 2 cores
// (label slow).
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
constexpr double kTolerance = 0.035;

calibration::TwinOptions quick_twin() {
  calibration::TwinOptions t;
  t.extraction_speedup = 10;       // validated as quasi-static (sim/README.md)
  t.extraction_window_mm = 10;     // the calibration's default window, for the truth too
  t.threads = 2;
  return t;
}

// The truth: the calibrated parameter set of sandy loam with known G, Δγ, f0 (soil and tool)
// and β on the compressive resistance, replayed at `speed` on seeds 1-4.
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
  // The law at work in the truth: compression at 50 mm/min well below 500's (× 0.5 there),
  // the adhesion the same beds' at both speeds (the law leaves the pull).
  ASSERT_LT(slow.compressive_n, 0.8 * fast.compressive_n) << slow.compressive_n << " vs " << fast.compressive_n;
  EXPECT_NEAR(slow.adhesive_n, fast.adhesive_n, 0.25 * fast.adhesive_n);
  store.add_reference_series({fast, slow});

  calibration::CalibrateOptions o;
  o.name = "recovery";
  o.speed_mm_min = 500;
  o.other_speeds_mm_min = {50};
  o.seeds = seeds.size();
  o.source = "reference";
  o.twin = quick_twin();
  o.twin.set = {};
  // Δγ and f0 pinned to the truth's, so one evaluation is enough: this test is about the rate
  // law's recovery; the adhesion's is the bar test's. (β does not depend on them: it is the
  // measured compression over the twin's at whatever G matches the reference speed.)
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
  // G is the truth's within the search's 5 % of force (F ∝ G^0.65: about 8 % of G).
  ASSERT_TRUE(k.bed_shear_modulus_pa);
  EXPECT_NEAR(*k.bed_shear_modulus_pa, kTrueG, 0.1 * kTrueG);
  EXPECT_EQ(cal.rate_acts_on, sim::RateLaw::compressive_resistance);
  ASSERT_EQ(cal.speeds_mm_min, (std::vector<double>{50, 500}));
  // The mapping and the replay's parameters carry it.
  const auto tool = cal.at("sandy loam", 15);
  ASSERT_TRUE(tool.rate_exponent);
  EXPECT_DOUBLE_EQ(*tool.rate_exponent, k.rate->exponent);
  fs::remove_all(dir);
}
