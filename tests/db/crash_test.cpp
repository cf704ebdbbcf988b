// SIGKILL in the middle of ingest (the crash loop of tests/reliability, at the storage
// level, without rigd): a child process
// streams samples through SampleWriter and reports how many were committed; the parent
// kills it at a random moment. After each kill: integrity_check is ok, every sample the
// child saw committed is there, seq is contiguous, and the trial is recovered as aborted.
#include <SQLiteCpp/Statement.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <random>
#include <thread>

#include "synthetic_trial.hpp"
#include "rig/common/reference.hpp"
#include "rig/test/temp_dir.hpp"
#include "rig/common/time.hpp"
#include "rig/db/sample_writer.hpp"
#include "rig/db/store.hpp"

namespace rig::db {
namespace {

class CrashTest : public test::TempDirTest {};

[[noreturn]] void child(const std::string& db, Id trial, int fd) {
  try {
    SampleWriterOptions o;
    o.max_latency = std::chrono::milliseconds(20);
    SampleWriter w(db, o);
    for (std::int64_t i = 0;; ++i) {
      const std::int64_t now = common::monotonic_ns_now();
      w.enqueue(trial, common::ForceSample{now, now, 0.1 * static_cast<double>(i % 100), true, false, false});
      if (i % 50 == 0) {
        std::uint64_t c = w.stats().committed_force;
        if (::write(fd, &c, sizeof c) != sizeof c) ::_exit(3);
        std::this_thread::sleep_for(std::chrono::microseconds(500));
      }
    }
  } catch (...) {
    ::_exit(2);
  }
}

TEST_F(CrashTest, KilledWriterLosesNothingCommitted) {
  const std::string db = path("crash.db");
  std::mt19937 rng(20261212);
  std::uniform_int_distribution<int> delay_ms(30, 250);
  const int kills = 12;
  std::uint64_t total_committed = 0;
  for (int k = 0; k < kills; ++k) {
    Id trial = 0;
    {
      auto s = Store::open(db);  // closed before fork: no SQLite connection crosses it
      const Id sp = s.add_specimen(common::reference_specimen("sandy loam", 10));
      trial = s.begin_trial(test::start(sp, s.ensure_method(*common::find_builtin_method("paper-500"))));
    }
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(fds[0]);
      child(db, trial, fds[1]);
    }
    ::close(fds[1]);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "child exited by itself with " << WEXITSTATUS(status);
    std::uint64_t committed = 0, c = 0;
    while (::read(fds[0], &c, sizeof c) == sizeof c) committed = c;
    ::close(fds[0]);

    auto s = Store::open(db);  // quick_check passes, or this throws
    EXPECT_EQ(s.sql().execAndGet("PRAGMA integrity_check").getString(), "ok");
    const auto n = s.sql().execAndGet("SELECT count(*) FROM force_samples WHERE trial_id = " + std::to_string(trial)).getInt64();
    const auto t = s.trial(trial);
    EXPECT_GE(static_cast<std::uint64_t>(n), committed) << "kill " << k;
    total_committed += committed;
    EXPECT_EQ(t->n_force, n) << "seq not contiguous";
    EXPECT_EQ(s.abort_running_trials("daemon restart"), 1);
    EXPECT_EQ(s.trial(trial)->abort_reason, "daemon restart");
  }
  // The kills landed while samples were being committed, not before the first commit.
  EXPECT_GT(total_committed, 0u);
}

}  // namespace
}  // namespace rig::db
