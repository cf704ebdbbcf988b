// One trial, one JSON form (control/include/rig/control/records_json.hpp): a real SQLite
// file made with rig::db gives the same object for each trial through the three readers:
//   - `rig trials --json`: control::trials_json, which the command prints, and the binary;
//   - rigd's control socket: the "finished" event's "trial" (rigd::finished_event);
//   - the browser API: GET /api/trials and /api/trials/N (rigd::trials_json, trial_document).
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "rig/common/method.hpp"
#include "rig/common/reference.hpp"
#include "rig/control/records_json.hpp"
#include "rig/db/store.hpp"
#include "rig/test/temp_dir.hpp"
#include "synthetic_trial.hpp"
#include "trial_end_event.hpp"
#include "web_documents.hpp"

namespace {

using nlohmann::json;
using rig::db::Id;
using rig::db::Store;

class TrialJson : public rig::test::TempDirTest {
 protected:
  void SetUp() override {
    auto s = Store::open(db_path());
    s.set_operator("kim");
    const Id method = s.ensure_method(*rig::common::find_builtin_method("paper-500"));
    const Id specimen = s.add_specimen(rig::common::reference_specimen("sandy loam", 15));
    const auto full = rig::test::synthetic_trial(2.0, 1.5);
    // 1: completed, its results computed at the end (as rigd does).
    completed_ = s.begin_trial(rig::test::start(specimen, method));
    rig::test::store_raw(s, completed_, full.raw);
    s.complete_trial(completed_);
    s.compute_results(completed_);
    // 2: completed, results never stored, then excluded.
    excluded_ = s.begin_trial(rig::test::start(specimen, method));
    rig::test::store_raw(s, excluded_, full.raw);
    s.complete_trial(excluded_);
    s.exclude_trial(excluded_, "cone not seated");
    // 3: aborted in the penetration (no extraction: its peak is null).
    aborted_ = s.begin_trial(rig::test::start(specimen, method));
    rig::test::store_raw(s, aborted_, rig::test::cut(full.raw, 150, 2));
    s.abort_trial(aborted_, "operator: stop");
    s.compute_results(aborted_);
  }
  std::string db_path() const { return path("trials.db"); }

  // What the control socket's subscribers receive when trial `id` ends, committed.
  static json finished(Store& s, Id id) {
    const auto t = s.trial(id);
    const auto r = s.results_or_compute(id);
    rig::rigd::TrialEnd end{id, std::string(rig::db::to_string(t->status)), t->abort_reason};
    if (r.has_penetration) end.compressive_n = r.compressive_n;
    if (r.has_extraction) end.adhesive_n = r.adhesive_n;
    end.force_samples = t->n_force;
    end.position_samples = t->n_position;
    end.committed = true;
    return json::parse(rig::rigd::finished_event(s, end));
  }

  Id completed_ = 0, excluded_ = 0, aborted_ = 0;
};

json by_id(const json& list, Id id) {
  for (const auto& t : list)
    if (t.at("id") == id) return t;
  ADD_FAILURE() << "no trial " << id << " in " << list.dump();
  return nullptr;
}

#ifdef RIG_BIN
// `rig --db FILE trials --json`, parsed.
json rig_trials_json(const std::string& db) {
  const std::string cmd = std::string("RIG_SYSTEM_CONFIG= '") + RIG_BIN + "' --db '" + db + "' trials --json";
  FILE* p = popen(cmd.c_str(), "r");
  EXPECT_NE(p, nullptr);
  std::string out;
  char buf[4096];
  for (std::size_t n; p && (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  EXPECT_EQ(p ? pclose(p) : -1, 0) << out;
  return json::parse(out);
}
#endif

TEST_F(TrialJson, SameObjectThroughTheCliTheControlSocketAndTheWebApi) {
  auto s = Store::open(db_path(), rig::db::OpenMode::read_only);
  // Through nlohmann::json: the same keys and values (the web's documents sort their keys).
  const json cli = rig::control::trials_json(s);
  const json web = json::parse(rig::rigd::trials_json(s, {}));
  ASSERT_EQ(cli.size(), 3u);
  ASSERT_TRUE(web.at("ok").get<bool>());
  ASSERT_EQ(web.at("trials").size(), 3u);
#ifdef RIG_BIN
  EXPECT_EQ(rig_trials_json(db_path()), cli);
#endif
  for (Id id : {completed_, excluded_, aborted_}) {
    SCOPED_TRACE("trial " + std::to_string(id));
    const json want = by_id(cli, id);
    EXPECT_EQ(by_id(web.at("trials"), id), want);
    EXPECT_EQ(json::parse(*rig::rigd::trial_document(s, id)).at("trial"), want);
    const json ev = finished(s, id);
    EXPECT_EQ(ev.at("event"), "finished");
    EXPECT_EQ(ev.at("trial"), want);
  }
}

// The documented form where the CLI and the web once disagreed: the specimen as id and
// label, "excluded" a bool with the details in "exclusion"; nulls for what did not happen.
TEST_F(TrialJson, TheDocumentedForm) {
  auto s = Store::open(db_path(), rig::db::OpenMode::read_only);
  const json all = rig::control::trials_json(s);
  const json done = by_id(all, completed_), out = by_id(all, excluded_), ab = by_id(all, aborted_);
  EXPECT_EQ(done.at("specimen_id"), s.trial(completed_)->specimen_id);
  EXPECT_EQ(done.at("specimen_label"), s.trial(completed_)->specimen_label);
  EXPECT_FALSE(done.contains("specimen"));
  EXPECT_EQ(done.at("excluded"), false);
  EXPECT_TRUE(done.at("exclusion").is_null());
  EXPECT_TRUE(done.at("abort_reason").is_null());
  EXPECT_TRUE(done.at("results_stored").get<bool>());
  EXPECT_NEAR(done.at("compressive_n").get<double>(), 60.0, 1e-6);
  EXPECT_EQ(out.at("excluded"), true);
  EXPECT_EQ(out.at("exclusion").at("reason"), "cone not seated");
  EXPECT_FALSE(out.at("results_stored").get<bool>());  // computed now, not stored
  EXPECT_EQ(ab.at("status"), "aborted");
  EXPECT_EQ(ab.at("abort_reason"), "operator: stop");
  EXPECT_TRUE(ab.at("adhesive_n").is_null());
  EXPECT_FALSE(ab.at("ended_at").is_null());
}

// An end that was not committed (the storage failing) carries no record, only the outcome.
TEST_F(TrialJson, AnUncommittedEndCarriesNoRecord) {
  auto s = Store::open(db_path(), rig::db::OpenMode::read_only);
  rig::rigd::TrialEnd end{completed_, "completed", ""};
  const json ev = json::parse(rig::rigd::finished_event(s, end));
  EXPECT_EQ(ev.at("status"), "completed");
  EXPECT_FALSE(ev.contains("trial"));
  EXPECT_TRUE(ev.at("compressive_n").is_null());
}

}  // namespace
