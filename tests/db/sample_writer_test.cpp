// SampleWriter: batching, latency figure, order, durable flush, trial updates through the
// queue, and the failure path for real (PRAGMA max_page_count -> SQLITE_FULL,
// PRAGMA query_only -> SQLITE_READONLY): nothing dropped, error reported once, recovery dump.
#include "rig/db/sample_writer.hpp"

#include <SQLiteCpp/Database.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "synthetic_trial.hpp"
#include "rig/common/reference.hpp"
#include "rig/test/files.hpp"
#include "rig/test/temp_dir.hpp"
#include "rig/common/time.hpp"
#include "rig/db/store.hpp"

namespace rig::db {
namespace {

using namespace std::chrono_literals;

class WriterTest : public test::TempDirTest {
 public:
  void SetUp() override {
    TempDirTest::SetUp();
    db_path_ = path("w.db");
    store_ = std::make_unique<Store>(Store::open(db_path_));
    const Id sp = store_->add_specimen(common::reference_specimen("sandy loam", 10));
    const Id m = store_->ensure_method(*common::find_builtin_method("paper-500"));
    trial_ = store_->begin_trial(test::start(sp, m));
  }
  static common::ForceSample force_for_test(std::int64_t i) { return force(i); }
  static common::ForceSample force(std::int64_t i) {
    const std::int64_t now = common::monotonic_ns_now();
    return {now, 1'700'000'000'000'000'000 + i, 0.196 * static_cast<double>(i % 500), i % 3 == 0, false, false};
  }
  std::int64_t stored_force() {
    return store_->sql().execAndGet("SELECT count(*) FROM force_samples WHERE trial_id = " + std::to_string(trial_)).getInt64();
  }
  std::string db_path_;
  std::unique_ptr<Store> store_;
  Id trial_ = 0;
};

TEST_F(WriterTest, RefusesLatencyAbove250Ms) {
  SampleWriterOptions o;
  o.max_latency = 300ms;
  EXPECT_THROW(SampleWriter(db_path_, o), std::invalid_argument);
}

TEST_F(WriterTest, CommitsInBatchesWithoutBeingAskedAndRecordsLatency) {
  SampleWriter w(db_path_);
  // 200 frames/s for 0.6 s, force and position.
  const int n = 120;
  for (int i = 0; i < n; ++i) {
    w.enqueue(trial_, force(i));
    w.enqueue(trial_, common::PositionSample{common::monotonic_ns_now(), common::unix_ns_now(), -0.01 * i});
    std::this_thread::sleep_for(5ms);
  }
  // No flush: the periodic commit alone must store everything (poll, bounded).
  for (int k = 0; k < 200 && stored_force() < n; ++k) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(stored_force(), n);
  const auto st = w.stats();
  EXPECT_EQ(st.committed_force, static_cast<std::uint64_t>(n));
  EXPECT_EQ(st.committed_position, static_cast<std::uint64_t>(n));
  EXPECT_GT(st.batches, 3u);                          // ~0.6 s / 50 ms commits, not one per sample
  EXPECT_LT(st.batches, static_cast<std::uint64_t>(n));
  EXPECT_EQ(st.latency.count, 2u * n);
  EXPECT_GT(st.latency.max_ms, 0.0);
  // Loose bound (the goal is <= 250 ms); tools/bench_ingest measures the real figure.
  EXPECT_LE(st.latency.p50_ms, 250.0);
  EXPECT_FALSE(st.failing);
  EXPECT_EQ(st.pending, 0u);
}

TEST_F(WriterTest, EnqueueNeverWaitsForSQLite) {
  SampleWriter w(db_path_);
  std::promise<void> release;
  auto released = release.get_future().share();
  // Park the writer thread inside its connection until we let it go.
  auto blocked = std::async(std::launch::async, [&] {
    w.run_on_connection([&](SQLite::Database&) { released.wait_for(10s); });
  });
  std::this_thread::sleep_for(50ms);
  auto producer = std::async(std::launch::async, [&] {
    for (int i = 0; i < 20000; ++i) w.enqueue(trial_, force(i));
  });
  // If enqueue waited on the writer this would time out (the writer is parked for 10 s).
  EXPECT_EQ(producer.wait_for(5s), std::future_status::ready);
  release.set_value();
  blocked.get();
  EXPECT_TRUE(w.flush_durable());
  EXPECT_EQ(stored_force(), 20000);
}

TEST_F(WriterTest, SeqContinuesOrderIsKeptAndTrialFinishesThroughTheQueue) {
  const auto syn = test::synthetic_trial();
  std::span<const common::ForceSample> f(syn.raw.force);
  store_->append_force(trial_, f.first(10));
  {
    SampleWriter w(db_path_);
    for (const auto& e : syn.raw.phases) w.enqueue(trial_, e);
    for (const auto& s : f.subspan(10)) w.enqueue(trial_, s);
    for (const auto& p : syn.raw.position) w.enqueue(trial_, p);
    w.enqueue_contact(trial_, syn.raw.contact_travel_mm, syn.raw.t0_mono_ns);
    w.finish_trial(trial_, TrialStatus::completed, {}, 0, "lee");
    EXPECT_TRUE(w.flush_durable());
    EXPECT_EQ(w.pending(), 0u);
    // Sample after the finish: still stored (append-only), logic error on a second finish logged.
    w.finish_trial(trial_, TrialStatus::aborted, "twice");
    EXPECT_TRUE(w.flush_durable());
    EXPECT_EQ(w.stats().rejected, 1u);
  }
  const auto raw = store_->load_raw(trial_);
  ASSERT_EQ(raw.force.size(), syn.raw.force.size());
  for (std::size_t i = 0; i < raw.force.size(); ++i) ASSERT_EQ(raw.force[i].mono_ns, syn.raw.force[i].mono_ns) << i;
  EXPECT_EQ(raw.position.size(), syn.raw.position.size());
  EXPECT_EQ(raw.phases.size(), syn.raw.phases.size());
  const auto t = store_->trial(trial_);
  EXPECT_EQ(t->status, TrialStatus::completed);
  EXPECT_DOUBLE_EQ(*t->contact_travel_mm, syn.raw.contact_travel_mm);
  EXPECT_EQ(store_->audit_log().back().action, "trial.completed");
  EXPECT_EQ(store_->audit_log().back().operator_name, "lee");
  EXPECT_NEAR(store_->compute_results(trial_).compressive_n, syn.peak_compressive_n, 1e-9);
}

TEST_F(WriterTest, UnknownTrialIsRejectedNotRetriedForever) {
  SampleWriter w(db_path_);
  w.enqueue(trial_ + 100, force(1));
  w.enqueue(trial_, force(2));
  EXPECT_TRUE(w.flush_durable());
  EXPECT_EQ(w.stats().rejected, 1u);
  EXPECT_EQ(w.stats().committed_force, 1u);
  EXPECT_EQ(stored_force(), 1);
}

// Shared body of the two storage-fault tests.
void fault_keeps_everything(SampleWriter& w, std::atomic<int>& reports, std::atomic<int>& code,
                            const std::function<void(SQLite::Database&)>& break_it,
                            const std::function<void(SQLite::Database&)>& fix_it, int expected_primary_code,
                            const std::string& dump_path, Id trial, const std::function<std::int64_t()>& stored) {
  for (int i = 0; i < 100; ++i) w.enqueue(trial, WriterTest::force_for_test(i));
  ASSERT_TRUE(w.flush_durable());
  ASSERT_EQ(stored(), 100);
  w.run_on_connection(break_it);
  const int n = 5000;  // several new pages' worth
  for (int i = 100; i < 100 + n; ++i) w.enqueue(trial, WriterTest::force_for_test(i));
  w.finish_trial(trial, TrialStatus::aborted, "storage failure");
  EXPECT_FALSE(w.flush_durable(2s));
  std::this_thread::sleep_for(500ms);  // a few retries
  for (int i = 100 + n; i < 110 + n; ++i) w.enqueue(trial, WriterTest::force_for_test(i));
  EXPECT_FALSE(w.flush_durable(1s));
  EXPECT_TRUE(w.failing());
  EXPECT_EQ(reports.load(), 1) << "reported once, not on every retry";
  EXPECT_EQ(code.load() & 0xff, expected_primary_code);
  EXPECT_EQ(w.pending(), static_cast<std::size_t>(n + 10 + 1));
  EXPECT_EQ(stored(), 100);
  EXPECT_GT(w.stats().failed_commits, 1u);
  EXPECT_NE(w.stats().last_error.find("records"), std::string::npos);

  // The recovery dump holds every pending record, with its trial id.
  // The raw samples carry the seq they get once committed (after the 100 stored ones).
  EXPECT_EQ(w.dump_pending(dump_path).records, static_cast<std::size_t>(n + 10 + 1));
  std::istringstream lines(test::read_file(dump_path));
  std::string line;
  int forces = 0, finishes = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j.at("trial_id").get<Id>(), trial);
    if (j.at("kind") == "force") {
      EXPECT_EQ(j.at("seq").get<int>(), 100 + forces++);
    }
    if (j.at("kind") == "finish") {
      ++finishes;
      EXPECT_EQ(j.at("reason"), "storage failure");
    }
  }
  EXPECT_EQ(forces, n + 10);
  EXPECT_EQ(finishes, 1);

