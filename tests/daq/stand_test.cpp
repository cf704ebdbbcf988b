// The ESM303 driver over a real pseudo-terminal pair: the test plays the stand.
#include <gtest/gtest.h>

#include "pty_pair.hpp"
#include "rig/common/time.hpp"
#include "rig/daq/esm303_protocol.hpp"
#include "rig/daq/stand.hpp"

using namespace rig::daq;
using namespace std::chrono_literals;
using rig::daq::test::PtyPair;
using rig::daq::test::run_until;

namespace {
StandSettings settings_for(const PtyPair& pty, std::chrono::milliseconds poll = 20ms,
                           std::chrono::milliseconds timeout = 200ms) {
  StandSettings s;
  s.serial.port = pty.slave_path();
  s.poll_interval = poll;
  s.reply_timeout = timeout;
  return s;
}
}  // namespace

TEST(StandDriver, QueuedCommandsGoOutInOrder) {
  PtyPair pty;
  boost::asio::io_context io;
  auto stand = make_esm303_stand(io, settings_for(pty));
  ASSERT_TRUE(stand->open().ok());
  stand->set_speed(500);
  stand->move_down();
  stand->zero_travel();
  stand->set_limits(-80.0, 10.7);
  stand->move_up();
  std::string heard;
  // 'i' (millimetres) is sent on open.
  const std::string expected = "ie0500.0dzg-080.00h010.70u";
  ASSERT_TRUE(run_until(io, [&] { return heard.size() >= expected.size(); }, [&] { heard += pty.read_available(); }));
  EXPECT_EQ(heard, expected);
}

TEST(StandDriver, PollsTravelWithOneQueryOutstanding) {
  PtyPair pty;
  boost::asio::io_context io;
  auto stand = make_esm303_stand(io, settings_for(pty, 5ms, 500ms));
  std::vector<rig::common::PositionSample> pos;
  stand->on_position([&](const rig::common::PositionSample& p) { pos.push_back(p); });
  ASSERT_TRUE(stand->open().ok());
  stand->start_polling();
  std::string heard;
  // Not answering for 100 ms (20 poll periods): still one single 'x'.
  run_until(io, [] { return false; }, [&] { heard += pty.read_available(); }, 100ms);
  EXPECT_EQ(heard, "ix");
  const std::int64_t before = rig::common::monotonic_ns_now();
  pty.write("-7.52 mm\r\n");
  ASSERT_TRUE(run_until(io, [&] { return !pos.empty(); }));
  EXPECT_DOUBLE_EQ(pos[0].travel_mm, -7.52);
  EXPECT_GE(pos[0].mono_ns, before);
  EXPECT_EQ(stand->last_reply_mono_ns(), pos[0].mono_ns);
  // Answering every query keeps the samples coming.
  heard.clear();
  double travel = -7.52;
  auto stand_side = [&] {
    for (char c : pty.read_available())
      if (c == 'x') pty.write(esm303::format_travel_reply(travel -= 0.01));
  };
  ASSERT_TRUE(run_until(io, [&] { return pos.size() >= 10; }, stand_side));
  EXPECT_LT(pos.back().travel_mm, -7.52);
  stand->stop_polling();
  run_until(io, [] { return false; }, stand_side, 30ms);
  EXPECT_EQ(pty.read_available(20ms), "");
}

// A slow phase polls less often; a faster one takes effect at once, not after the query
// already scheduled at the slow rate (at 500 mm/min, 100 ms is 0.83 mm unwatched).
TEST(StandDriver, PollIntervalChangesWhilePolling) {
  PtyPair pty;
  boost::asio::io_context io;
  auto stand = make_esm303_stand(io, settings_for(pty, 10ms, 500ms));
  ASSERT_TRUE(stand->open().ok());
  int queries = 0;
  auto stand_side = [&] {
    for (char c : pty.read_available())
      if (c == 'x') {
        ++queries;
        pty.write("-1.00 mm\r\n");
      }
  };
  stand->start_polling();
  run_until(io, [] { return false; }, stand_side, 300ms);
  const int fast = queries;
  stand->set_poll_interval(100ms);
  run_until(io, [] { return false; }, stand_side, 60ms);  // the query already scheduled goes out
  queries = 0;
  run_until(io, [] { return false; }, stand_side, 500ms);
  const int slow = queries;
  EXPECT_GE(fast, 15);  // ~30 at 10 ms
  EXPECT_GE(slow, 3);   // ~5 at 100 ms
  EXPECT_LE(slow, 7);
  // Back to 10 ms: the next query within a few ms, not at the 100 ms one scheduled.
  run_until(io, [] { return false; }, stand_side, 20ms);
  stand->set_poll_interval(10ms);
  queries = 0;
  ASSERT_TRUE(run_until(io, [&] { return queries > 0; }, stand_side, 50ms));
  stand->stop_polling();
}

