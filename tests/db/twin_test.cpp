// Store, the twin's tables (schema v2): reference series, simulation runs, calibrations.
#include <SQLiteCpp/Exception.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "synthetic_trial.hpp"
#include "rig/common/reference.hpp"
#include "rig/test/temp_dir.hpp"
#include "rig/db/store.hpp"

namespace rig::db {
namespace {

class TwinTest : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    store_ = std::make_unique<Store>(Store::open(path("t.db")));
  }
  Store& s() { return *store_; }
  std::unique_ptr<Store> store_;
};

ReferenceSeries table10_sl10() {
  ReferenceSeries r;
  r.texture = "sandy loam";
  r.water_content_pct = 10;
  r.penetration_speed_mm_min = 500;
  r.extraction_speed_mm_min = 5;
  r.compressive_n = 47.269;  // paper Table 10
  r.adhesive_n = 0.196;
  r.source = "paper Table 10";
  return r;
}

// A batch (rig import-reference: every file given) is one transaction: a refused row late
// in it leaves nothing of the rows before it, nor their audit entries.
TEST_F(TwinTest, AReferenceBatchIsStoredWhollyOrNotAtAll) {
  const auto r = table10_sl10();
  auto other_file = r;
  other_file.source = "held-out.csv";
  auto conflicting = other_file;
  conflicting.compressive_n = 50.0;
  const auto audit_before = s().audit_log().size();
  EXPECT_THROW(s().add_reference_series(std::vector<ReferenceSeries>{r, other_file, conflicting}), StoreError);
  EXPECT_TRUE(s().list_reference_series().empty());
  EXPECT_EQ(s().audit_log().size(), audit_before);
  const auto ids = s().add_reference_series(std::vector<ReferenceSeries>{r, other_file});
  ASSERT_EQ(ids.size(), 2u);
  EXPECT_EQ(s().list_reference_series().size(), 2u);
}

TEST_F(TwinTest, ReferenceSeriesAreImmutableAndIdempotent) {
  const auto r = table10_sl10();
  const Id a = s().add_reference_series(r);
  EXPECT_EQ(s().add_reference_series(r), a);
  auto changed = r;
  changed.adhesive_n = 0.2;
  EXPECT_THROW(s().add_reference_series(changed), StoreError);
  auto with_sd = r;
  with_sd.water_content_pct = 15;
  with_sd.compressive_sd_n = 3.5;
  with_sd.n = 10;
  s().add_reference_series(with_sd);
  const auto all = s().list_reference_series("paper Table 10");
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].kind, "reference");
  EXPECT_DOUBLE_EQ(all[0].compressive_n, 47.269);
  EXPECT_FALSE(all[0].compressive_sd_n);
  EXPECT_FALSE(all[0].n);
  EXPECT_DOUBLE_EQ(*all[1].compressive_sd_n, 3.5);
  EXPECT_EQ(*all[1].n, 10);
  EXPECT_TRUE(s().list_reference_series("somewhere else").empty());
  EXPECT_EQ(s().list_reference_series().size(), 2u);
  EXPECT_THROW(s().sql().exec("UPDATE reference_series SET adhesive_n = 9"), SQLite::Exception);
  auto nosource = r;
  nosource.source.clear();
  EXPECT_THROW(s().add_reference_series(nosource), StoreError);
}