  // Storage back: the same records are committed once, in order.
  w.run_on_connection(fix_it);
  EXPECT_TRUE(w.flush_durable(5s));
  EXPECT_FALSE(w.failing());
  EXPECT_EQ(w.pending(), 0u);
  EXPECT_EQ(stored(), 100 + n + 10);
}

TEST_F(WriterTest, DatabaseFullKeepsSamplesReportsOnceAndRecovers) {
  std::atomic<int> reports{0}, code{0};
  SampleWriter w(db_path_, {}, [&](const WriteError& e) {
    ++reports;
    code = e.sqlite_code;
  });
  fault_keeps_everything(
      w, reports, code,
      [](SQLite::Database& db) {
        const int pages = db.execAndGet("PRAGMA page_count").getInt();
        db.exec("PRAGMA max_page_count = " + std::to_string(pages));  // no room to grow
      },
      [](SQLite::Database& db) { db.exec("PRAGMA max_page_count = 1073741823"); }, SQLITE_FULL, path("full.jsonl"),
      trial_, [&] { return stored_force(); });
  EXPECT_EQ(store_->trial(trial_)->status, TrialStatus::aborted);
  const auto raw = store_->load_raw(trial_);
  for (std::size_t i = 1; i < raw.force.size(); ++i) ASSERT_LE(raw.force[i - 1].mono_ns, raw.force[i].mono_ns);
}

