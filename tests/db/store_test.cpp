// Store: specimens, methods (immutability), trial lifecycle, raw samples, results, series, audit.
#include "rig/db/store.hpp"

#include <SQLiteCpp/Exception.h>
#include <SQLiteCpp/Statement.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "synthetic_trial.hpp"
#include "rig/common/reference.hpp"
#include "rig/test/temp_dir.hpp"
#include "rig/common/alignment.hpp"

namespace rig::db {
namespace {

class StoreTest : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    store_ = std::make_unique<Store>(Store::open(path("s.db")));
    store_->set_operator("kim");
  }
  Store& s() { return *store_; }
  Id new_trial(const common::Specimen& sp = common::reference_specimen("sandy loam", 10), const std::string& method = "paper-500") {
    const Id spec = s().add_specimen(sp);
    const Id m = s().ensure_method(*common::find_builtin_method(method));
    return s().begin_trial(test::start(spec, m, R"({"force_port":"/dev/ttyUSB0"})"));
  }
  void store_raw(Id trial, const common::RawTrialData& raw) {
    test::store_raw(s(), trial, raw);
  }
  std::unique_ptr<Store> store_;
};

TEST_F(StoreTest, SpecimenRoundTripWithDerivedDensities) {
  const auto sp = common::reference_specimen("sandy loam", 10);
  const Id id = s().add_specimen(sp);
  const auto r = s().specimen(id);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->specimen.label, sp.label);
  EXPECT_EQ(r->specimen.texture, "sandy loam");
  EXPECT_DOUBLE_EQ(r->specimen.plastic_limit_pct, 9.282);
  EXPECT_DOUBLE_EQ(r->specimen.container.diameter_mm, 88.0);
  EXPECT_FALSE(r->created_at.empty());
  // Table 8: 314.37 g in an 88 mm cylinder 43.4 mm high -> 1.19 g/cm3 (paper prints 1.18).
  EXPECT_NEAR(r->dry_bulk_density_g_cm3(), 314.37 / (3.141592653589793 * 4.4 * 4.4 * 4.34), 1e-12);
  // The SQL view computes the same derived value for sqlite3 users.
  SQLite::Statement q(s().sql(), "SELECT dry_bulk_density_g_cm3, wet_bulk_density_g_cm3 FROM specimen_densities WHERE id = :id");
  q.bind(":id", id);
  ASSERT_TRUE(q.executeStep());
  EXPECT_NEAR(q.getColumn(0).getDouble(), r->dry_bulk_density_g_cm3(), 1e-12);
  EXPECT_NEAR(q.getColumn(1).getDouble(), r->wet_bulk_density_g_cm3(), 1e-12);
  EXPECT_EQ(s().list_specimens().size(), 1u);
}

TEST_F(StoreTest, InvalidSpecimenIsRefusedBeforeInsert) {
  auto sp = common::reference_specimen("sandy loam", 10);
  sp.clay_pct = 40;  // fractions sum to 125 %
  EXPECT_THROW(s().add_specimen(sp), std::invalid_argument);
  EXPECT_TRUE(s().list_specimens().empty());
}

TEST_F(StoreTest, MethodsAreImmutable) {
  auto m = *common::find_builtin_method("paper-250");
  const Id a = s().ensure_method(m);
  EXPECT_EQ(s().ensure_method(m), a);  // identical content: same id
  auto changed = m;
  changed.penetration_speed_mm_min = 260;
  EXPECT_THROW(s().ensure_method(changed), StoreError);
  changed.version = 2;
  const Id b = s().ensure_method(changed);
  EXPECT_NE(a, b);
  EXPECT_EQ(s().find_method("paper-250")->method.version, 2);  // latest
  EXPECT_DOUBLE_EQ(s().find_method("paper-250", 1)->method.penetration_speed_mm_min, 250.0);
  // Even raw SQL cannot change a stored method.
  EXPECT_THROW(s().sql().exec("UPDATE methods SET json = '{}' WHERE id = " + std::to_string(a)), SQLite::Exception);
  EXPECT_EQ(s().list_methods().size(), 2u);
}

