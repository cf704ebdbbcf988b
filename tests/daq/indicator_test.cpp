// The CI-600A driver over a real pseudo-terminal pair.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "pty_pair.hpp"
#include "rig/common/time.hpp"
#include "rig/common/units.hpp"
#include "rig/daq/indicator.hpp"

using namespace rig::daq;
using namespace std::chrono_literals;
using rig::daq::test::PtyPair;
using rig::daq::test::run_until;

namespace {
std::string frame(const char* weight, Stability s = Stability::stable) {
  return encode_cas22(s, false, 0x2C, 0xC0, weight, WeightUnit::kg);
}
IndicatorSettings settings_for(const PtyPair& pty) {
  IndicatorSettings s;
  s.serial.port = pty.slave_path();
  return s;
}
}  // namespace

TEST(IndicatorDriver, StreamFramesBecomeStampedSamples) {
  PtyPair pty;
  boost::asio::io_context io;
  Indicator ind(io, settings_for(pty));
  std::vector<rig::common::ForceSample> got;
  ind.on_sample([&](const rig::common::ForceSample& s) { got.push_back(s); });
  ASSERT_TRUE(ind.open().ok());
  ASSERT_TRUE(ind.is_open());

  const std::int64_t t0 = rig::common::monotonic_ns_now();
  const std::string a = frame("   -0.52"), b = frame("    12.3", Stability::unstable);
  pty.write("\x07garbage" + a.substr(0, 10));  // garbage, then half a frame
  ASSERT_FALSE(run_until(io, [&] { return !got.empty(); }, 50ms));  // nothing complete yet
  const std::int64_t before_last_byte = rig::common::monotonic_ns_now();
  pty.write(a.substr(10) + b + frame("  150.00", Stability::overload));
  ASSERT_TRUE(run_until(io, [&] { return got.size() == 3; }));

  EXPECT_DOUBLE_EQ(got[0].force_n, -0.52 * rig::common::kNewtonPerKgf);
  EXPECT_TRUE(got[0].stable);
  EXPECT_FALSE(got[1].stable);
  EXPECT_TRUE(got[2].overload);
  // Stamped when the last byte arrived, not when the first half did.
  EXPECT_GE(got[0].mono_ns, before_last_byte);
  EXPECT_GT(got[0].mono_ns, t0);
  EXPECT_GT(got[0].wall_ns, 0);
  EXPECT_LE(got[0].mono_ns, got[2].mono_ns);
  EXPECT_EQ(ind.stats().frames, 3u);
  EXPECT_EQ(ind.stats().bad_bytes, 8u);
  EXPECT_EQ(ind.stats().last_frame_mono_ns, got[2].mono_ns);
}