TEST_F(WriterTest, ReadOnlyDatabaseKeepsSamplesReportsOnceAndRecovers) {
  std::atomic<int> reports{0}, code{0};
  SampleWriter w(db_path_, {}, [&](const WriteError& e) {
    ++reports;
    code = e.sqlite_code;
  });
  fault_keeps_everything(
      w, reports, code, [](SQLite::Database& db) { db.exec("PRAGMA query_only = 1"); },
      [](SQLite::Database& db) { db.exec("PRAGMA query_only = 0"); }, SQLITE_READONLY, path("ro.jsonl"), trial_,
      [&] { return stored_force(); });
}

TEST_F(WriterTest, DestructorDumpsWhatItCouldNotCommit) {
  const std::string dump = path("left.jsonl");
  {
    SampleWriterOptions o;
    o.recovery_path = dump;
    SampleWriter w(db_path_, o);
    w.run_on_connection([](SQLite::Database& db) { db.exec("PRAGMA query_only = 1"); });
    for (int i = 0; i < 7; ++i) w.enqueue(trial_, force(i));
  }
  std::istringstream lines(test::read_file(dump));
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) ++n;
  EXPECT_EQ(n, 7);
  EXPECT_EQ(stored_force(), 0);
}

}  // namespace
}  // namespace rig::db

