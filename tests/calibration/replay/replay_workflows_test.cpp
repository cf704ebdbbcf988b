// The parts of rig::calibration that need the store but not long simulations: import-reference
// round trip, measured conditions, the twin set-up, the curve comparison.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rig/db/store.hpp"
#include "rig/common/reference.hpp"
#include "rig/calibration/workflows.hpp"
#include "synthetic_trial.hpp"

namespace fs = std::filesystem;
using namespace rig::calibration;

namespace {

struct TempDb {
  fs::path dir;
  TempDb() {
    dir = fs::temp_directory_path() / ("rig_replay_test_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~TempDb() { fs::remove_all(dir); }
  std::string db() const { return (dir / "t.db").string(); }
};

}  // namespace

namespace {
// Every row of a shipped force table is one stored series of `source` with its values.
void expect_table_stored(const std::vector<rig::db::ReferenceSeries>& stored, const char* file, const char* source,
                         double speed_mm_min) {
  const auto table = rig::common::parse_force_table(rig::common::reference_csv(file), file);
  ASSERT_EQ(table.size(), 12u);
  for (const auto& row : table) {
    std::size_t found = 0;
    for (const auto& r : stored)
      if (r.source == source && r.texture == row.texture && r.water_content_pct == row.water_content_pct) {
        ++found;
        EXPECT_DOUBLE_EQ(r.adhesive_n, row.adhesive_n);
        EXPECT_DOUBLE_EQ(r.compressive_n, row.compressive_n);
        EXPECT_DOUBLE_EQ(r.penetration_speed_mm_min, speed_mm_min);
        EXPECT_DOUBLE_EQ(r.extraction_speed_mm_min, 5.0);
        EXPECT_EQ(r.kind, "reference");
        EXPECT_FALSE(r.adhesive_sd_n.has_value());
        EXPECT_EQ(r.n.value_or(-1), 10);
      }
    EXPECT_EQ(found, 1u) << source << ": " << row.texture << " " << row.water_content_pct;
  }
}
}  // namespace

// import-reference stores the paper's Table 10 (500 mm/min) and Table 11 (50 mm/min), each
// as 12 series of its own source; the measured conditions at one speed are that speed's
// table only (what `rig calibrate --speed 500` and `rig validate --speed 50` select).
TEST(ImportReference, RoundTripsTables10And11AndIsIdempotent) {
  TempDb t;
  auto store = rig::db::Store::open(t.db());
  std::ostringstream log;
  EXPECT_EQ(import_reference(store, {}, log), 24u);
  EXPECT_EQ(import_reference(store, {}, log), 24u);  // same values: no duplicates, no error
  EXPECT_NE(log.str().find("12 series from paper Table 10"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("12 series from paper Table 11"), std::string::npos) << log.str();
  const auto rs = store.list_reference_series();
  ASSERT_EQ(rs.size(), 24u);
  expect_table_stored(rs, "forces_500mm_min.csv", "paper Table 10", 500);
  expect_table_stored(rs, "forces_50mm_min.csv", "paper Table 11", 50);
  EXPECT_EQ(store.list_reference_series("paper Table 11").size(), 12u);
  // Nothing else was created: reference data are not trials.
  EXPECT_TRUE(store.list_trials().empty());
  for (const auto& [speed, source] : {std::pair{500.0, "paper Table 10"}, std::pair{50.0, "paper Table 11"}}) {
    const auto m = measured_conditions(store, speed);
    ASSERT_EQ(m.size(), 12u) << speed;
    for (const auto& c : m) {
      EXPECT_FALSE(c.from_trials);
      EXPECT_EQ(c.source, source);
      EXPECT_DOUBLE_EQ(c.penetration_speed_mm_min, speed);
      EXPECT_EQ(c.specimen.texture, c.texture);
      EXPECT_DOUBLE_EQ(c.specimen.water_content_pct, c.water_content_pct);
    }
  }
  EXPECT_TRUE(measured_conditions(store, 250.0).empty());
}

TEST(ImportReference, LoadsHeldOutTablesAndReportsBadOnes) {
  TempDb t;
  const auto held = t.dir / "held.csv";
  std::ofstream(held) << "texture,water_content_pct,penetration_speed_mm_min,extraction_speed_mm_min,"
                         "compressive_force_N,adhesive_force_N,adhesive_sd_N,n\n"
                         "loam,20,250,5,30.5,1.70,0.12,10\n";
  auto store = rig::db::Store::open(t.db());
  std::ostringstream log;
  EXPECT_EQ(import_reference(store, {held.string()}, log), 25u);  // Tables 10 and 11 + 1
  const auto m = measured_conditions(store, 250.0);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_DOUBLE_EQ(m[0].adhesive_n.sd, 0.12);
  EXPECT_EQ(m[0].adhesive_n.n, 10u);
  const auto bad = t.dir / "bad.csv";
  std::ofstream(bad) << "texture,water_content_pct\nloam,x\n";
  EXPECT_THROW(import_reference(store, {bad.string()}, log), std::runtime_error);
}

TEST(MeasuredConditions, ASeriesWithNoSpecimenForTheTwinSaysWhyAndKeepsItsMeasurements) {
  TempDb t;
  const auto held = t.dir / "held.csv";
  std::ofstream(held) << "texture,water_content_pct,penetration_speed_mm_min,extraction_speed_mm_min,"
                         "compressive_force_N,adhesive_force_N\n"
                         "loam,30,250,5,30.5,1.70\n"
                         "loam,17.5,250,5,31.0,1.60\n";
  auto store = rig::db::Store::open(t.db());
  std::ostringstream log;
  ASSERT_EQ(import_reference(store, {held.string()}, log), 26u);  // Tables 10 and 11 + 2
  const auto m = measured_conditions(store, 250.0);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_DOUBLE_EQ(m[0].water_content_pct, 17.5);
  EXPECT_TRUE(m[0].specimen_error.empty()) << m[0].specimen_error;
  EXPECT_NE(m[0].specimen.label.find("interpolated"), std::string::npos);
  EXPECT_DOUBLE_EQ(m[1].adhesive_n.mean, 1.70);  // the measurements stay, for the report
  EXPECT_NE(m[1].specimen_error.find(held.string()), std::string::npos) << m[1].specimen_error;
  EXPECT_NE(m[1].specimen_error.find("covers 10-25 %"), std::string::npos) << m[1].specimen_error;
  for (const auto& c : measured_conditions(store, 500.0)) EXPECT_TRUE(c.specimen_error.empty()) << c.specimen_error;
}

// rig calibrate and rig validate take their measured series from measured_conditions: an
// excluded trial leaves it (and is named in its source), an included one comes back, and
// stored trials still win over the reference series of the same condition.
TEST(MeasuredConditions, AnExcludedTrialLeavesTheSeriesCalibrationAndValidationUse) {
  TempDb t;
  auto store = rig::db::Store::open(t.db());
  std::ostringstream log;
  import_reference(store, {}, log);
  const auto sp = store.add_specimen(rig::common::reference_specimen("sandy loam", 10));
  const auto m = store.ensure_method(*rig::common::find_builtin_method("paper-500"));
  std::vector<rig::db::Id> ids;
  for (double a : {1.0, 1.5, 5.0}) {  // the third one's adhesion is an outlier
    const auto id = store.begin_trial(rig::test::start(sp, m));
    rig::test::store_raw(store, id, rig::test::synthetic_trial(2.0, a).raw);
    store.complete_trial(id);
    ids.push_back(id);
  }
  auto sandy_loam_10 = [&] {
    for (const auto& c : measured_conditions(store, 500.0, "auto"))
      if (c.texture == "sandy loam" && c.water_content_pct == 10.0) return c;
    throw std::runtime_error("no sandy loam 10 % condition");
  };
  EXPECT_NEAR(sandy_loam_10().adhesive_n.mean, 2.5, 1e-9);
  EXPECT_EQ(sandy_loam_10().selection_note, "");  // one series at the condition: nothing to choose
  store.exclude_trial(ids[2], "cone hit a stone");
  auto c = sandy_loam_10();
  EXPECT_TRUE(c.from_trials);
  EXPECT_EQ(c.trial_ids, (std::vector<rig::db::Id>{ids[0], ids[1]}));
  EXPECT_EQ(c.adhesive_replicates, (std::vector<double>{1.0, 1.5}));
  EXPECT_NEAR(c.adhesive_n.mean, 1.25, 1e-9);
  EXPECT_NE(c.source.find("excluded " + std::to_string(ids[2])), std::string::npos) << c.source;
  // Every trial excluded: the condition falls back to the paper's Table 10 series.
  store.exclude_trial(ids[0], "x");
  store.exclude_trial(ids[1], "x");
  c = sandy_loam_10();
  EXPECT_FALSE(c.from_trials);
  EXPECT_EQ(c.source, "paper Table 10");
  for (auto id : ids) store.include_trial(id);
  EXPECT_EQ(sandy_loam_10().trial_ids.size(), 3u);
}

namespace {

// paper-500 with another depth (and name): the paper's speed, not the paper's protocol.
rig::common::TestMethod paper_500_at_depth(const std::string& name, double depth_mm) {
  auto m = *rig::common::find_builtin_method("paper-500");
  m.name = name;
  m.penetration_depth_mm = depth_mm;
  return m;
}

std::vector<rig::db::Id> add_trials(rig::db::Store& store, rig::db::Id specimen, rig::db::Id method,
                                    const std::vector<double>& adhesions) {
  std::vector<rig::db::Id> ids;
  for (double a : adhesions) {
    const auto id = store.begin_trial(rig::test::start(specimen, method));
    rig::test::store_raw(store, id, rig::test::synthetic_trial(2.0, a).raw);
    store.complete_trial(id);
    ids.push_back(id);
  }
  return ids;
}

}  // namespace

// Two methods at one texture, water content and speed are two series: both are listed
// (measured_series, what the report shows), and the calibration's condition is the series
// of the paper's protocol (30 mm, 5 mm/min out) even when the other has more trials, with a
// note naming the series left out.
TEST(MeasuredConditions, TwoMethodsAtOneConditionAreTwoSeriesAndThePaperProtocolIsCalibrated) {
  TempDb t;
  auto store = rig::db::Store::open(t.db());
  std::ostringstream log;
  import_reference(store, {}, log);
  const auto sp = store.add_specimen(rig::common::reference_specimen("sandy loam", 10));
  const auto paper = add_trials(store, sp, store.ensure_method(*rig::common::find_builtin_method("paper-500")), {1.0, 1.5});
  const auto deep = add_trials(store, sp, store.ensure_method(paper_500_at_depth("paper-500-deep", 40)), {3.0, 3.2, 3.4});

  const auto all = measured_series(store, 500.0);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].method_name, "paper-500");
  EXPECT_DOUBLE_EQ(all[0].penetration_depth_mm, 30);
  EXPECT_EQ(all[0].trial_ids, paper);
  EXPECT_TRUE(follows_paper_protocol(all[0]));
  EXPECT_EQ(all[1].method_name, "paper-500-deep");
  EXPECT_DOUBLE_EQ(all[1].penetration_depth_mm, 40);
  EXPECT_EQ(all[1].trial_ids, deep);
  EXPECT_FALSE(follows_paper_protocol(all[1]));

