// Records corrected the way labs correct them (schema v4): a specimen edited in place
// while no trial uses it, else superseded by a new version; a trial excluded from the
// statistics by an appended decision whose latest row wins; every correction audited with
// the caller and the values before/after.
#include <SQLiteCpp/Exception.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "rig/common/reference.hpp"
#include "rig/db/store.hpp"
#include "rig/test/temp_dir.hpp"
#include "synthetic_trial.hpp"

namespace rig::db {
namespace {

class CorrectionsTest : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    store_ = std::make_unique<Store>(Store::open(path("s.db")));
    store_->set_operator("kim");
    store_->set_caller({1234, "lab"});
  }
  Store& s() { return *store_; }
  Id method() { return s().ensure_method(*common::find_builtin_method("paper-500")); }
  // A trial on `specimen` with the synthetic law's samples (peaks 30 k N and a N), ended.
  Id trial_on(Id specimen, double k = 2.0, double a = 1.5, bool complete = true) {
    const Id t = s().begin_trial(test::start(specimen, method()));
    test::store_raw(s(), t, test::synthetic_trial(k, a).raw);
    if (complete) s().complete_trial(t);
    return t;
  }
  AuditEntry last_audit() { return s().audit_log(1).at(0); }
  std::unique_ptr<Store> store_;
};

TEST_F(CorrectionsTest, ASpecimenNoTrialUsesIsEditedInPlaceWithBeforeAndAfterAudited) {
  auto sp = common::reference_specimen("sandy loam", 20);
  const Id id = s().add_specimen(sp);
  sp.height_mm = 40.0;
  sp.label = "B-7";
  const auto e = s().edit_specimen(id, sp);
  EXPECT_EQ(e.kind, SpecimenEdit::Kind::in_place);
  EXPECT_EQ(e.id, id);
  EXPECT_EQ(e.changed, (std::vector<std::string>{"label", "height_mm"}));
  EXPECT_EQ(s().list_specimens().size(), 1u);
  EXPECT_DOUBLE_EQ(s().specimen(id)->specimen.height_mm, 40.0);
  const auto a = last_audit();
  EXPECT_EQ(a.action, "specimen.edited");
  EXPECT_EQ(a.caller.uid, 1234);
  EXPECT_EQ(a.caller.user, "lab");
  EXPECT_EQ(a.operator_name, "kim");
  const auto d = nlohmann::json::parse(a.details_json);
  EXPECT_EQ(d["specimen_id"], id);
  EXPECT_DOUBLE_EQ(d["before"]["height_mm"].get<double>(), common::reference_specimen("sandy loam", 20).height_mm);
  EXPECT_DOUBLE_EQ(d["after"]["height_mm"].get<double>(), 40.0);
  EXPECT_EQ(d["after"]["label"], "B-7");
  EXPECT_FALSE(d["before"].contains("dry_mass_g"));  // unchanged values are not listed
  // The values given are the stored ones: nothing written, nothing audited.
  const auto n_audit = s().audit_log().size();
  EXPECT_EQ(s().edit_specimen(id, sp).kind, SpecimenEdit::Kind::unchanged);
  EXPECT_EQ(s().audit_log().size(), n_audit);
  // Checked like an added specimen.
  sp.water_content_pct = 500;
  EXPECT_THROW(s().edit_specimen(id, sp), std::exception);
  EXPECT_THROW(s().edit_specimen(999, common::reference_specimen("loam", 10)), StoreError);
}

TEST_F(CorrectionsTest, ASpecimenATrialUsesGetsANewVersionAndTheOldOneAndItsTrialStay) {
  const auto orig = common::reference_specimen("sandy loam", 20);
  const Id id = s().add_specimen(orig);
  const Id t = trial_on(id);
  auto fixed = orig;
  fixed.water_mass_g = orig.water_mass_g + 0.5;  // a weighing typo, still within validate()'s tolerance
  const auto e = s().edit_specimen(id, fixed);
  EXPECT_EQ(e.kind, SpecimenEdit::Kind::new_version);
  EXPECT_NE(e.id, id);
  const auto old_rec = s().specimen(id), new_rec = s().specimen(e.id);
  ASSERT_TRUE(old_rec && new_rec);
  EXPECT_DOUBLE_EQ(old_rec->specimen.water_mass_g, orig.water_mass_g);
  EXPECT_DOUBLE_EQ(new_rec->specimen.water_mass_g, fixed.water_mass_g);
  EXPECT_EQ(new_rec->supersedes_id, id);
  EXPECT_EQ(old_rec->superseded_by_id, e.id);
  EXPECT_FALSE(old_rec->supersedes_id);
  EXPECT_EQ(s().trial(t)->specimen_id, id);
  const auto a = last_audit();
  EXPECT_EQ(a.action, "specimen.superseded");
  EXPECT_EQ(a.caller.user, "lab");
  const auto d = nlohmann::json::parse(a.details_json);
  EXPECT_EQ(d["specimen_id"], id);
  EXPECT_EQ(d["new_specimen_id"], e.id);
  EXPECT_DOUBLE_EQ(d["before"]["water_mass_g"].get<double>(), orig.water_mass_g);
  EXPECT_DOUBLE_EQ(d["after"]["water_mass_g"].get<double>(), fixed.water_mass_g);
  // The superseded row is edited no more (edit the newest), not even through SQL.
  EXPECT_THROW(s().edit_specimen(id, fixed), StoreError);
  EXPECT_THROW(s().sql().exec("UPDATE specimens SET height_mm = 1 WHERE id = " + std::to_string(id)),
               SQLite::Exception);
  // The new version, unused, is edited in place.
  fixed.notes = "re-weighed";
  EXPECT_EQ(s().edit_specimen(e.id, fixed).kind, SpecimenEdit::Kind::in_place);
}

