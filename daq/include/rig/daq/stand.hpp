#pragma once
// The motorized stand, behind an interface: another stand is one more protocol file with
// its own make_*_stand(). Single-threaded: call everything from the io_context's thread.
// Coordinates: travel as the stand reports it, up positive, down negative.
#include <boost/asio/io_context.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>

#include "rig/common/result.hpp"
#include "rig/common/samples.hpp"
#include "rig/daq/errors.hpp"
#include "rig/daq/serial_port.hpp"

namespace rig::daq {

struct StandSettings {
  SerialSettings serial;                          // the ESM303 talks 8N1 (PC-control command set)
  std::chrono::milliseconds poll_interval{20};    // travel query period while polling
  std::chrono::milliseconds reply_timeout{200};   // a query unanswered this long is a fault
};

struct StandStats {
  std::uint64_t commands_sent = 0;   // through the queue
  std::uint64_t replies = 0;         // lines received
  std::uint64_t bad_lines = 0;       // lines that did not parse as the awaited reply
  std::uint64_t timeouts = 0;        // queries without a reply within reply_timeout
  std::uint64_t stops_sent = 0;      // stop_now() writes
};

// What a stand reports about itself (ESM303 'p': direction letter U/D/S + mode letter).
struct StandState {
  enum class Motion { up, down, stopped };
  Motion motion = Motion::stopped;
  char mode = 'C';  // the stand's own mode letter (ESM303: C, L or M), passed through
};

struct StandLimits {
  double lower_mm = 0.0;  // travel coordinates: up positive, down negative
  double upper_mm = 0.0;
};

class Stand {
 public:
  virtual ~Stand() = default;
  virtual common::Status open() = 0;
  virtual void close() = 0;
  virtual bool is_open() const = 0;

  // Queued, sent in call order, one at a time; a query (travel) holds the queue until it is
  // answered or times out. An out-of-range speed/limit is not sent: on_fault(bad_argument).
  virtual void set_speed(double mm_min) = 0;
  virtual void move_down() = 0;
  virtual void move_up() = 0;
  // SAFETY PATH: writes the stop command at once with a direct non-blocking write(2) on the
  // fd, bypassing the queue, and drops queued (not yet written) move commands so that none
  // can restart the stand after the stop. Returns an error (never throws) if the port is
  // closed or gone, or the byte could not be written within ~20 ms.
  virtual common::Status stop_now() = 0;
  virtual void zero_travel() = 0;
  virtual void set_limits(double lower_mm, double upper_mm) = 0;

  // Queued queries; the callback runs from the io_context with the parsed reply, or
  // errc::reply_timeout / errc::not_open (a timeout also raises on_fault, as for travel).
  virtual void request_status(std::function<void(common::Result<StandState>)> done) = 0;
  virtual void read_limits(std::function<void(common::Result<StandLimits>)> done) = 0;

  virtual void start_polling() = 0;  // travel query every poll_interval, at most one outstanding
  virtual void stop_polling() = 0;
  // A new travel query period (StandSettings::poll_interval at open); a shorter one takes
  // effect at once, not after the query already scheduled.
  virtual void set_poll_interval(std::chrono::milliseconds interval) = 0;
  // Stamped when the reply line completes (the read that brought its LF returned).
  virtual void on_position(std::function<void(const common::PositionSample&)> cb) = 0;
  // Port vanished (errc::port_vanished) or a read/write error (errc::io_error): the driver
  // closes the port, then reopens it at once and writes a stop if it can before calling
  // this, so the port may be open again here (a device not back yet is retried for 200 ms,
  // then closed again after its stop; see daq/README.md). Or a query without
  // reply within reply_timeout (errc::reply_timeout: the port stays open so stop_now()
  // still works; raised once per unanswered query).
  virtual void on_fault(std::function<void(const common::Error&)> cb) = 0;
  virtual std::int64_t last_reply_mono_ns() const = 0;  // 0 before the first reply
  virtual const StandStats& stats() const = 0;
};

// Mark-10 ESM303 / ESM301 PC-control protocol (esm303_protocol.hpp).
std::unique_ptr<Stand> make_esm303_stand(boost::asio::io_context& io, StandSettings settings);

}  // namespace rig::daq
