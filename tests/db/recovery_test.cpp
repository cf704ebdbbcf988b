// Recovery files (rig/db/recovery.hpp) and the writer's stall signals: a dump imported
// once (a second import, or an import of records the writer committed after all, adds
// nothing), a file that cannot be written leaves nothing behind, a durable flush whose
// checkpoint could not run is not ok, a writer blocked by another connection's write lock
// shows as uncommitted time.
#include <SQLiteCpp/Database.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "rig/common/reference.hpp"
#include "rig/common/time.hpp"
#include "rig/db/recovery.hpp"
#include "rig/db/sample_writer.hpp"
#include "rig/db/store.hpp"
#include "rig/test/temp_dir.hpp"
#include "synthetic_trial.hpp"

namespace rig::db {
namespace {

using namespace std::chrono_literals;

class RecoveryTest : public test::TempDirTest {
 public:
  void SetUp() override {
    TempDirTest::SetUp();
    db_path_ = path("r.db");
    store_ = std::make_unique<Store>(Store::open(db_path_));
    const Id sp = store_->add_specimen(common::reference_specimen("sandy loam", 10));
    const Id m = store_->ensure_method(*common::find_builtin_method("paper-500"));
    trial_ = store_->begin_trial(test::start(sp, m));
  }
  static common::ForceSample force(std::int64_t i) {
    return {common::monotonic_ns_now(), 1'700'000'000'000'000'000 + i, 0.01 * static_cast<double>(i), true, false,
            false};
  }
  std::int64_t count(const std::string& table) {
    return store_->sql().execAndGet("SELECT count(*) FROM " + table + " WHERE trial_id = " + std::to_string(trial_)).getInt64();
  }
  // 50 samples committed, then 30 force + 5 position + a phase + the abort that the
  // read-only writer cannot commit, dumped to `dump`. The writer is left failing.
  void fail_and_dump(SampleWriter& w, const std::string& dump) {
    for (int i = 0; i < 50; ++i) w.enqueue(trial_, force(i));
    ASSERT_TRUE(w.flush_durable());
    w.run_on_connection([](SQLite::Database& db) { db.exec("PRAGMA query_only = 1"); });
    for (int i = 50; i < 80; ++i) w.enqueue(trial_, force(i));
    for (int i = 0; i < 5; ++i) w.enqueue(trial_, common::PositionSample{common::monotonic_ns_now(), 1, -0.1 * i});
    w.enqueue(trial_, common::PhaseEvent{common::monotonic_ns_now(), common::Phase::penetration});
    w.finish_trial(trial_, TrialStatus::aborted, "storage failure: test");
    EXPECT_FALSE(w.flush_durable(1s));
    const auto d = w.dump_pending(dump);
    ASSERT_TRUE(d.ok()) << d.error;
    EXPECT_EQ(d.records, 37u);
  }
  std::string db_path_;
  std::unique_ptr<Store> store_;
  Id trial_ = 0;
};

TEST_F(RecoveryTest, ImportedOnceASecondImportAddsNothing) {
  const std::string dump = path("pending.jsonl");
  {
    SampleWriter w(db_path_);
    fail_and_dump(w, dump);
  }  // the writer is gone without committing: only the dump has them
  ASSERT_EQ(count("force_samples"), 50);
  const auto first = import_recovery_file(store_->sql(), dump);
  EXPECT_EQ(first.force, 30u);
  EXPECT_EQ(first.position, 5u);
  EXPECT_EQ(first.phase, 1u);
  EXPECT_EQ(first.finish, 1u);
  EXPECT_EQ(count("force_samples"), 80);
  EXPECT_EQ(store_->trial(trial_)->status, TrialStatus::aborted);
  EXPECT_EQ(store_->trial(trial_)->abort_reason, "storage failure: test");
  const auto raw = store_->load_raw(trial_);
  for (std::size_t i = 0; i < raw.force.size(); ++i) ASSERT_NEAR(raw.force[i].force_n, 0.01 * i, 1e-12) << i;

  const auto second = import_recovery_file(store_->sql(), dump);
  EXPECT_EQ(second.force + second.position + second.phase + second.finish, 0u);
  EXPECT_EQ(second.already_stored, 37u);
  EXPECT_EQ(count("force_samples"), 80);
  EXPECT_EQ(count("position_samples"), 5);
}

TEST_F(RecoveryTest, RecordsTheWriterCommittedAfterTheDumpAreNotImportedAgain) {
  const std::string dump = path("pending.jsonl");
  {
    SampleWriter w(db_path_);
    fail_and_dump(w, dump);
    w.run_on_connection([](SQLite::Database& db) { db.exec("PRAGMA query_only = 0"); });
    ASSERT_TRUE(w.flush_durable(5s));
  }
  ASSERT_EQ(count("force_samples"), 80);
  const auto r = import_recovery_file(store_->sql(), dump);
  EXPECT_EQ(r.force + r.position + r.phase + r.finish, 0u);
  EXPECT_EQ(count("force_samples"), 80);
  EXPECT_EQ(count("phase_events"), 1);
}

TEST_F(RecoveryTest, AMalformedLineImportsNothingOfTheFile) {
  const std::string dump = path("pending.jsonl");
  {
    SampleWriter w(db_path_);
    fail_and_dump(w, dump);
  }
  std::ofstream(dump, std::ios::app) << "{\"kind\": \"force\", \"trial_id\": 1}\n";
  EXPECT_THROW(import_recovery_file(store_->sql(), dump), StoreError);
  EXPECT_EQ(count("force_samples"), 50);
  EXPECT_EQ(store_->trial(trial_)->status, TrialStatus::running);
}

TEST_F(RecoveryTest, AFileThatCannotBeWrittenIsReportedAndLeavesNothing) {
  SampleWriter w(db_path_);
  w.run_on_connection([](SQLite::Database& db) { db.exec("PRAGMA query_only = 1"); });
  w.enqueue(trial_, force(0));
  const std::string dump = path("no-such-dir/pending.jsonl");
  const auto d = w.dump_pending(dump);  // does not throw
  EXPECT_FALSE(d.ok());
  EXPECT_NE(d.error.find("No such file"), std::string::npos) << d.error;
  EXPECT_FALSE(std::filesystem::exists(dump + ".tmp"));
  EXPECT_EQ(w.pending(), 1u) << "still held in memory";
}

// Another connection holds the write lock (BEGIN IMMEDIATE) for longer than the busy
// timeout: the checkpoint of a durable flush with nothing new to commit cannot complete,
// and that flush must not say ok.
TEST_F(RecoveryTest, DurableFlushWithoutItsCheckpointIsNotOk) {
  SampleWriter w(db_path_);
  w.enqueue(trial_, force(0));
  ASSERT_TRUE(w.flush_durable());
  SQLite::Database other(db_path_, SQLite::OPEN_READWRITE);
  other.exec("BEGIN IMMEDIATE");
  EXPECT_FALSE(w.flush_durable(10s));
  other.exec("ROLLBACK");
  EXPECT_TRUE(w.flush_durable(10s));
}

TEST_F(RecoveryTest, AWriterBlockedByAnotherConnectionShowsUncommittedTime) {
  SampleWriter w(db_path_);
  EXPECT_EQ(w.uncommitted_for_ns(common::monotonic_ns_now()), 0);
  w.enqueue(trial_, force(0));
  ASSERT_TRUE(w.flush_durable());
  EXPECT_EQ(w.uncommitted_for_ns(common::monotonic_ns_now()), 0);
  SQLite::Database other(db_path_, SQLite::OPEN_READWRITE);
  other.exec("BEGIN IMMEDIATE");
  w.enqueue(trial_, force(1));
  std::this_thread::sleep_for(1500ms);
  EXPECT_GT(w.uncommitted_for_ns(common::monotonic_ns_now()), 1'400'000'000);
  EXPECT_FALSE(w.failing()) << "still inside SQLite's busy timeout: no error reported yet";
  other.exec("ROLLBACK");
  ASSERT_TRUE(w.flush_durable(10s));
  EXPECT_EQ(w.uncommitted_for_ns(common::monotonic_ns_now()), 0);
  EXPECT_EQ(count("force_samples"), 2);
}

}  // namespace
}  // namespace rig::db