TEST_F(CorrectionsTest, TheLatestExclusionRowDecidesAndTheTrialStaysAsItWas) {
  const Id sp = s().add_specimen(common::reference_specimen("sandy loam", 10));
  const Id t1 = trial_on(sp, 2.0, 1.0), t2 = trial_on(sp, 2.2, 1.5), t3 = trial_on(sp, 2.4, 2.0);
  ASSERT_EQ(s().replicate_series().at(0).compressive_n.n, 3u);

  const auto x = s().exclude_trial(t2, "cone not seated");
  EXPECT_TRUE(x.excluded);
  auto rec = s().trial(t2);
  ASSERT_TRUE(rec->exclusion);
  EXPECT_EQ(rec->exclusion->reason, "cone not seated");
  EXPECT_EQ(rec->exclusion->caller.user, "lab");
  EXPECT_EQ(rec->status, TrialStatus::completed);  // stays what it was, samples and all
  EXPECT_EQ(rec->n_force, 602);
  EXPECT_FALSE(s().trial(t1)->exclusion);
  auto series = s().replicate_series();
  ASSERT_EQ(series.size(), 1u);
  EXPECT_EQ(series[0].trial_ids, (std::vector<Id>{t1, t3}));
  EXPECT_EQ(series[0].excluded_trial_ids, (std::vector<Id>{t2}));
  EXPECT_NEAR(series[0].compressive_n.mean, 66.0, 1e-9);  // 60 and 72
  EXPECT_NEAR(series[0].adhesive_n.mean, 1.5, 1e-9);      // 1.0 and 2.0
  EXPECT_EQ(s().audit_log(1).at(0).action, "trial.excluded");

  EXPECT_THROW(s().exclude_trial(t2, "again"), StoreError);  // already excluded
  s().include_trial(t2, "seating was fine on the video");
  EXPECT_FALSE(s().trial(t2)->exclusion);
  EXPECT_EQ(s().replicate_series().at(0).trial_ids.size(), 3u);
  EXPECT_THROW(s().include_trial(t2), StoreError);  // not excluded
  s().exclude_trial(t2, "wrong water content");
  EXPECT_EQ(s().trial(t2)->exclusion->reason, "wrong water content");
  const auto h = s().exclusion_history(t2);
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ((std::vector<bool>{h[0].excluded, h[1].excluded, h[2].excluded}), (std::vector<bool>{true, false, true}));

  // Append-only: a decision is reversed by a new row, never by an edit.
  EXPECT_THROW(s().sql().exec("UPDATE trial_exclusions SET excluded = 0"), SQLite::Exception);
  EXPECT_THROW(s().sql().exec("DELETE FROM trial_exclusions"), SQLite::Exception);
  // The sqlite3 reader's view says the same.
  EXPECT_EQ(s().sql().execAndGet("SELECT excluded FROM trial_exclusion_state WHERE trial_id = " + std::to_string(t2))
                .getInt(), 1);

  std::vector<std::string> actions;
  for (const auto& e : s().audit_log())
    if (e.trial_id == t2 && e.action.rfind("trial.", 0) == 0 && e.action != "trial.started" && e.action != "trial.completed")
      actions.push_back(e.action + ":" + nlohmann::json::parse(e.details_json)["reason"].get<std::string>());
  EXPECT_EQ(actions, (std::vector<std::string>{"trial.excluded:cone not seated",
                                               "trial.included:seating was fine on the video",
                                               "trial.excluded:wrong water content"}));
}

TEST_F(CorrectionsTest, ExclusionNeedsAReasonAnEndedTrialAndAKnownOne) {
  const Id sp = s().add_specimen(common::reference_specimen("sandy loam", 10));
  const Id running = trial_on(sp, 2.0, 1.0, false);
  EXPECT_THROW(s().exclude_trial(running, "slipped"), StoreError);
  s().complete_trial(running);
  EXPECT_THROW(s().exclude_trial(running, "  "), StoreError);
  EXPECT_THROW(s().exclude_trial(4242, "x"), StoreError);
  EXPECT_THROW(s().include_trial(4242), StoreError);
  EXPECT_TRUE(s().exclusion_history(running).empty());
  // Every trial of a condition excluded: no series at all, rather than one of n = 0.
  s().exclude_trial(running, "slipped");
  EXPECT_TRUE(s().replicate_series().empty());
}

TEST_F(CorrectionsTest, APeakWhosePhaseDidNotHappenIsNoReplicate) {
  const Id sp = s().add_specimen(common::reference_specimen("sandy loam", 10));
  trial_on(sp, 2.0, 1.0);
  // Completed, yet its samples stop with the penetration: no extraction, no adhesive peak.
  const Id t = s().begin_trial(test::start(sp, method()));
  test::store_raw(s(), t, test::cut(test::synthetic_trial(2.4, 9.0).raw, 301, 2));
  s().complete_trial(t);
  ASSERT_FALSE(s().results_or_compute(t).has_extraction);
  const auto series = s().replicate_series().at(0);
  EXPECT_EQ(series.trial_ids.size(), 2u);
  EXPECT_EQ(series.compressive_n.n, 2u);
  EXPECT_EQ(series.adhesive_n.n, 1u);
  EXPECT_NEAR(series.adhesive_n.mean, 1.0, 1e-9);  // not (1.0 + 0) / 2
}

}  // namespace
}  // namespace rig::db