// read_hold: the stream is read in batches (a few reads for many frames), every frame still
// arrives, in order, stamped close to when it was written, not when its batch was read.
TEST(IndicatorDriver, ReadHoldBatchesReadsAndKeepsArrivalTimes) {
  PtyPair pty;
  boost::asio::io_context io;
  auto st = settings_for(pty);
  st.serial.baud = 115200;  // 22 bytes take 1.9 ms of a 5 ms period
  st.read_hold = 20ms;
  Indicator ind(io, st);
  std::vector<rig::common::ForceSample> got;
  std::vector<std::int64_t> delivered_ns;  // when each sample reached us: about its read's time
  ind.on_sample([&](const rig::common::ForceSample& s) {
    got.push_back(s);
    delivered_ns.push_back(rig::common::monotonic_ns_now());
  });
  ASSERT_TRUE(ind.open().ok());

  constexpr int kFrames = 300;  // 1.5 s at A/D 200/s
  std::vector<std::int64_t> written(kFrames);
  std::thread instrument([&] {
    auto next = std::chrono::steady_clock::now();
    for (int i = 0; i < kFrames; ++i) {
      std::this_thread::sleep_until(next += 5ms);
      char w[16];
      std::snprintf(w, sizeof w, "%8.2f", i * 0.01);
      const std::string f = frame(w);
      written[static_cast<std::size_t>(i)] = rig::common::monotonic_ns_now();
      pty.write(f);
    }
  });
  const bool all = run_until(io, [&] { return got.size() >= kFrames; }, 5000ms);
  instrument.join();
  ASSERT_TRUE(all) << got.size() << " of " << kFrames << " frames";
  std::vector<double> off_ms;
  std::vector<double> read_off_ms;  // what stamping each frame with its read's time would give
  for (int i = 0; i < kFrames; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto& s = got[k];
    EXPECT_NEAR(s.force_n, i * 0.01 * rig::common::kNewtonPerKgf, 1e-9) << "frame " << i;  // none lost, in order
    if (i > 0) EXPECT_GE(s.mono_ns, got[k - 1].mono_ns) << "frame " << i;
    off_ms.push_back(std::abs(s.mono_ns - written[k]) / 1e6);
    read_off_ms.push_back(std::abs(delivered_ns[k] - written[k]) / 1e6);
  }
  std::sort(off_ms.begin(), off_ms.end());
  std::sort(read_off_ms.begin(), read_off_ms.end());
  const double median_ms = off_ms[off_ms.size() / 2];
  const double read_median_ms = read_off_ms[read_off_ms.size() / 2];
  std::printf(
      "read_hold 20 ms: %llu reads for %d frames; stamp - write time: median %.2f ms, max %.2f ms; "
      "read time - write time: median %.2f ms\n",
      static_cast<unsigned long long>(ind.stats().reads), kFrames, median_ms, off_ms.back(), read_median_ms);
  EXPECT_LT(ind.stats().reads * 2, static_cast<std::uint64_t>(kFrames));
  // On a quiet machine the median is ~0.1 ms against ~5 ms for the read's own time. The test's
  // writer thread is not the indicator's crystal: on a loaded machine (6 busy processes on 2
  // cores) its 5 ms period jitters by milliseconds, no estimator built on the indicator's clock
  // can follow that, and the median rises to ~3.5 ms against ~9 ms. The exact stamping is
  // FrameClock's own test (pure, with a jitter-free source); here the claim is relative: the
  // stamps are closer to the truth than the read's time by a third at least, and a stamp is
  // never later than its read.
  EXPECT_LT(median_ms * 1.5, read_median_ms);
  EXPECT_LE(off_ms.back(), read_off_ms.back() + 1.0);
}

TEST(IndicatorDriver, ReadHoldOutOfRangeIsRefused) {
  PtyPair pty;
  boost::asio::io_context io;
  auto st = settings_for(pty);
  st.read_hold = std::chrono::milliseconds(kMaxReadHoldMs + 1);
  Indicator ind(io, st);
  const auto r = ind.open();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, errc::bad_settings);
  EXPECT_NE(r.error().message.find("read_hold"), std::string::npos) << r.error().message;
}

TEST(IndicatorDriver, OtherFormatsAndFraming) {
  for (auto fmt : {FrameFormat::cas10, FrameFormat::and18}) {
    PtyPair pty;
    boost::asio::io_context io;
    auto s = settings_for(pty);
    s.format = fmt;
    s.serial.baud = 115200;
    s.serial.framing = "7E1";
    Indicator ind(io, s);
    std::vector<IndicatorFrame> frames;
    ind.on_frame([&](const IndicatorFrame& f, const rig::common::ForceSample&) { frames.push_back(f); });
    ASSERT_TRUE(ind.open().ok());
    pty.write(fmt == FrameFormat::cas10 ? "    12.3\r\n" : "ST,NT,000013.5kg\r\n");
    ASSERT_TRUE(run_until(io, [&] { return frames.size() == 1; }));
    EXPECT_EQ(frames[0].format, fmt);
  }
}

TEST(IndicatorDriver, StreamModeCannotZeroInHardware) {
  PtyPair pty;
  boost::asio::io_context io;
  Indicator ind(io, settings_for(pty));
  ASSERT_TRUE(ind.open().ok());
  std::optional<rig::common::Status> st;
  ind.zero([&](rig::common::Status s) { st = std::move(s); });
  EXPECT_FALSE(st);  // never called inside zero()
  ASSERT_TRUE(run_until(io, [&] { return st.has_value(); }));
  ASSERT_FALSE(st->ok());
  EXPECT_EQ(st->error().code, errc::not_supported);
}