  for (const char* source : {"trials", "auto"}) {
    std::vector<MeasuredCondition> sandy;
    for (auto& c : measured_conditions(store, 500.0, source))
      if (c.texture == "sandy loam" && c.water_content_pct == 10.0) sandy.push_back(c);
    ASSERT_EQ(sandy.size(), 1u) << source;
    const auto& c = sandy.front();
    EXPECT_EQ(c.method_name, "paper-500") << source;
    EXPECT_EQ(c.trial_ids, paper) << source;
    EXPECT_NEAR(c.adhesive_n.mean, 1.25, 1e-9);
    const std::string left_out = "left out trials " + std::to_string(deep[0]) + "," + std::to_string(deep[1]) + "," +
                                 std::to_string(deep[2]) + " (paper-500-deep v1, 40 mm deep";
    EXPECT_NE(c.selection_note.find(left_out), std::string::npos) << c.selection_note;
    EXPECT_NE(c.selection_note.find("took trials " + std::to_string(paper[0]) + "," + std::to_string(paper[1]) +
                                    " (paper-500 v1, 30 mm deep"),
              std::string::npos)
        << c.selection_note;
    EXPECT_NE(c.selection_note.find("follows the paper's protocol"), std::string::npos) << c.selection_note;
  }
}

// No series of the paper's protocol at the condition: the largest is taken, and the note
// says that none follows the protocol and which series was left out.
TEST(MeasuredConditions, WithoutThePaperProtocolTheLargestSeriesIsTakenAndTheNoteSaysSo) {
  TempDb t;
  auto store = rig::db::Store::open(t.db());
  const auto sp = store.add_specimen(rig::common::reference_specimen("loam", 20));
  const auto shallow = add_trials(store, sp, store.ensure_method(paper_500_at_depth("shallow", 20)), {1.0});
  const auto deep = add_trials(store, sp, store.ensure_method(paper_500_at_depth("deep", 40)), {2.0, 2.2});
  const auto m = measured_conditions(store, 500.0, "trials");
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].method_name, "deep");
  EXPECT_EQ(m[0].trial_ids, deep);
  EXPECT_NE(m[0].selection_note.find("none follows the paper's protocol"), std::string::npos) << m[0].selection_note;
  EXPECT_NE(m[0].selection_note.find("left out trial " + std::to_string(shallow[0]) + " (shallow v1, 20 mm deep"),
            std::string::npos)
      << m[0].selection_note;
  EXPECT_EQ(measured_series(store, 500.0).size(), 2u);
  EXPECT_TRUE(measured_series(store, 50.0).empty());
}