// A database written before a method key existed holds the built-ins without it: they are
// still the same methods (the key reads as its default), not "different content".
TEST_F(StoreTest, AMethodStoredBeforeANewKeyIsStillTheSameMethod) {
  const auto m = *common::find_builtin_method("paper-500");
  auto old_json = nlohmann::json::parse(common::to_json(m));
  old_json.erase("fast_approach_mm");
  old_json.erase("fast_approach_speed_mm_min");
  SQLite::Statement ins(s().sql(), "INSERT INTO methods (name, version, json, created_wall_ns, created_at) "
                                   "VALUES ('paper-500', 1, :json, 0, '2026-01-01T00:00:00.000Z')");
  ins.bind(":json", old_json.dump());
  ins.exec();
  const Id old_id = s().sql().getLastInsertRowid();
  EXPECT_EQ(s().ensure_method(m), old_id);
  auto changed = m;
  changed.fast_approach_mm = 20.0;  // a real difference is still refused
  EXPECT_THROW(s().ensure_method(changed), StoreError);
}

TEST_F(StoreTest, TrialLifecycle) {
  const Id t = new_trial();
  auto r = s().trial(t);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, TrialStatus::running);
  EXPECT_EQ(r->operator_name, "kim");
  EXPECT_EQ(r->method_name, "paper-500");
  EXPECT_EQ(r->texture, "sandy loam");
  EXPECT_FALSE(r->ended_wall_ns);
  EXPECT_FALSE(r->build_id.empty());
  EXPECT_EQ(nlohmann::json::parse(r->instrument_settings_json)["force_port"], "/dev/ttyUSB0");
  s().set_contact(t, -12.5, 42);
  s().complete_trial(t);
  r = s().trial(t);
  EXPECT_EQ(r->status, TrialStatus::completed);
  EXPECT_TRUE(r->ended_wall_ns);
  EXPECT_GE(*r->ended_wall_ns, r->started_wall_ns);
  EXPECT_EQ(r->ended_at.size(), 24u);  // 2026-01-01T00:00:00.000Z
  EXPECT_DOUBLE_EQ(*r->contact_travel_mm, -12.5);
  EXPECT_EQ(*r->t0_mono_ns, 42);
  // Finished is final.
  EXPECT_THROW(s().abort_trial(t, "late"), StoreError);
  EXPECT_THROW(s().complete_trial(t), StoreError);
  EXPECT_THROW(s().complete_trial(9999), StoreError);

  const Id u = new_trial();
  s().abort_trial(u, "force above limit: 900.1 N > 882.6 N");
  EXPECT_EQ(s().trial(u)->status, TrialStatus::aborted);
  EXPECT_EQ(s().trial(u)->abort_reason, "force above limit: 900.1 N > 882.6 N");
  EXPECT_EQ(s().list_trials().size(), 2u);
}

// `sudo -u soilrig rig ...`: the caller is the user who ran sudo (SUDO_UID), not rigd's user;
// a SUDO_UID that is not a uid, or is this process's own, changes nothing.
TEST_F(StoreTest, AnActionRunThroughSudoIsTheSudoUsers) {
  const auto euid = static_cast<std::int64_t>(geteuid());
  const std::int64_t other = euid == 65534 ? 0 : 65534;
  ::setenv("SUDO_UID", std::to_string(other).c_str(), 1);
  EXPECT_EQ(this_process_caller().uid, other);
  EXPECT_EQ(this_process_caller().user, caller_of_uid(other).user);
  for (const char* bad : {"", "12x", "-3"}) {
    ::setenv("SUDO_UID", bad, 1);
    EXPECT_EQ(this_process_caller().uid, euid) << bad;
  }
  ::setenv("SUDO_UID", std::to_string(euid).c_str(), 1);
  EXPECT_EQ(this_process_caller().uid, euid);
  ::unsetenv("SUDO_UID");
}

