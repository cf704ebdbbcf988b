// rig::daq probe: what the received bytes show (pure), the query's safety, and real
// pseudo-terminals with nothing or a busy holder on them. The instruments themselves are
// probed through rig-emulate in tests/probe/.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>

#include "pty_pair.hpp"
#include "rig/daq/errors.hpp"
#include "rig/daq/probe.hpp"
#include "rig/daq/serial_port.hpp"

using namespace rig::daq;

TEST(Probe, QueryIsTheStatusRequestThenTheReadCommand) {
  auto q = probe_query(0);
  ASSERT_TRUE(q);
  EXPECT_EQ(*q, "p\r\n00RW\r\n");
  EXPECT_TRUE(probe_query_is_stand_safe(*q));
  EXPECT_EQ(*probe_query(42), "p\r\n42RW\r\n");
  EXPECT_FALSE(probe_query(100));
  for (char c : std::string("udsoeghzi")) EXPECT_FALSE(probe_query_is_stand_safe(std::string(1, c))) << c;
  EXPECT_TRUE(probe_query_is_stand_safe("x"));
}

// What a UART at `recv` baud assembles from 8N1 `bytes` sent at `send` baud: ideal edges,
// the receiver idle before, a falling edge confirmed half a bit later, data sampled at the
// bit centres, bytes with a framing error kept (a stand might act on them).
std::vector<unsigned> heard_at(const std::string& bytes, long send, long recv) {
  const long k = 115200L * 32, ts = k / send, tr = k / recv;  // ticks; every rate divides 115200
  std::vector<int> bits;
  for (unsigned char b : bytes) {
    bits.push_back(0);
    for (int i = 0; i < 8; ++i) bits.push_back((b >> i) & 1);
    bits.push_back(1);
  }
  const auto level = [&](long t) { return t / ts >= static_cast<long>(bits.size()) ? 1 : bits[t / ts]; };
  std::vector<unsigned> out;
  int prev = 1;
  for (long t = 0; t < static_cast<long>(bits.size()) * ts + 20 * tr;) {
    const int l = level(t);
    if (prev == 1 && l == 0 && level(t + tr / 2) == 0) {
      unsigned v = 0;
      for (int i = 0; i < 8; ++i) v |= static_cast<unsigned>(level(t + tr * 3 / 2 + i * tr)) << i;
      out.push_back(v);
      t += tr * 19 / 2;
      prev = level(t);
      continue;
    }
    prev = l;
    t += tr / 16;
  }
  return out;
}

TEST(Probe, AStandAtAnotherRateHearsNoMotionLetter) {
  // The query reaches the stand at the 7 rates that are not its own: what its UART makes of
  // it must hold no ESM303 motion or setting letter either.
  const std::string query = *probe_query(0);
  EXPECT_EQ(heard_at(query, 9600, 9600), std::vector<unsigned>(query.begin(), query.end()));
  for (int send : default_probe_bauds())
    for (int recv : default_probe_bauds()) {
      const auto heard = heard_at(query, send, recv);
      EXPECT_TRUE(probe_query_is_stand_safe(std::string(heard.begin(), heard.end())))
          << "sent at " << send << ", the stand at " << recv;
    }
}

TEST(Probe, StreamFramesOfEachFormat) {
  const std::string w = "   12.34";
  const std::pair<FrameFormat, std::string> cases[] = {
      {FrameFormat::cas22, encode_cas22(Stability::stable, false, 0, 0xC5, w, WeightUnit::kg)},
      {FrameFormat::cas10, encode_cas10(w)},
      {FrameFormat::and18, encode_and18(Stability::stable, false, w, WeightUnit::kg)},
  };
  for (const auto& [format, frame] : cases) {
    // A partial frame first, as when the port is opened mid-frame.
    const std::string bytes = frame.substr(5) + frame + frame;
    const ProbeReading r = classify_probe_bytes(bytes, 0);
    ASSERT_TRUE(r.indicator) << to_string(format);
    ASSERT_TRUE(r.found_indicator);
    EXPECT_EQ(r.found_indicator->format, format);
    EXPECT_EQ(r.found_indicator->mode, IndicatorMode::stream);
    ASSERT_TRUE(r.found_indicator->sample);
    EXPECT_NEAR(*r.found_indicator->sample->weight, 12.34, 1e-9);
    EXPECT_TRUE(r.done);
    EXPECT_FALSE(classify_probe_bytes(frame, 0).done) << "one frame: wait for a second";
  }
}