TEST(IndicatorDriver, CommandModePollsZeroesAndTares) {
  PtyPair pty;
  boost::asio::io_context io;
  auto s = settings_for(pty);
  s.mode = IndicatorMode::command;
  s.device_id = 7;
  s.poll_interval = 10ms;
  s.reply_timeout = 500ms;  // generous: the test must not flake on a loaded CI machine
  Indicator ind(io, s);
  std::vector<rig::common::ForceSample> got;
  ind.on_sample([&](const rig::common::ForceSample& x) { got.push_back(x); });
  ASSERT_TRUE(ind.open().ok());

  // The instrument: answers RW with a frame, MZ with its echo, MT with '!' (refused).
  std::string heard;
  int rw = 0, mz = 0, mt = 0;
  auto instrument = [&] {
    heard += pty.read_available();
    for (;;) {
      const auto eol = heard.find("\r\n");
      if (eol == std::string::npos) break;
      const std::string cmd = heard.substr(0, eol);
      heard.erase(0, eol + 2);
      if (cmd == "07RW") { ++rw; pty.write(frame("     1.0")); }
      else if (cmd == "07MZ") { ++mz; pty.write("07MZ\r\n"); }
      else if (cmd == "07MT") { ++mt; pty.write("!\r\n"); }
      else ADD_FAILURE() << "unexpected command '" << cmd << "'";
    }
  };
  ASSERT_TRUE(run_until(io, [&] { return got.size() >= 3; }, instrument));
  EXPECT_GE(rw, 3);

  std::optional<rig::common::Status> zst, tst;
  ind.zero([&](rig::common::Status x) { zst = std::move(x); });
  ASSERT_TRUE(run_until(io, [&] { return zst.has_value(); }, instrument));
  EXPECT_TRUE(zst->ok()) << zst->error().message;
  EXPECT_EQ(mz, 1);
  ind.tare([&](rig::common::Status x) { tst = std::move(x); });
  ASSERT_TRUE(run_until(io, [&] { return tst.has_value(); }, instrument));
  ASSERT_FALSE(tst->ok());
  EXPECT_EQ(tst->error().code, errc::device_refused);
  EXPECT_EQ(tst->error().message, "indicator could not tare (unstable?)");
  EXPECT_GE(ind.stats().replies, 2u);

  // A command nobody answers times out (the RW polls do too, silently).
  std::optional<rig::common::Status> silent;
  ind.zero([&](rig::common::Status x) { silent = std::move(x); });
  ASSERT_TRUE(run_until(io, [&] { return silent.has_value(); }, [&] { pty.read_available(); }));
  ASSERT_FALSE(silent->ok());
  EXPECT_EQ(silent->error().code, errc::reply_timeout);
}

TEST(IndicatorDriver, CommandModeRefusedZeroNamesTheCause) {
  PtyPair pty;
  boost::asio::io_context io;
  auto s = settings_for(pty);
  s.mode = IndicatorMode::command;
  s.poll_interval = 1000ms;  // keep the RW polls out of the way after the first
  Indicator ind(io, s);
  ASSERT_TRUE(ind.open().ok());
  std::string heard;
  auto instrument = [&] {
    heard += pty.read_available();
    std::size_t eol;
    while ((eol = heard.find("\r\n")) != std::string::npos) {
      const std::string cmd = heard.substr(0, eol);
      heard.erase(0, eol + 2);
      pty.write(cmd == "00RW" ? frame("     0.0") : "!\r\n");
    }
  };
  std::optional<rig::common::Status> st;
  ind.zero([&](rig::common::Status x) { st = std::move(x); });
  ASSERT_TRUE(run_until(io, [&] { return st.has_value(); }, instrument));
  ASSERT_FALSE(st->ok());
  EXPECT_EQ(st->error().message, "indicator could not zero (unstable?)");
}