// The uid and its passwd name go with every start, end and specimen, whatever operator
// name was given: this process's by default, a control client's when the daemon says so.
TEST_F(StoreTest, TheCallersUidAndUserAreStoredWithStartsEndsAndSpecimens) {
  ::unsetenv("SUDO_UID");  // this process's own uid (the next test covers sudo)
  const Caller me = this_process_caller();
  EXPECT_EQ(me.uid, static_cast<std::int64_t>(geteuid()));
  EXPECT_FALSE(me.user.empty());
  EXPECT_EQ(caller_of_uid(65534).user, "nobody");
  EXPECT_EQ(caller_of_uid(4000123).user, "uid 4000123");

  const Id spec = s().add_specimen(common::reference_specimen("sandy loam", 10));
  const Id m = s().ensure_method(*common::find_builtin_method("paper-500"));
  auto ts = test::start(spec, m);
  ts.operator_name = "somebody else";
  ts.caller = Caller{65534, "nobody"};
  const Id t = s().begin_trial(ts);
  EXPECT_EQ(s().trial(t)->caller.uid, 65534);
  EXPECT_EQ(s().trial(t)->caller.user, "nobody");
  EXPECT_EQ(s().trial(t)->operator_name, "somebody else");
  s().set_caller({1234, "lab"});
  s().abort_trial(t, "operator");
  const auto log = s().audit_log();
  auto entry = [&](const std::string& action) {
    for (const auto& a : log)
      if (a.action == action) return a;
    ADD_FAILURE() << "no " << action;
    return AuditEntry{};
  };
  EXPECT_EQ(entry("specimen.added").caller.uid, me.uid);
  EXPECT_EQ(entry("specimen.added").caller.user, me.user);
  EXPECT_EQ(entry("trial.started").caller.user, "nobody");
  EXPECT_EQ(entry("trial.started").operator_name, "somebody else");
  EXPECT_EQ(entry("trial.aborted").caller.uid, 1234);
  EXPECT_EQ(entry("trial.aborted").caller.user, "lab");
}

TEST_F(StoreTest, BeginTrialNeedsExistingSpecimenAndMethod) {
  const Id m = s().ensure_method(common::builtin_methods()[0]);
  EXPECT_THROW(s().begin_trial(test::start(77, m)), StoreError);
  const Id sp = s().add_specimen(common::reference_specimen("sandy loam", 10));
  EXPECT_THROW(s().begin_trial(test::start(sp, 77)), StoreError);
  EXPECT_THROW(s().begin_trial(test::start(sp, m, "not json")), StoreError);
}

TEST_F(StoreTest, AbortRunningTrialsAtStartUp) {
  const Id a = new_trial(), b = new_trial(), c = new_trial();
  s().complete_trial(b);
  EXPECT_EQ(s().abort_running_trials("daemon restart"), 2);
  EXPECT_EQ(s().trial(a)->status, TrialStatus::aborted);
  EXPECT_EQ(s().trial(a)->abort_reason, "daemon restart");
  EXPECT_EQ(s().trial(b)->status, TrialStatus::completed);
  EXPECT_EQ(s().trial(c)->abort_reason, "daemon restart");
  EXPECT_EQ(s().abort_running_trials("daemon restart"), 0);
}