TEST(StandDriver, StopNowIsWrittenBeforeAnyQueuedCommand) {
  PtyPair pty;
  boost::asio::io_context io;
  auto stand = make_esm303_stand(io, settings_for(pty, 5ms, 1000ms));
  ASSERT_TRUE(stand->open().ok());
  stand->start_polling();
  std::string heard;
  ASSERT_TRUE(run_until(io, [&] { return heard.find('x') != std::string::npos; }, [&] { heard += pty.read_available(); }));
  // The travel query is outstanding (unanswered), so these wait in the queue.
  stand->set_speed(5);
  stand->move_up();
  const std::int64_t t0 = rig::common::monotonic_ns_now();
  ASSERT_TRUE(stand->stop_now().ok());
  // Without running the io_context: the stop is already on the wire.
  std::string after = pty.read_available(1000ms);
  const std::int64_t t1 = rig::common::monotonic_ns_now();
  ASSERT_EQ(after, "s");
  RecordProperty("stop_now_to_master_us", std::to_string((t1 - t0) / 1000));
  std::printf("stop_now -> byte readable on the pty master: %.1f us\n", (t1 - t0) / 1e3);
  // Answer the query: the queue resumes with the speed, and the dropped move never goes out.
  pty.write("-1.00 mm\r\n");
  std::string rest;
  run_until(io, [&] { return rest.find("e0005.0") != std::string::npos; }, [&] { rest += pty.read_available(); });
  stand->stop_polling();
  run_until(io, [] { return false; }, [&] { rest += pty.read_available(); }, 30ms);
  EXPECT_EQ(rest.find('u'), std::string::npos) << rest;
  EXPECT_EQ(rest.rfind("e0005.0", 0), 0u) << rest;
  EXPECT_EQ(stand->stats().stops_sent, 1u);
}

TEST(StandDriver, SilentStandIsAFaultButThePortStaysOpen) {
  PtyPair pty;
  boost::asio::io_context io;
  auto stand = make_esm303_stand(io, settings_for(pty, 10ms, 50ms));
  std::vector<rig::common::Error> faults;
  stand->on_fault([&](const rig::common::Error& e) { faults.push_back(e); });
  ASSERT_TRUE(stand->open().ok());
  stand->start_polling();
  ASSERT_TRUE(run_until(io, [&] { return !faults.empty(); }, [&] { pty.read_available(); }));
  EXPECT_EQ(faults[0].code, errc::reply_timeout);
  EXPECT_NE(faults[0].message.find("'x'"), std::string::npos) << faults[0].message;
  EXPECT_TRUE(stand->is_open());
  EXPECT_TRUE(stand->stop_now().ok());
  EXPECT_GE(stand->stats().timeouts, 1u);
}

TEST(StandDriver, PortVanishingIsAFaultAndStopReportsIt) {
  PtyPair pty;
  boost::asio::io_context io;
  auto stand = make_esm303_stand(io, settings_for(pty));
  std::vector<rig::common::Error> faults;
  stand->on_fault([&](const rig::common::Error& e) { faults.push_back(e); });
  ASSERT_TRUE(stand->open().ok());
  pty.close_master();
  // Before the driver has noticed: the direct write fails and says so.
  auto st = stand->stop_now();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, errc::port_vanished) << st.error().message;
  ASSERT_TRUE(run_until(io, [&] { return !faults.empty(); }));
  EXPECT_EQ(faults[0].code, errc::port_vanished);
  EXPECT_FALSE(stand->is_open());
  // After: closed.
  st = stand->stop_now();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, errc::not_open);
}