// rig calibrate on a condition with two methods' series: the twin is fitted to the paper
// protocol's series (the smaller here), and the run says and stores which series it left
// out. Kept cheap: one seed, one evaluation, 1 mm of extraction, no compression fit (~4 s).
TEST(Calibrate, TakesThePaperProtocolsSeriesAndNamesTheOneLeftOut) {
  TempDb t;
  auto store = rig::db::Store::open(t.db());
  const auto sp = store.add_specimen(rig::common::reference_specimen("loam", 20));
  const auto paper = add_trials(store, sp, store.ensure_method(*rig::common::find_builtin_method("paper-500")), {1.0});
  const auto deep = add_trials(store, sp, store.ensure_method(paper_500_at_depth("paper-500-deep", 40)), {3.0, 3.2});
  CalibrateOptions o;
  o.name = "two-methods";
  o.source = "trials";
  o.seeds = 1;
  o.search.max_evaluations_per_condition = 1;
  o.fit_compression = false;
  o.twin.extraction_window_mm = 1;
  std::ostringstream out;
  const auto c = run_calibration(store, o, out);
  ASSERT_EQ(c.conditions.size(), 1u);
  EXPECT_EQ(c.conditions[0].source.rfind("trials " + std::to_string(paper[0]) + " (paper-500 v1", 0), 0u)
      << c.conditions[0].source;
  EXPECT_DOUBLE_EQ(c.conditions[0].adhesive_exp_n, 1.0);
  const std::string left_out =
      "left out trials " + std::to_string(deep[0]) + "," + std::to_string(deep[1]) + " (paper-500-deep v1, 40 mm deep";
  EXPECT_NE(out.str().find("calibrate: loam 20 % at 500 mm/min has 2 series: took trial " + std::to_string(paper[0])),
            std::string::npos)
      << out.str();
  EXPECT_NE(out.str().find(left_out), std::string::npos) << out.str();
  const auto stored = load_calibration(store, "two-methods");
  ASSERT_EQ(stored.notes.size(), 1u);
  EXPECT_NE(stored.notes[0].find(left_out), std::string::npos) << stored.notes[0];
}

