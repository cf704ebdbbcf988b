#pragma once
// Which instrument answers on a serial port, and at which settings (`rig probe`).
//
// At each rate the port is opened 8N1 and sent one query, "p\r\n" then "ddRW\r\n":
//   - 'p' is the ESM303's status request (PC-control command set; esm303_protocol.hpp):
//     a stand answers "<dir><mode>\r\n". It is a query: nothing moves, nothing is set.
//   - "ddRW\r\n" is the CI-600A's read command (command type 1, menu 2207): an indicator
//     in command mode answers one data frame (menu 2206 format). The "p\r\n" line before
//     it gets "?\r\n" (unknown command) from such an indicator: a reply, which is how
//     command mode is told from stream mode; it also ends any garbage left in its buffer.
//   - an indicator in stream mode ignores both and keeps sending frames.
// The bytes sent hold no ESM303 motion or setting letter (u d s o e g h z i): see
// probe_query_is_stand_safe. Nothing here throws: every outcome is a value.
#include <chrono>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rig/common/result.hpp"
#include "rig/daq/ci600_command.hpp"
#include "rig/daq/ci600_frame.hpp"

namespace rig::daq {

// The rates tried, most likely first: 9600 (rigd's default, and the emulator's), then
// upwards, then downwards. CI-600A menu 2203 offers 1200..115200; the stand is
// configured in the same set (rigd's config check).
inline const std::vector<int>& default_probe_bauds() {
  static const std::vector<int> kBauds{9600, 19200, 38400, 57600, 115200, 4800, 2400, 1200};
  return kBauds;
}

struct ProbeOptions {
  std::vector<int> bauds = default_probe_bauds();
  int device_id = 0;  // the dd of "ddRW" (menu 2207 device ID); another ID answers no frame
  // The wait per rate beyond the line time of a reply (see probe.cpp window_for).
  std::chrono::milliseconds base_window{200};
};

enum class ProbeOutcome { indicator, stand, nothing, error };
std::string_view to_string(ProbeOutcome o);  // "indicator", "stand", "nothing answered", "error"

// One rate tried: what came back.
struct ProbeTry {
  int baud = 0;
  std::size_t bytes = 0;           // bytes received in the window
  std::string seen;                // "frames", "reply", "stand status", "garbage", "silence"
  std::chrono::milliseconds took{0};
};

struct IndicatorFound {
  int baud = 0;
  std::string framing = "8N1";
  FrameFormat format = FrameFormat::cas22;
  IndicatorMode mode = IndicatorMode::stream;
  int device_id = 0;                      // command mode: the ID that answered
  std::optional<IndicatorFrame> sample;   // none: command mode, but no frame for our ID
};

struct StandFound {
  int baud = 0;
  std::string framing = "8N1";
  std::string protocol = "esm303";
  // The ESM303 command set has no identity query: the identity is the protocol that
  // answered and its status and travel replies, e.g. "esm303 status=SC travel=0.00 mm".
  std::string identity;
};

struct ProbeResult {
  std::string port;
  ProbeOutcome outcome = ProbeOutcome::nothing;
  std::optional<IndicatorFound> indicator;
  std::optional<StandFound> stand;
  std::optional<common::Error> error;  // outcome == error: cannot open (busy, permission, ...)
  std::vector<ProbeTry> tried;
  std::chrono::milliseconds took{0};
};

// Probes one port (a path or usb:VVVV:PPPP[:SERIAL]). Stops at the first rate that answers.
ProbeResult probe_port(const std::string& port, const ProbeOptions& options = {});

// ---- pure parts (tested without a port) ----

// The bytes sent at each rate: "p\r\n" + "ddRW\r\n". bad_argument for an ID outside 0..99.
common::Result<std::string> probe_query(int device_id);
// True when `bytes` hold none of the ESM303 letters that move the stand or change its
// settings (u d s o e g h z i): the probe refuses to send anything else.
bool probe_query_is_stand_safe(std::string_view bytes);

// What the bytes received after the query show.
struct ProbeReading {
  bool indicator = false;
  bool stand = false;
  bool done = false;  // enough seen: no need to wait for the rest of the window
  std::optional<IndicatorFound> found_indicator;
  std::optional<std::string> stand_status;  // the status line, e.g. "SC"
  std::string seen;                         // as ProbeTry::seen
};
ProbeReading classify_probe_bytes(std::string_view bytes, int device_id);

}  // namespace rig::daq