TEST_F(TwinTest, SimulationRunWithCurveRoundTrip) {
  const Id m = s().ensure_method(*common::find_builtin_method("paper-500"));
  const Id sp = s().add_specimen(common::reference_specimen("sandy loam", 10));
  const Id trial = s().begin_trial(test::start(sp, m));
  SimulationRun r;
  r.trial_id = trial;
  r.purpose = "replay";
  r.texture = "sandy loam";
  r.water_content_pct = 10;
  r.method_id = m;
  r.parameters_json = R"({"surface_energy_j_m2":0.12,"pull_off_force_n":-0.02})";
  r.seed = 0xFFFFFFFFFFFFFFF1ull;  // above INT64_MAX: stored as its bits
  r.wall_s = 12.5;
  r.compressive_n = 49.69;
  r.adhesive_n = 0.184;
  for (int i = 0; i < 50; ++i)
    r.curve.push_back({i * 0.1, i * 0.6, i < 25 ? 2.0 * i : -0.1 * (i - 25),
                       i < 25 ? common::Phase::penetration : common::Phase::extraction});
  const Id id = s().add_simulation_run(r);
  const auto back = s().simulation_run(id);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->trial_id, trial);
  EXPECT_EQ(back->seed, r.seed);
  EXPECT_EQ(back->purpose, "replay");
  EXPECT_FALSE(back->build_id.empty());
  EXPECT_DOUBLE_EQ(back->adhesive_n, 0.184);
  ASSERT_EQ(back->curve.size(), 50u);
  EXPECT_EQ(back->curve[49].force_n, r.curve[49].force_n);
  EXPECT_EQ(back->curve[49].phase, common::Phase::extraction);
  EXPECT_EQ(s().list_simulation_runs(trial).size(), 1u);
  EXPECT_TRUE(s().list_simulation_runs(trial)[0].curve.empty());
  EXPECT_EQ(s().list_simulation_runs(trial, true)[0].curve.size(), 50u);
  EXPECT_TRUE(s().list_simulation_runs(trial + 1).empty());
  // Without a trial (calibration runs) and with a bad method id.
  r.trial_id.reset();
  r.curve.clear();
  s().add_simulation_run(r);
  EXPECT_EQ(s().list_simulation_runs().size(), 2u);
  r.method_id = 999;
  EXPECT_THROW(s().add_simulation_run(r), SQLite::Exception);  // foreign key
}

TEST_F(TwinTest, CalibrationsAreImmutableWithOneActive) {
  EXPECT_FALSE(s().active_calibration());
  s().add_calibration("cal-a", R"({"conditions":[{"texture":"loam","water_content_pct":10,"surface_energy_j_m2":0.14}]})");
  s().add_calibration("cal-b", R"({"conditions":[]})");
  EXPECT_THROW(s().add_calibration("cal-a", R"({"conditions":[]})"), StoreError);
  EXPECT_THROW(s().add_calibration("cal-c", "[]"), StoreError);
  EXPECT_THROW(s().set_active_calibration("nope"), StoreError);
  s().set_active_calibration("cal-a");
  EXPECT_EQ(s().active_calibration()->name, "cal-a");
  s().set_active_calibration("cal-b");
  const auto act = s().active_calibration();
  ASSERT_TRUE(act);
  EXPECT_EQ(act->name, "cal-b");
  EXPECT_TRUE(act->active);
  const auto all = s().list_calibrations();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_FALSE(all[0].active);
  EXPECT_NE(all[0].payload_json.find("0.14"), std::string::npos);
  EXPECT_THROW(s().sql().exec("UPDATE calibrations SET payload = '{}'"), SQLite::Exception);
}

// A calibration and its runs are stored together or not at all (a resumed campaign stores
// each run once); the payload is built from the runs' ids.
TEST_F(TwinTest, CalibrationWithItsRunsIsAllOrNothing) {
  SimulationRun r;
  r.purpose = "calibrate";
  r.texture = "loam";
  r.water_content_pct = 20;
  r.method_id = s().ensure_method(*common::find_builtin_method("paper-500"));
  r.adhesive_n = 0.3;
  std::vector<SimulationRun> runs(3, r);
  for (std::size_t i = 0; i < runs.size(); ++i) runs[i].seed = i;
  const Id cal = s().add_calibration("cal-runs", runs, [](const std::vector<Id>& ids) {
    return nlohmann::json{{"run_ids", ids}}.dump();
  });
  const auto stored = s().list_simulation_runs();
  ASSERT_EQ(stored.size(), 3u);
  const auto payload = nlohmann::json::parse(s().calibration("cal-runs")->payload_json);
  EXPECT_EQ(payload["run_ids"].get<std::vector<Id>>(), (std::vector<Id>{stored[0].id, stored[1].id, stored[2].id}));
  EXPECT_EQ(stored[2].seed, 2u);
  EXPECT_GT(cal, 0);

  // The name exists: neither the calibration nor its runs are stored.
  EXPECT_THROW(s().add_calibration("cal-runs", runs, [](const std::vector<Id>&) { return std::string("{}"); }),
               StoreError);
  // The payload is not an object: the runs inserted before it are rolled back.
  EXPECT_THROW(s().add_calibration("cal-bad", runs, [](const std::vector<Id>&) { return std::string("[]"); }),
               StoreError);
  EXPECT_FALSE(s().calibration("cal-bad"));
  // A batch with one bad run stores none of it.
  runs[1].parameters_json = "[]";
  EXPECT_THROW(s().add_simulation_runs(runs), StoreError);
  EXPECT_EQ(s().list_simulation_runs().size(), 3u);
}

}  // namespace
}  // namespace rig::db