// After import-reference (Tables 10 and 11), `rig calibrate --speed 500 --speed 50
// --adhesion-target mean` takes Table 10 as the reference speed's series (its compression, its
// source) and fits Δγ, f0 to the mean of both tables' adhesion. Without the compression fit β cannot be fitted, and the
// header says so. Kept cheap: loam only, one seed, one evaluation, 1 mm of extraction.
TEST(Calibrate, AtTwoSpeedsTable10IsTheReferenceAndTheAdhesionTargetIsBothTables) {
  TempDb t;
  auto store = rig::db::Store::open(t.db());
  std::ostringstream log;
  ASSERT_EQ(import_reference(store, {}, log), 24u);
  CalibrateOptions o;
  o.name = "t10-t11";
  o.speed_mm_min = 500;
  o.other_speeds_mm_min = {50};
  o.adhesion_target = CalibrateOptions::AdhesionTarget::mean_of_speeds;
  o.textures = {"loam"};
  o.seeds = 1;
  o.search.max_evaluations_per_condition = 1;
  o.fit_compression = false;
  o.twin.extraction_window_mm = 1;
  std::ostringstream out;
  const auto c = run_calibration(store, o, out);
  const auto t10 = rig::common::parse_force_table(rig::common::reference_csv("forces_500mm_min.csv"), "t10");
  const auto t11 = rig::common::parse_force_table(rig::common::reference_csv("forces_50mm_min.csv"), "t11");
  ASSERT_EQ(c.conditions.size(), 4u) << out.str();
  for (const auto& k : c.conditions) {
    EXPECT_EQ(k.source, "paper Table 10");
    EXPECT_FALSE(k.rate) << "beta without a compression fit";
    int found = 0;
    for (const auto& row : t10)
      for (const auto& slow : t11)
        if (row.texture == k.texture && row.water_content_pct == k.water_content_pct &&
            slow.texture == k.texture && slow.water_content_pct == k.water_content_pct) {
          ++found;
          EXPECT_DOUBLE_EQ(k.adhesive_exp_n, (row.adhesive_n + slow.adhesive_n) / 2);
          EXPECT_DOUBLE_EQ(k.compressive_exp_n, row.compressive_n);
        }
    EXPECT_EQ(found, 1) << k.texture << " " << k.water_content_pct;
  }
  EXPECT_NE(out.str().find("50 mm/min (12 series)"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("needs the compression fit"), std::string::npos) << out.str();
  EXPECT_EQ(c.speeds_mm_min, (std::vector<double>{50, 500}));
}

TEST(TwinSetup, AppliesCalibratedValuesToTheChosenContacts) {
  TwinOptions o;
  const ToolParameters tool{0.42, -0.33, false, std::nullopt, std::nullopt, std::nullopt, 0.0};
  auto soil = twin_params_for("loam", o, tool);
  EXPECT_EQ(soil.name, "cohesive");
  EXPECT_DOUBLE_EQ(soil.particle_tool.surface_energy_j_m2, 0.42);
  EXPECT_DOUBLE_EQ(soil.particle_particle.pull_off_force_n, -0.33);
  o.apply_to = ApplyTo::tool;
  auto t = twin_params_for("sandy loam", o, tool);
  EXPECT_EQ(t.name, "sandy-loam");
  EXPECT_DOUBLE_EQ(t.particle_tool.pull_off_force_n, -0.33);
  EXPECT_NE(t.particle_particle.pull_off_force_n, -0.33);
  EXPECT_THROW(parse_apply_to("both"), std::invalid_argument);
  TwinOptions s;
  s.set = {"numerics.rayleigh_fraction=0.1"};
  EXPECT_DOUBLE_EQ(twin_params_for("loam", s).numerics.rayleigh_fraction, 0.1);
  s.set = {"nonsense"};
  EXPECT_THROW(twin_params_for("loam", s), std::invalid_argument);
  EXPECT_EQ(rig::common::paper_method_at_speed(250).name, "paper-250");
  EXPECT_EQ(rig::common::paper_method_at_speed(100).penetration_speed_mm_min, 100);
}

TEST(CompareCurves, InterpolatesPhaseByPhase) {
  using rig::common::Phase;
  rig::common::Curve meas, sim;
  // Penetration: measured F = 2 d at d = 0..10; simulated F = 2 d + 1 at d = 0, 2, ..., 10.
  for (int d = 0; d <= 10; ++d) meas.push_back({0, double(d), 2.0 * d, Phase::penetration});
  for (int d = 0; d <= 10; d += 2) sim.push_back({0, double(d), 2.0 * d + 1, Phase::penetration});
  // Extraction: measured -0.5 everywhere, simulated -0.5 + 0 (exact) at d = 10 .. 0.
  for (int d = 10; d >= 0; --d) meas.push_back({0, double(d), -0.5, Phase::extraction});
  for (int d = 10; d >= 0; d -= 5) sim.push_back({0, double(d), -0.5, Phase::extraction});
  const auto r = compare_curves(meas, sim);
  EXPECT_EQ(r.points, 22u);
  // 11 penetration points off by 1 N, 11 extraction points exact: RMSE = sqrt(11/22).
  EXPECT_NEAR(r.rmse_n, std::sqrt(0.5), 1e-12);
}

TEST(TwinEnvelope, RmsePerPhaseIsAgainstTheSeedMean) {
  using rig::common::Phase;
  rig::common::Curve low, high, meas;
  // Seeds: penetration 2 d and 2 d + 2 (mean 2 d + 1) at d = 0..10; extraction -0.5 and -1.5
  // (mean -1) at d = 10..0.
  for (int d = 0; d <= 10; ++d) {
    low.push_back({0, double(d), 2.0 * d, Phase::penetration});
    high.push_back({0, double(d), 2.0 * d + 2, Phase::penetration});
  }
  for (int d = 10; d >= 0; --d) {
    low.push_back({0, double(d), -0.5, Phase::extraction});
    high.push_back({0, double(d), -1.5, Phase::extraction});
  }
  // Measured: the mean +- 0.5 N alternately at every half millimetre (RMSE 0.5), a hold
  // sample far off (not in either branch), extraction 0.3 N below the mean (RMSE 0.3) and
  // one extraction sample past the seeds' depths (not counted: no extrapolation).
  for (int k = 0; k <= 20; ++k) meas.push_back({0, 0.5 * k, 2.0 * 0.5 * k + 1 + (k % 2 ? 0.5 : -0.5), Phase::penetration});
  meas.push_back({0, 10, -50, Phase::hold});
  meas.push_back({0, 12, -1.3, Phase::extraction});
  for (int k = 20; k >= 0; --k) meas.push_back({0, 0.5 * k, -1.3, Phase::extraction});
  const auto e = twin_envelope(meas, {low, high}, 0.1);
  ASSERT_EQ(e.penetration.depth_mm.size(), 101u);
  EXPECT_EQ(e.penetration.curves, 2u);
  EXPECT_NEAR(e.penetration.min_n[50], 10.0, 1e-12);  // 5 mm: 10 and 12 N
  EXPECT_NEAR(e.penetration.max_n[50], 12.0, 1e-12);
  EXPECT_NEAR(e.extraction.min_n[7], -1.5, 1e-12);
  EXPECT_NEAR(e.extraction.max_n[7], -0.5, 1e-12);
  EXPECT_EQ(e.penetration_rmse.points, 21u);
  EXPECT_NEAR(e.penetration_rmse.rmse_n, 0.5, 1e-9);
  EXPECT_EQ(e.extraction_rmse.points, 21u);
  EXPECT_NEAR(e.extraction_rmse.rmse_n, 0.3, 1e-9);
}

TEST(TwinEnvelope, RmseInterpolatesTheCurveBetweenGridDepthsAndNeedsTwoPoints) {
  using rig::common::Phase;
  // Curve F = 10 d on depths 0, 1, 2; measured at 0.25 and 1.5 mm with F = 0: errors 2.5, 15.
  const std::vector<double> depth{0, 1, 2}, force{0, 10, 20};
  const rig::common::Curve meas{{0, 0.25, 0, Phase::penetration}, {0, 1.5, 0, Phase::penetration},
                                {0, 1.0, 0, Phase::extraction}};
  const auto r = rmse_against(meas, Phase::penetration, depth, force);
  EXPECT_EQ(r.points, 2u);
  EXPECT_NEAR(r.rmse_n, std::sqrt((2.5 * 2.5 + 15.0 * 15.0) / 2), 1e-12);
  EXPECT_EQ(rmse_against(meas, Phase::penetration, {1.0}, {10.0}).points, 0u);
  EXPECT_EQ(rmse_against(meas, Phase::extraction, depth, force).rmse_n, 10.0);
}
