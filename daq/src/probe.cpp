#include "rig/daq/probe.hpp"

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>

#include "rig/daq/ci600_framer.hpp"
#include "rig/daq/errors.hpp"
#include "rig/daq/esm303_protocol.hpp"
#include "rig/daq/line_framer.hpp"
#include "rig/daq/serial_port.hpp"

namespace rig::daq {

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// More bytes than this with nothing framed: something sends at another rate (a UART at
// the wrong rate reads garbage), so the rest of the window is not waited for. At the right
// rate a whole frame lies within any 43 bytes (a cut 21-byte start, then the longest
// frame of menu 2206, 22 bytes).
constexpr std::size_t kGarbageBytes = 48;

// Why a window of a few hundred ms: the reply to "ddRW" is the latest A/D reading, so it
// leaves the indicator within one A/D period (menu 2102: 10 readings/s at the slowest,
// 100 ms), then takes its line time (the "?\r\n" reply plus a 22-byte frame, 11 bits a
// character at the most, 8E1/8O1/7O2 of menu 2204: 229 ms at 1200 baud); the ESM303
// answers a query at once. A stream at the A/D rate sends a frame every <= 100 ms. So
// base (200 ms: the A/D period, USB adapters' latency timer, scheduling) plus the line
// time. Longer would make a silent port cost seconds (8 rates); a stream slowed down by
// menu 2202 below ~5 frames/s needs a longer base_window.
milliseconds window_for(int baud, milliseconds base) {
  const int line_ms = static_cast<int>((3 + 22) * 11 * 1000 / std::max(baud, 1));
  return base + milliseconds(line_ms + 1);
}

// Reads what arrives on `fd` into `got` until `stop(got)` or the deadline.
template <class Stop>
common::Status read_until(int fd, Clock::time_point deadline, std::string& got, Stop stop) {
  for (;;) {
    const auto left = std::chrono::duration_cast<milliseconds>(deadline - Clock::now()).count();
    if (left <= 0 || stop(got)) return common::ok_status();
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 20)));
    if (r < 0 && errno != EINTR) return make_error(errc::io_error, "poll failed");
    if (r <= 0) continue;
    if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) return make_error(errc::port_vanished, "the port hung up");
    std::array<char, 512> buf{};
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n > 0) got.append(buf.data(), static_cast<std::size_t>(n));
    else if (n == 0) return make_error(errc::port_vanished, "the port hung up");
  }
}

bool write_all(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EAGAIN) {
      pollfd p{fd, POLLOUT, 0};
      if (::poll(&p, 1, 100) <= 0) return false;
      continue;
    }
    if (n <= 0) return false;
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

// The stand answered 'p': ask its travel too ('x', a query) for the identity line.
std::string stand_identity(int fd, const std::string& status, milliseconds window) {
  std::string identity = "esm303 status=" + status;
  const std::string x = esm303::encode(esm303::kRequestTravel);
  if (!probe_query_is_stand_safe(x) || !write_all(fd, x)) return identity;
  std::string got;
  (void)read_until(fd, Clock::now() + window, got, [](const std::string& g) { return g.find('\n') != std::string::npos; });
  for (const auto& line : LineFramer().push(as_bytes(got)))
    if (esm303::parse_travel(line)) return identity + " travel=" + line;
  return identity;
}

struct RateOutcome {
  ProbeTry tried;
  ProbeReading reading;
  std::optional<StandFound> stand_found;
  std::optional<common::Error> error;  // could not open: no other rate will do better
};

RateOutcome try_rate(const std::string& port, int baud, const std::string& query, const ProbeOptions& o) {
  RateOutcome out;
  out.tried.baud = baud;
  const auto t0 = Clock::now();
  auto opened = open_serial(SerialSettings{port, baud, "8N1"});
  if (!opened) {
    out.error = opened.error();
    return out;
  }
  const int fd = opened->fd;
  ::tcflush(fd, TCIFLUSH);  // nothing from before this rate was set
  std::string got;
  const milliseconds window = window_for(baud, o.base_window);
  if (write_all(fd, query)) {
    (void)read_until(fd, t0 + window, got,
                     [&](const std::string& g) { return classify_probe_bytes(g, o.device_id).done; });
  }
  out.reading = classify_probe_bytes(got, o.device_id);
  if (out.reading.stand && out.reading.stand_status) {
    StandFound s;
    s.baud = baud;
    s.identity = stand_identity(fd, *out.reading.stand_status, window);
    out.stand_found = s;
  }
  ::close(fd);
  out.tried.bytes = got.size();
  out.tried.seen = out.reading.seen;
  out.tried.took = std::chrono::duration_cast<milliseconds>(Clock::now() - t0);
  return out;
}

}  // namespace

