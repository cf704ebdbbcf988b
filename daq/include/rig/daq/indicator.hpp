#pragma once
// The CI-600A driver: reads frames asynchronously on the caller's io_context and hands out
// ForceSamples; in command mode (menu 2207 "command type 1") it polls with ddRW and can
// zero/tare the indicator. Single-threaded: call everything from the io_context's thread.
// No exceptions on this path: failures come back as rig::common::Status / on_fault.
#include <boost/asio/io_context.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>

#include "rig/common/result.hpp"
#include "rig/common/samples.hpp"
#include "rig/daq/ci600_command.hpp"  // IndicatorMode
#include "rig/daq/ci600_frame.hpp"
#include "rig/daq/errors.hpp"
#include "rig/daq/serial_port.hpp"

namespace rig::daq {


struct IndicatorSettings {
  SerialSettings serial;
  FrameFormat format = FrameFormat::cas22;  // menu 2206
  IndicatorMode mode = IndicatorMode::stream;  // menu 2207: stream, or command type 1
  int device_id = 0;                        // command mode: the ASCII "dd" (0..99)
  std::chrono::milliseconds poll_interval{10};  // command mode: RW request period
  std::chrono::milliseconds reply_timeout{200};  // command mode: wait for a reply this long
  WeightUnit cas10_unit = WeightUnit::kg;   // the 10-byte frame carries no unit
  // Stream mode: after a read, wait this long and read what came meanwhile, so that one
  // wake-up brings several frames (FrameClock stamps them); 0 reads every frame as it
  // arrives. Every frame still arrives; each reaches on_sample up to this much later.
  std::chrono::milliseconds read_hold{0};
  // The hold the driver applies: read_hold in stream mode; command mode reads each reply.
  std::chrono::milliseconds effective_read_hold() const {
    return mode == IndicatorMode::stream ? read_hold : std::chrono::milliseconds(0);
  }
};
// The longest read_hold open() accepts: the trial's force checks then see a frame at most
// 50 ms after it arrived, 0.42 mm of travel at the fastest speed (500 mm/min).
inline constexpr int kMaxReadHoldMs = 50;

class Indicator {
 public:
  Indicator(boost::asio::io_context& io, IndicatorSettings settings);
  ~Indicator();
  Indicator(const Indicator&) = delete;
  Indicator& operator=(const Indicator&) = delete;

  // Opens the port and starts reading (and polling, in command mode). Errors name the port.
  common::Status open();
  void close();  // idempotent; pending zero/tare callbacks get errc::not_open
  bool is_open() const;

  // Each frame, stamped with the host monotonic/wall clock when its last byte arrived: the
  // time of the read that completed it, or with read_hold, FrameClock's estimate of it.
  // force_n as the indicator shows it (after its zero).
  void on_sample(std::function<void(const common::ForceSample&)> cb);
  // The full decoded frame (device id, lamp, unit...), for diagnostics and the emulator tests.
  void on_frame(std::function<void(const IndicatorFrame&, const common::ForceSample&)> cb);
  // Port vanished (EOF/EIO) or read error: the driver is closed before this is called.
  void on_fault(std::function<void(const common::Error&)> cb);

  // Command mode: sends ddMZ / ddMT (after any RW in flight) and waits for the echo.
  // '!' -> errc::device_refused ("indicator could not zero (unstable?)"), '?' ->
  // errc::unknown_command, no reply -> errc::reply_timeout. Stream mode: errc::not_supported
  // (the daemon then zeroes in software). The callback always runs later, never inside.
  void zero(std::function<void(common::Status)> done);
  void tare(std::function<void(common::Status)> done);

  struct Stats {
    std::uint64_t frames = 0, bad_bytes = 0, replies = 0;
    std::uint64_t reads = 0;  // reads that brought bytes (fewer than frames with read_hold)
    std::int64_t last_frame_mono_ns = 0;
    std::uint64_t request_timeouts = 0;  // command mode: RW requests that got no frame
  };
  const Stats& stats() const;
  const IndicatorSettings& settings() const;

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace rig::daq