// A trial left running by a killed rigd ended with its last sample: the restart's recovery
// stamps that time, not its own (which may be seconds to hours later).
TEST_F(StoreTest, AbortRunningTrialsEndsThemAtTheirLastSample) {
  const Id with_samples = new_trial(), without = new_trial();
  const auto started = s().trial(with_samples)->started_wall_ns;
  std::vector<common::ForceSample> force(3);
  std::vector<common::PositionSample> position(2);
  for (std::size_t i = 0; i < force.size(); ++i) force[i].wall_ns = started + 1'000'000'000LL * (1 + i);
  position[0].wall_ns = started + 500'000'000LL;
  position[1].wall_ns = started + 3'500'000'000LL;  // the newest sample of all
  s().append_force(with_samples, force);
  s().append_position(with_samples, position);
  ASSERT_EQ(s().abort_running_trials("daemon restart"), 2);
  EXPECT_EQ(s().trial(with_samples)->ended_wall_ns, started + 3'500'000'000LL);
  EXPECT_EQ(s().trial(without)->ended_wall_ns, s().trial(without)->started_wall_ns);
}

TEST_F(StoreTest, RawSamplesRoundTripExactly) {
  const Id t = new_trial();
  const auto syn = test::synthetic_trial();
  // Appended in two chunks: seq continues.
  std::span<const common::ForceSample> all(syn.raw.force);
  s().append_force(t, all.first(100));
  s().append_force(t, all.subspan(100));
  s().append_position(t, syn.raw.position);
  s().append_phases(t, syn.raw.phases);
  s().set_contact(t, syn.raw.contact_travel_mm, syn.raw.t0_mono_ns);
  const auto raw = s().load_raw(t);
  ASSERT_EQ(raw.force.size(), syn.raw.force.size());
  for (std::size_t i = 0; i < raw.force.size(); ++i) {
    EXPECT_EQ(raw.force[i].mono_ns, syn.raw.force[i].mono_ns);
    EXPECT_EQ(raw.force[i].wall_ns, syn.raw.force[i].wall_ns);
    EXPECT_EQ(raw.force[i].force_n, syn.raw.force[i].force_n);  // bit-exact: REAL is a double
    EXPECT_EQ(raw.force[i].stable, syn.raw.force[i].stable);
    EXPECT_EQ(raw.force[i].net, syn.raw.force[i].net);
    EXPECT_EQ(raw.force[i].overload, syn.raw.force[i].overload);
  }
  ASSERT_EQ(raw.position.size(), syn.raw.position.size());
  for (std::size_t i = 0; i < raw.position.size(); ++i) EXPECT_EQ(raw.position[i].travel_mm, syn.raw.position[i].travel_mm);
  ASSERT_EQ(raw.phases.size(), syn.raw.phases.size());
  for (std::size_t i = 0; i < raw.phases.size(); ++i) EXPECT_EQ(raw.phases[i].phase, syn.raw.phases[i].phase);
  EXPECT_EQ(raw.contact_travel_mm, syn.raw.contact_travel_mm);
  EXPECT_EQ(raw.t0_mono_ns, syn.raw.t0_mono_ns);
  const auto rec = s().trial(t);
  EXPECT_EQ(rec->n_force, static_cast<std::int64_t>(syn.raw.force.size()));
  EXPECT_EQ(rec->n_position, static_cast<std::int64_t>(syn.raw.position.size()));
  EXPECT_EQ(rec->n_phase, static_cast<std::int64_t>(syn.raw.phases.size()));
  EXPECT_THROW(s().load_raw(12345), StoreError);
}

TEST_F(StoreTest, RawSamplesAreAppendOnly) {
  const Id t = new_trial();
  const auto syn = test::synthetic_trial();
  s().append_force(t, syn.raw.force);
  EXPECT_THROW(s().sql().exec("UPDATE force_samples SET force_n = 0"), SQLite::Exception);
  EXPECT_THROW(s().sql().exec("DELETE FROM force_samples"), SQLite::Exception);
  EXPECT_THROW(s().sql().exec("DELETE FROM audit_log"), SQLite::Exception);
  EXPECT_EQ(s().load_raw(t).force.size(), syn.raw.force.size());
}

TEST_F(StoreTest, ResultsAreComputedFromRawAndStoredSeparately) {
  const Id t = new_trial();
  const auto syn = test::synthetic_trial(2.0, 1.5);
  store_raw(t, syn.raw);
  EXPECT_FALSE(s().results(t));
  const auto r = s().compute_results(t);
  // The synthetic law's peaks, known by construction (see synthetic_trial.hpp).
  EXPECT_NEAR(r.compressive_n, syn.peak_compressive_n, 1e-9);
  EXPECT_NEAR(r.compressive_at_mm, 30.0, 1e-9);
  EXPECT_NEAR(r.adhesive_n, syn.peak_adhesive_n, 1e-9);
  EXPECT_NEAR(r.adhesive_at_mm, 15.0, 1e-9);
  // Work of penetration: integral of 2 x dx over 0..30 mm = 900 N mm = 0.9 J (trapezoids exact).
  EXPECT_NEAR(r.penetration_work_j, 0.9, 1e-9);
  const auto stored = s().results(t);
  ASSERT_TRUE(stored);
  EXPECT_EQ(stored->algorithm_version, kResultsAlgorithmVersion);
  EXPECT_EQ(stored->results.compressive_n, r.compressive_n);
  EXPECT_EQ(stored->results.n_samples, r.n_samples);
  // Same as analysing the in-memory raw data directly.
  const auto direct = common::analyse(common::align(syn.raw));
  EXPECT_EQ(direct.compressive_n, r.compressive_n);
  EXPECT_EQ(direct.extraction_work_j, r.extraction_work_j);
  // Recomputing replaces, does not duplicate, and raw data is untouched.
  s().compute_results(t);
  EXPECT_EQ(s().sql().execAndGet("SELECT count(*) FROM results").getInt(), 1);
  EXPECT_EQ(s().load_raw(t).force.size(), syn.raw.force.size());
}

TEST_F(StoreTest, ReplicateSeriesStatistics) {
  // Three completed sandy-loam 10 % trials at 500 mm/min with peaks 60, 66, 72 N and
  // adhesion 1.0, 1.5, 2.0 N; one aborted trial that must not count; one other condition.
  const double ks[] = {2.0, 2.2, 2.4}, as[] = {1.0, 1.5, 2.0};
  for (int i = 0; i < 3; ++i) {
    const Id t = new_trial();
    store_raw(t, test::synthetic_trial(ks[i], as[i]).raw);
    s().complete_trial(t);
    if (i == 0) s().compute_results(t);  // stored for one, computed on the fly for the others
  }
  const Id ab = new_trial();
  store_raw(ab, test::synthetic_trial(10.0, 9.0).raw);
  s().abort_trial(ab, "test");
  const Id other = new_trial(common::reference_specimen("sandy loam", 20));
  store_raw(other, test::synthetic_trial(1.0, 0.5).raw);
  s().complete_trial(other);

  const auto series = s().replicate_series();
  ASSERT_EQ(series.size(), 2u);
  const auto& a = series[0];
  EXPECT_EQ(a.key.texture, "sandy loam");
  EXPECT_DOUBLE_EQ(a.key.water_content_pct, 10.0);
  EXPECT_EQ(a.key.method_name, "paper-500");
  EXPECT_DOUBLE_EQ(a.key.penetration_speed_mm_min, 500.0);
  EXPECT_EQ(a.trial_ids.size(), 3u);
  EXPECT_EQ(a.compressive_n.n, 3u);
  EXPECT_NEAR(a.compressive_n.mean, 66.0, 1e-9);
  EXPECT_NEAR(a.compressive_n.sd, 6.0, 1e-9);              // sample SD of 60, 66, 72
  EXPECT_NEAR(a.compressive_n.cv_pct, 100.0 * 6.0 / 66.0, 1e-9);
  EXPECT_NEAR(a.adhesive_n.mean, 1.5, 1e-9);
  EXPECT_NEAR(a.adhesive_n.sd, 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(series[1].key.water_content_pct, 20.0);
  EXPECT_EQ(series[1].compressive_n.n, 1u);
}

TEST_F(StoreTest, AuditLogRecordsWhoDidWhat) {
  const Id t = new_trial();
  s().abort_trial(t, "rig abort");
  s().audit("export.written", R"({"file":"x.csv"})", t);
  EXPECT_THROW(s().audit("x", "[1,2]"), StoreError);
  const auto log = s().audit_log();
  std::vector<std::string> actions;
  for (const auto& e : log) actions.push_back(e.action);
  EXPECT_EQ(actions, (std::vector<std::string>{"specimen.added", "method.added", "trial.started", "trial.aborted",
                                               "export.written"}));
  for (const auto& e : log) {
    EXPECT_EQ(e.operator_name, "kim");
    EXPECT_FALSE(e.os_user.empty());
    EXPECT_EQ(e.at.back(), 'Z');
  }
  EXPECT_EQ(nlohmann::json::parse(log[3].details_json)["reason"], "rig abort");
  EXPECT_EQ(log[3].trial_id, t);
  const auto last2 = s().audit_log(2);
  ASSERT_EQ(last2.size(), 2u);
  EXPECT_EQ(last2[1].action, "export.written");
  // ensure_method of an identical method is not a new event.
  s().ensure_method(*common::find_builtin_method("paper-500"));
  EXPECT_EQ(s().audit_log().size(), log.size());
}

}  // namespace
}  // namespace rig::db