std::string_view to_string(ProbeOutcome o) {
  switch (o) {
    case ProbeOutcome::indicator: return "indicator";
    case ProbeOutcome::stand: return "stand";
    case ProbeOutcome::nothing: return "nothing answered";
    case ProbeOutcome::error: return "error";
  }
  return "error";
}

common::Result<std::string> probe_query(int device_id) {
  auto rw = encode_command(device_id, IndicatorCommand::request_weight);  // "ddRW\r\n", menu 2207
  if (!rw) return rw.error();
  return esm303::encode(esm303::kRequestStatus) + "\r\n" + *rw;
}

bool probe_query_is_stand_safe(std::string_view bytes) {
  static constexpr std::string_view kForbidden{"udsoeghzi"};  // ESM303 motion and setting letters
  return std::none_of(bytes.begin(), bytes.end(),
                      [](char c) { return kForbidden.find(c) != std::string_view::npos; });
}

namespace {

// Frames of one format in the bytes, and the replies among them (the same for every
// format: "?\r\n", "!\r\n", "ddXX\r\n" of command type 1).
struct FormatCount {
  FrameFormat format;
  std::size_t frames = 0;
  std::size_t replies = 0;
  std::optional<IndicatorFrame> last;
};

FormatCount count_frames(FrameFormat f, std::string_view bytes) {
  FormatCount c{f, 0, 0, std::nullopt};
  IndicatorFramer framer(f);
  for (auto& e : framer.push(as_bytes(bytes))) {
    if (auto* fr = std::get_if<IndicatorFrame>(&e)) {
      ++c.frames;
      c.last = *fr;
    } else {
      ++c.replies;
    }
  }
  return c;
}

// The format with the most frames; on a tie the longer frame (a shorter grammar may
// match inside a longer frame, never the reverse).
FormatCount best_format(std::string_view bytes) {
  FormatCount best{FrameFormat::cas22, 0, 0, std::nullopt};
  for (FrameFormat f : {FrameFormat::cas22, FrameFormat::and18, FrameFormat::cas10}) {
    FormatCount c = count_frames(f, bytes);
    if (c.frames > best.frames || (best.frames == 0 && c.replies > best.replies)) best = std::move(c);
  }
  return best;
}

}  // namespace

ProbeReading classify_probe_bytes(std::string_view bytes, int device_id) {
  ProbeReading r;
  const FormatCount c = best_format(bytes);
  if (c.frames > 0 || c.replies > 0) {
    IndicatorFound ind;
    ind.format = c.format;
    // Stream mode ignores what it is sent; command mode answers the "p" line with "?".
    ind.mode = c.replies > 0 ? IndicatorMode::command : IndicatorMode::stream;
    ind.device_id = device_id;
    ind.sample = c.last;
    r.indicator = true;
    r.seen = c.frames > 0 ? (c.replies > 0 ? "reply and frame" : "frames") : "reply, no frame";
    r.done = ind.mode == IndicatorMode::command ? c.frames >= 1 : c.frames >= 2;
    r.found_indicator = std::move(ind);
    return r;
  }
  for (const auto& line : LineFramer().push(as_bytes(bytes))) {
    if (esm303::parse_status(line)) {
      r.stand = r.done = true;
      r.stand_status = line;
      r.seen = "stand status";
      return r;
    }
  }
  r.seen = bytes.empty() ? "silence" : "garbage";
  r.done = bytes.size() >= kGarbageBytes;
  return r;
}

ProbeResult probe_port(const std::string& port, const ProbeOptions& options) {
  ProbeResult res;
  res.port = port;
  const auto t0 = Clock::now();
  const auto finish = [&]() -> ProbeResult {
    res.took = std::chrono::duration_cast<milliseconds>(Clock::now() - t0);
    return std::move(res);
  };
  auto query = probe_query(options.device_id);
  if (!query || !probe_query_is_stand_safe(*query)) {
    res.outcome = ProbeOutcome::error;
    res.error = query ? make_error(errc::bad_argument, "probe query not safe for a stand") : query.error();
    return finish();
  }
  for (int baud : options.bauds) {
    RateOutcome r = try_rate(port, baud, *query, options);
    if (r.error) {
      res.outcome = ProbeOutcome::error;
      res.error = r.error;
      return finish();
    }
    res.tried.push_back(r.tried);
    if (r.stand_found) {
      res.outcome = ProbeOutcome::stand;
      res.stand = r.stand_found;
      return finish();
    }
    if (r.reading.found_indicator) {
      res.outcome = ProbeOutcome::indicator;
      res.indicator = r.reading.found_indicator;
      res.indicator->baud = baud;
      return finish();
    }
  }
  res.outcome = ProbeOutcome::nothing;
  return finish();
}

}  // namespace rig::daq