TEST(Probe, CommandModeIsTheUnknownReplyThenOneFrame) {
  const std::string frame = encode_and18(Stability::stable, false, "    0.50", WeightUnit::kg);
  const ProbeReading r = classify_probe_bytes("?\r\n" + frame, 7);
  ASSERT_TRUE(r.found_indicator);
  EXPECT_EQ(r.found_indicator->mode, IndicatorMode::command);
  EXPECT_EQ(r.found_indicator->format, FrameFormat::and18);
  EXPECT_EQ(r.found_indicator->device_id, 7);
  EXPECT_TRUE(r.done);
  const ProbeReading other_id = classify_probe_bytes("?\r\n", 0);
  ASSERT_TRUE(other_id.found_indicator);
  EXPECT_FALSE(other_id.found_indicator->sample);
  EXPECT_FALSE(other_id.done) << "the frame may still come";
}

TEST(Probe, StandStatusLineAndGarbage) {
  const ProbeReading s = classify_probe_bytes("SC\r\n", 0);
  EXPECT_TRUE(s.stand);
  EXPECT_FALSE(s.indicator);
  EXPECT_EQ(*s.stand_status, "SC");
  EXPECT_EQ(classify_probe_bytes("", 0).seen, "silence");
  const ProbeReading g = classify_probe_bytes(std::string(100, '\xE5'), 0);
  EXPECT_FALSE(g.indicator || g.stand);
  EXPECT_EQ(g.seen, "garbage");
  EXPECT_TRUE(g.done) << "a wrong rate is given up early";
}

TEST(Probe, SilentPortIsNothingAnsweredAtEveryRate) {
  test::PtyPair pty;
  const auto t0 = std::chrono::steady_clock::now();
  const ProbeResult r = probe_port(pty.slave_path());
  const auto took = std::chrono::steady_clock::now() - t0;
  EXPECT_EQ(r.outcome, ProbeOutcome::nothing);
  ASSERT_EQ(r.tried.size(), default_probe_bauds().size());
  for (std::size_t i = 0; i < r.tried.size(); ++i) {
    EXPECT_EQ(r.tried[i].baud, default_probe_bauds()[i]);
    EXPECT_EQ(r.tried[i].seen, "silence");
  }
  EXPECT_LT(took, std::chrono::seconds(3));
  // What a silent port received: the query once per rate, nothing else.
  const std::string sent = pty.read_available(std::chrono::milliseconds(50));
  std::string expected;
  for (std::size_t i = 0; i < r.tried.size(); ++i) expected += *probe_query(0);
  EXPECT_EQ(sent, expected);
}

TEST(Probe, HeldPortIsAnErrorNotAProbe) {
  test::PtyPair pty;
  auto holder = open_serial(SerialSettings{pty.slave_path(), 9600, "8N1"});
  ASSERT_TRUE(holder);
  const ProbeResult r = probe_port(pty.slave_path());
  ::close(holder->fd);
  EXPECT_EQ(r.outcome, ProbeOutcome::error);
  ASSERT_TRUE(r.error);
  EXPECT_EQ(r.error->code, make_error_code(errc::port_busy)) << r.error->message;
  EXPECT_TRUE(r.tried.empty());
}

TEST(Probe, MissingPortIsAnError) {
  const ProbeResult r = probe_port("/dev/pts/does-not-exist");
  EXPECT_EQ(r.outcome, ProbeOutcome::error);
  ASSERT_TRUE(r.error);
}