TEST(IndicatorDriver, PortVanishingIsAFault) {
  PtyPair pty;
  boost::asio::io_context io;
  Indicator ind(io, settings_for(pty));
  std::optional<rig::common::Error> fault;
  ind.on_fault([&](const rig::common::Error& e) { fault = e; });
  ASSERT_TRUE(ind.open().ok());
  pty.write(frame("     0.0"));
  ASSERT_TRUE(run_until(io, [&] { return ind.stats().frames == 1; }));
  pty.close_master();
  ASSERT_TRUE(run_until(io, [&] { return fault.has_value(); }));
  EXPECT_EQ(fault->code, errc::port_vanished);
  EXPECT_NE(fault->message.find(pty.slave_path()), std::string::npos) << fault->message;
  EXPECT_FALSE(ind.is_open());
}

TEST(IndicatorDriver, OpensThroughASymlink) {
  PtyPair pty;
  const auto link = std::filesystem::temp_directory_path() / ("rig-daq-test-" + std::to_string(::getpid()));
  std::filesystem::remove(link);
  std::filesystem::create_symlink(pty.slave_path(), link);
  boost::asio::io_context io;
  IndicatorSettings s;
  s.serial.port = link.string();
  Indicator ind(io, s);
  int n = 0;
  ind.on_sample([&](const rig::common::ForceSample&) { ++n; });
  ASSERT_TRUE(ind.open().ok());
  pty.write(frame("     2.0"));
  EXPECT_TRUE(run_until(io, [&] { return n == 1; }));
  std::filesystem::remove(link);
}

TEST(IndicatorDriver, OpenErrorsNameThePort) {
  boost::asio::io_context io;
  IndicatorSettings s;
  s.serial.port = "/dev/does-not-exist-rig";
  auto r = Indicator(io, s).open();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, errc::port_not_found);
  EXPECT_NE(r.error().message.find("/dev/does-not-exist-rig"), std::string::npos);

  PtyPair pty;
  s.serial.port = pty.slave_path();
  s.serial.baud = 12345;
  r = Indicator(io, s).open();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, errc::bad_settings);
  EXPECT_NE(r.error().message.find("12345"), std::string::npos);
  s.serial.baud = 9600;
  s.serial.framing = "9N1";
  r = Indicator(io, s).open();
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("2204"), std::string::npos);
  s.serial.framing = "8N1";
  s.mode = IndicatorMode::command;
  s.device_id = 100;
  EXPECT_FALSE(Indicator(io, s).open().ok());

  s = IndicatorSettings{};
  s.serial.port = "usb:dead:beef:NOPE";
  r = Indicator(io, s).open();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, errc::port_not_found);
  s.serial.port = "usb:12:34";
  r = Indicator(io, s).open();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, errc::bad_settings);
}

TEST(IndicatorDriver, CloseAndReopen) {
  PtyPair pty;
  boost::asio::io_context io;
  Indicator ind(io, settings_for(pty));
  int n = 0;
  ind.on_sample([&](const rig::common::ForceSample&) { ++n; });
  ASSERT_TRUE(ind.open().ok());
  ind.close();
  ind.close();  // idempotent
  EXPECT_FALSE(ind.is_open());
  ASSERT_TRUE(ind.open().ok());
  pty.write(frame("     3.0"));
  EXPECT_TRUE(run_until(io, [&] { return n == 1; }));
}

TEST(IndicatorDriver, MayBeDestroyedFromItsOwnCallbacks) {
  // The daemon drops a faulted driver from inside on_fault, or from on_sample.
  PtyPair pty;
  boost::asio::io_context io;
  auto ind = std::make_unique<Indicator>(io, settings_for(pty));
  bool faulted = false;
  ind->on_fault([&](const rig::common::Error&) {
    faulted = true;
    ind.reset();
  });
  ASSERT_TRUE(ind->open().ok());
  pty.close_master();
  ASSERT_TRUE(run_until(io, [&] { return faulted; }));
  EXPECT_FALSE(ind);

  PtyPair pty2;
  auto ind2 = std::make_unique<Indicator>(io, settings_for(pty2));
  int samples = 0;
  ind2->on_sample([&](const rig::common::ForceSample&) {
    ++samples;
    ind2.reset();
  });
  ASSERT_TRUE(ind2->open().ok());
  pty2.write(frame("     1.0") + frame("     2.0"));
  ASSERT_TRUE(run_until(io, [&] { return samples > 0; }));
  run_until(io, [] { return false; }, 20ms);
  EXPECT_EQ(samples, 1);
}