namespace rig::db {
namespace {

// The daemon's Store (specimens, trials) and rig commands write while the SampleWriter
// commits on its own connection: no SQLITE_BUSY / BUSY_SNAPSHOT escapes, readers see a
// consistent, growing count.
// A producer thread that is stopped and joined however the test body ends: a failed
// assertion or an exception (a Store call's SQLITE_BUSY) is then reported as such, where a
// joinable std::thread destroyed by the unwinding ended the whole binary in std::terminate.
class Producer {
 public:
  template <class Fn>
  explicit Producer(Fn fn) : thread_([this, fn] { for (std::int64_t i = 0; !done_; ++i) fn(i); }) {}
  ~Producer() { stop(); }
  void stop() {
    done_ = true;
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::atomic<bool> done_{false};
  std::thread thread_;
};

TEST_F(WriterTest, StoreWritesAndReadersAlongsideTheWriter) {
  SampleWriterOptions o;
  o.max_latency = std::chrono::milliseconds(10);
  SampleWriter w(db_path_, o);
  Producer producer([&](std::int64_t i) {
    w.enqueue(trial_, force(i));
    if (i % 20 == 0) std::this_thread::sleep_for(1ms);
  });
  auto reader = Store::open(db_path_, OpenMode::read_only);
  std::int64_t last = 0;
  for (int i = 0; i < 40; ++i) {
    auto m = *common::find_builtin_method("paper-50");
    m.version = 100 + i;
    const Id mid = store_->ensure_method(m);
    const Id t = store_->begin_trial(test::start(store_->add_specimen(common::reference_specimen("sandy loam", 10)), mid));
    store_->abort_trial(t, "test");
    const auto n = reader.trial(trial_)->n_force;
    EXPECT_GE(n, last);
    last = n;
  }
  producer.stop();
  EXPECT_TRUE(w.flush_durable());
  EXPECT_EQ(w.stats().failed_commits, 0u);
  EXPECT_EQ(stored_force(), static_cast<std::int64_t>(w.stats().committed_force));
}

// A writer that cannot keep up (every insert slowed by a trigger to 200 us, fed about
// 10 000 samples/s: 2 s of commits per second) holds the write lock back to back. SQLite's busy
// handler is not fair: it retries a waiting BEGIN IMMEDIATE about 60 times in the 5 s busy
// timeout, and a retry that lands inside the writer's next transaction fails again. Before,
// the writer started its next transaction one commit interval after the last (5 ms here)
// however long the commit took, so the Store's begin_trial met a held lock at nearly every
// retry and failed with "database is locked" (the std::terminate once seen under ASan on a
// loaded machine was that exception unwinding past a joinable thread in the test above).
// Now the writer leaves the lock free for at least a quarter of each commit's duration.
TEST_F(WriterTest, ASaturatedWriterLeavesOtherConnectionsTheirTurn) {
  SampleWriterOptions o;
  o.max_latency = std::chrono::milliseconds(10);
  SampleWriter w(db_path_, o);
  w.run_on_connection([](SQLite::Database& db) {
    db.createFunction("slow_insert", 0, false, nullptr, [](sqlite3_context* ctx, int, sqlite3_value**) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      sqlite3_result_null(ctx);
    });
    db.exec("CREATE TEMP TRIGGER slow_force AFTER INSERT ON main.force_samples BEGIN SELECT slow_insert(); END");
  });
  Producer producer([&](std::int64_t i) {
    w.enqueue(trial_, force(i));
    if (i % 10 == 0) std::this_thread::sleep_for(1ms);  // ~10 000 samples/s: 2 s of commits a second
  });
  std::this_thread::sleep_for(300ms);  // the backlog builds: commits now take longer than the interval
  // Each write of the Store's must get through within the busy timeout (it threw "database
  // is locked" at the first, add_specimen, in 3 of 3 runs before).
  auto timed = [](const char* what, auto&& fn) {
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_NO_THROW(fn()) << what;
    std::printf("%s beside a saturated writer: %.0f ms\n", what,
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  };
  Id sp = 0, mid = 0, t = 0;
  timed("add_specimen", [&] { sp = store_->add_specimen(common::reference_specimen("sandy loam", 15)); });
  if (HasFatalFailure()) return;
  timed("ensure_method", [&] { mid = store_->ensure_method(*common::find_builtin_method("paper-50")); });
  for (int i = 0; i < 3 && !HasFatalFailure(); ++i) {
    timed("begin_trial", [&] { t = store_->begin_trial(test::start(sp, mid)); });
    if (!HasFatalFailure()) timed("abort_trial", [&] { store_->abort_trial(t, "test"); });
  }
  if (HasFatalFailure()) return;
  producer.stop();
  w.run_on_connection([](SQLite::Database& db) { db.exec("DROP TRIGGER slow_force"); });  // the backlog goes fast
  EXPECT_TRUE(w.flush_durable());
  EXPECT_EQ(stored_force(), static_cast<std::int64_t>(w.stats().committed_force));
}

}  // namespace
}  // namespace rig::db