TEST(StandDriver, StopOnANeverOpenedStandIsAnError) {
  boost::asio::io_context io;
  StandSettings s;
  s.serial.port = "/dev/does-not-exist-rig";
  auto stand = make_esm303_stand(io, s);
  auto o = stand->open();
  ASSERT_FALSE(o.ok());
  EXPECT_NE(o.error().message.find("/dev/does-not-exist-rig"), std::string::npos);
  auto st = stand->stop_now();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, errc::not_open);
}

TEST(StandDriver, OutOfRangeSpeedIsNotSent) {
  PtyPair pty;
  boost::asio::io_context io;
  auto stand = make_esm303_stand(io, settings_for(pty));
  std::vector<rig::common::Error> faults;
  stand->on_fault([&](const rig::common::Error& e) { faults.push_back(e); });
  ASSERT_TRUE(stand->open().ok());
  stand->set_speed(5000);
  stand->move_down();
  std::string heard;
  ASSERT_TRUE(run_until(io, [&] { return heard.size() >= 2; }, [&] { heard += pty.read_available(); }));
  EXPECT_EQ(heard, "id");
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_EQ(faults[0].code, errc::bad_argument);
}

TEST(StandDriver, MayBeDestroyedFromItsOwnCallbacks) {
  PtyPair pty;
  boost::asio::io_context io;
  auto stand = make_esm303_stand(io, settings_for(pty, 5ms, 30ms));
  bool faulted = false;
  stand->on_fault([&](const rig::common::Error&) {
    faulted = true;
    stand.reset();
  });
  ASSERT_TRUE(stand->open().ok());
  stand->start_polling();
  ASSERT_TRUE(run_until(io, [&] { return faulted; }, [&] { pty.read_available(); }));  // silent: timeout
  EXPECT_FALSE(stand);
  run_until(io, [] { return false; }, 50ms);
}

TEST(StandDriver, StatusAndLimitQueries) {
  PtyPair pty;
  boost::asio::io_context io;
  auto stand = make_esm303_stand(io, settings_for(pty, 20ms, 300ms));
  std::vector<rig::common::PositionSample> pos;
  stand->on_position([&](const rig::common::PositionSample& p) { pos.push_back(p); });
  ASSERT_TRUE(stand->open().ok());
  std::optional<rig::common::Result<StandState>> st;
  std::optional<rig::common::Result<StandLimits>> lim;
  stand->request_status([&](rig::common::Result<StandState> r) { st = std::move(r); });
  stand->read_limits([&](rig::common::Result<StandLimits> r) { lim = std::move(r); });
  std::string log;
  auto stand_side = [&] {
    for (char c : pty.read_available()) {
      log += c;
      if (c == 'p') pty.write("junk\r\nDL\r\n");  // a line that does not answer 'p' is skipped
      if (c == 'v') pty.write("-80.00 mm\r\n");
      if (c == 'w') pty.write("010.70\r\n");     // bare number (as some firmware sends)
    }
  };
  ASSERT_TRUE(run_until(io, [&] { return st && lim; }, stand_side));
  EXPECT_EQ(log, "ipvw");
  ASSERT_TRUE(st->ok());
  EXPECT_EQ(st->value().motion, StandState::Motion::down);
  EXPECT_EQ(st->value().mode, 'L');
  ASSERT_TRUE(lim->ok());
  EXPECT_DOUBLE_EQ(lim->value().lower_mm, -80.0);
  EXPECT_DOUBLE_EQ(lim->value().upper_mm, 10.7);
  EXPECT_TRUE(pos.empty());  // limit replies look like travel but are not positions
  EXPECT_EQ(stand->stats().bad_lines, 1u);

  // Unanswered: the callback gets the timeout.
  std::optional<rig::common::Result<StandState>> silent;
  stand->request_status([&](rig::common::Result<StandState> r) { silent = std::move(r); });
  ASSERT_TRUE(run_until(io, [&] { return silent.has_value(); }, [&] { pty.read_available(); }));
  ASSERT_FALSE(silent->ok());
  EXPECT_EQ(silent->error().code, errc::reply_timeout);
}
