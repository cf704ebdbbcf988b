// Mark-10 ESM303/ESM301 driver (ESM303 PC-control command set): a command queue written
// one command at a time through PortLink, travel polling with at most one query
// outstanding, replies split by LineFramer, and a stop written straight to the descriptor,
// ahead of anything queued or being written.
#include <poll.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cerrno>
#include <cstring>
#include <deque>
#include <optional>

#include "port_link.hpp"
#include "rig/daq/esm303_protocol.hpp"
#include "rig/daq/line_framer.hpp"
#include "rig/common/time.hpp"
#include "rig/daq/stand.hpp"

namespace rig::daq {
namespace {

namespace asio = boost::asio;

struct Command {
  std::string bytes;
  bool query = false;  // expects one reply line
  // For queries other than the travel poll: gets the reply line (or the error).
  std::function<void(common::Result<std::string>)> on_reply;
};

// Does `line` answer query `q`? (A limit reply is formatted like the travel reply; a bare
// number such as "-007.52" is accepted too.)
bool answers(char q, const std::string& line) {
  switch (q) {
    case esm303::kRequestTravel: return esm303::parse_travel(line).has_value();
    case esm303::kRequestStatus: return esm303::parse_status(line).has_value();
    case esm303::kRequestSpeed: return esm303::parse_speed(line).has_value();
    case esm303::kReadLowerLimit:
    case esm303::kReadUpperLimit: return esm303::parse_travel(line) || esm303::parse_travel(line + " mm");
    case esm303::kRequestTravelForce: return esm303::parse_travel_force(line).has_value();
  }
  return false;
}

struct Esm303Impl : std::enable_shared_from_this<Esm303Impl> {
  asio::io_context& io;
  StandSettings settings;
  detail::PortLink link;
  LineFramer lines;
  StandStats stats;
  std::int64_t last_reply_ns = 0;
  std::function<void(const common::PositionSample&)> position_cb;
  std::function<void(const common::Error&)> fault_cb;

  std::deque<Command> queue;
  std::string wbuf;
  bool writing = false;
  std::optional<char> awaiting;  // the query whose reply line we wait for
  std::function<void(common::Result<std::string>)> awaiting_cb;
  std::uint64_t query_seq = 0;
  asio::steady_timer reply_timer;
  asio::steady_timer poll_timer;
  bool polling = false;

  Esm303Impl(asio::io_context& io_, StandSettings s)
      : io(io_),
        settings(std::move(s)),
        link(io_, "stand", settings.serial,
             {[this](Bytes b, const detail::PortLink::ReadInfo& r) {
                on_bytes(b, r.mono_ns, r.wall_ns);
                return detail::PortLink::Next::on_data;  // replies are awaited: read them as they come
              },
              [this](const common::Error& e) { fault(e, true); }}),
        reply_timer(io_),
        poll_timer(io_) {}

  std::string name() const { return link.name(); }

  common::Status open() {
    if (link.is_open()) return common::ok_status();
    if (auto st = link.open(shared_from_this()); !st) return st;
    lines.reset();
    spdlog::info("stand: opened {} ({} baud {}, ESM303 protocol)", name(), settings.serial.baud,
                 settings.serial.framing);
    // Replies in millimetres ('i'), so that 'x' answers "12.34 mm".
    enqueue({esm303::encode(esm303::kMillimetres), false, nullptr});
    if (polling) arm_poll(std::chrono::milliseconds(0));
    return common::ok_status();
  }

  void close() {
    if (!link.is_open()) return;
    link.close();
    writing = false;
    awaiting.reset();
    std::vector<std::function<void(common::Result<std::string>)>> dropped;
    if (awaiting_cb) dropped.push_back(std::move(awaiting_cb));
    awaiting_cb = nullptr;
    for (auto& c : queue)
      if (c.on_reply) dropped.push_back(std::move(c.on_reply));
    queue.clear();
    for (auto& cb : dropped)
      asio::post(io, [cb = std::move(cb), n = name()] {
        cb(make_error(errc::not_open, "stand port " + n + " closed before the query was answered"));
      });
    reply_timer.cancel();
    poll_timer.cancel();
    spdlog::info("stand: closed {}", name());
  }

  void fault(const common::Error& e, bool close_port) {
    spdlog::warn("stand: {}", e.message);
    if (close_port) {
      close();
      stop_on_fresh_port();
    }
    // A copy: the callback may destroy the Stand (and so reset fault_cb) while it runs.
    if (auto cb = fault_cb) cb(e);
  }

  // A port error (a USB adapter that re-enumerated, a cable glitch) may leave the stand
  // moving with nobody able to stop it until the daemon's next reconnect, up to a second
  // later. So reopen at once and write the stop to the fresh descriptor (left open: the
  // fault callback's own stop uses it too). A device that is not back yet is tried again
  // every kRetryMs for kRetries attempts; a late success writes the stop and closes again,
  // leaving the reconnect to the daemon. At most one such episode per kEpisodeNs, so that
  // a port failing on every open cannot spin the loop.
  static constexpr std::int64_t kEpisodeNs = 500'000'000;
  static constexpr int kRetries = 20;
  static constexpr std::chrono::milliseconds kRetryMs{10};
  std::int64_t last_episode_ns = 0;
  std::optional<asio::steady_timer> emergency_timer;

  void stop_on_fresh_port() {
    const std::int64_t now = common::monotonic_ns_now();
    if (last_episode_ns != 0 && now - last_episode_ns < kEpisodeNs) return;
    last_episode_ns = now;
    if (auto st = open(); !st) {
      spdlog::warn("stand: reopen after the port error failed ({}): retrying for {} ms to send the stop",
                   st.error().message, kRetries * kRetryMs.count());
      retry_emergency_stop(1);
      return;
    }
    if (auto st = stop_now(); !st) spdlog::error("stand: stop after reopening failed: {}", st.error().message);
    else spdlog::warn("stand: port reopened after the error and told to stop");
  }

  void retry_emergency_stop(int attempt) {
    if (!emergency_timer) emergency_timer.emplace(io);
    emergency_timer->expires_after(kRetryMs);
    emergency_timer->async_wait([self = shared_from_this(), attempt](const boost::system::error_code& ec) {
      if (ec) return;
      if (self->link.is_open()) {  // reconnected meanwhile: the stop goes to that port
        (void)self->stop_now();
        return;
      }
      if (!self->open()) {
        if (attempt < kRetries) self->retry_emergency_stop(attempt + 1);
        else spdlog::error("stand: port not back after the error: stop not sent");
        return;
      }
      const auto st = self->stop_now();
      self->close();  // the daemon reconnects as usual
      if (st) spdlog::warn("stand: port back after {} ms, told to stop", attempt * kRetryMs.count());
      else spdlog::error("stand: stop after reopening failed: {}", st.error().message);
    });
  }

  // ---- reading: every line completed by one read gets that read's time stamps.
  void on_bytes(Bytes bytes, std::int64_t mono, std::int64_t wall) {
    const std::uint64_t g = link.generation();
    std::vector<std::string> got;
    lines.push(bytes, got);
    for (const auto& line : got) {
      on_line(line, mono, wall);
      if (g != link.generation()) return;
    }
  }

  void on_line(const std::string& line, std::int64_t mono, std::int64_t wall) {
    if (line.empty()) return;
    ++stats.replies;
    last_reply_ns = mono;
    if (awaiting && !answers(*awaiting, line)) {
      ++stats.bad_lines;
      spdlog::debug("stand: '{}' does not answer '{}'", line, *awaiting);
      return;
    }
    if (awaiting && *awaiting != esm303::kRequestTravel) {
      auto cb = std::move(awaiting_cb);
      finish_query();
      if (cb) asio::post(io, [cb = std::move(cb), line] { cb(line); });
      return;
    }
    // The travel reply (or an unsolicited travel line): a position sample.
    if (const auto travel = esm303::parse_travel(line)) {
      if (awaiting) finish_query();
      if (auto cb = position_cb) cb(common::PositionSample{mono, wall, *travel});
      return;
    }
    spdlog::debug("stand: unsolicited line '{}'", line);
  }

  // ---- writing
  void enqueue(Command c) {
    if (!link.is_open()) {
      spdlog::debug("stand: '{}' dropped: port not open", c.bytes);
      if (c.on_reply)
        asio::post(io, [cb = std::move(c.on_reply), n = name()] {
          cb(make_error(errc::not_open, "stand port " + n + " is not open"));
        });
      return;
    }
    queue.push_back(std::move(c));
    pump();
  }

  void pump() {
    if (!link.is_open() || writing || awaiting || queue.empty()) return;
    Command c = std::move(queue.front());
    queue.pop_front();
    wbuf = std::move(c.bytes);
    writing = true;
    ++stats.commands_sent;
    if (c.query) {
      awaiting = wbuf[0];
      awaiting_cb = std::move(c.on_reply);
      const std::uint64_t seq = ++query_seq;
      reply_timer.expires_after(settings.reply_timeout);
      reply_timer.async_wait([self = shared_from_this(), g = link.generation(), seq](const boost::system::error_code& ec) {
        if (ec || g != self->link.generation() || seq != self->query_seq || !self->awaiting) return;
        self->on_timeout();
      });
    }
    link.write(wbuf, shared_from_this(), [this](bool ok) {
      writing = false;
      if (ok) pump();
    });
  }

  void finish_query() {
    awaiting.reset();
    awaiting_cb = nullptr;
    ++query_seq;
    reply_timer.cancel();
    pump();
  }

  void on_timeout() {
    const char q = *awaiting;
    auto cb = std::move(awaiting_cb);
    ++stats.timeouts;
    finish_query();
    const auto err = make_error(errc::reply_timeout, "stand on " + name() + " did not answer '" + std::string(1, q) +
                                                         "' within " + std::to_string(settings.reply_timeout.count()) + " ms");
    if (cb) asio::post(io, [cb = std::move(cb), err] { cb(err); });
    fault(err, false);
  }

  // ---- polling
  void arm_poll(std::chrono::milliseconds after) {
    poll_timer.expires_after(after);
    poll_timer.async_wait([self = shared_from_this(), g = link.generation()](const boost::system::error_code& ec) {
      if (ec || g != self->link.generation() || !self->link.is_open() || !self->polling) return;
      const bool outstanding = self->awaiting == esm303::kRequestTravel ||
                               std::any_of(self->queue.begin(), self->queue.end(), [](const Command& c) { return c.query; });
      if (!outstanding) self->enqueue({esm303::encode(esm303::kRequestTravel), true, nullptr});
      self->arm_poll(self->settings.poll_interval);
    });
  }

  void set_poll_interval(std::chrono::milliseconds interval) {
    if (interval.count() <= 0 || interval == settings.poll_interval) return;
    const bool sooner = interval < settings.poll_interval;
    settings.poll_interval = interval;
    if (sooner && polling && link.is_open()) arm_poll(interval);  // replaces the later query
  }

  // ---- safety
  common::Status stop_now() {
    if (!link.is_open()) return make_error(errc::not_open, "stand port " + name() + " is not open: stop not sent");
    // No queued move may restart the stand after the stop.
    queue.erase(std::remove_if(queue.begin(), queue.end(),
                               [](const Command& c) {
                                 return c.bytes.size() == 1 && (c.bytes[0] == esm303::kUp || c.bytes[0] == esm303::kDown);
                               }),
                queue.end());
    const int fd = link.native_handle();
    const char stop = esm303::kStop;
    for (int attempt = 0; attempt < 2; ++attempt) {
      const ssize_t n = ::write(fd, &stop, 1);
      if (n == 1) {
        ++stats.stops_sent;
        return common::ok_status();
      }
      const int e = errno;
      if (n < 0 && e == EINTR) continue;
      if (n < 0 && (e == EAGAIN || e == EWOULDBLOCK) && attempt == 0) {
        pollfd p{fd, POLLOUT, 0};
        ::poll(&p, 1, 20);  // output buffer full: wait a little, once
        continue;
      }
      const bool gone = e == EIO || e == ENXIO || e == ENODEV || e == EBADF || e == EPIPE;
      return make_error(gone ? errc::port_vanished : errc::io_error,
                        "stop could not be written to stand port " + name() + ": " + std::strerror(e));
    }
    return make_error(errc::io_error, "stop could not be written to stand port " + name() + ": output buffer full");
  }
};

class Esm303Stand final : public Stand {
 public:
  Esm303Stand(asio::io_context& io, StandSettings s) : impl_(std::make_shared<Esm303Impl>(io, std::move(s))) {}
  ~Esm303Stand() override {
    if (impl_->emergency_timer) impl_->emergency_timer->cancel();
    impl_->fault_cb = nullptr;
    impl_->position_cb = nullptr;
    impl_->close();
  }
  common::Status open() override { return impl_->open(); }
  void close() override { impl_->close(); }
  bool is_open() const override { return impl_->link.is_open(); }
  void set_speed(double mm_min) override {
    auto c = esm303::encode_set_speed(mm_min);
    if (!c) return impl_->fault(c.error(), false);
    impl_->enqueue({*c, false, nullptr});
  }
  void move_down() override { impl_->enqueue({esm303::encode(esm303::kDown), false, nullptr}); }
  void move_up() override { impl_->enqueue({esm303::encode(esm303::kUp), false, nullptr}); }
  common::Status stop_now() override { return impl_->stop_now(); }
  void zero_travel() override { impl_->enqueue({esm303::encode(esm303::kZeroTravel), false, nullptr}); }
  void set_limits(double lower_mm, double upper_mm) override {
    auto lo = esm303::encode_lower_limit(lower_mm);
    if (!lo) return impl_->fault(lo.error(), false);
    auto hi = esm303::encode_upper_limit(upper_mm);
    if (!hi) return impl_->fault(hi.error(), false);
    impl_->enqueue({*lo, false, nullptr});
    impl_->enqueue({*hi, false, nullptr});
  }
  void request_status(std::function<void(common::Result<StandState>)> done) override {
    impl_->enqueue({esm303::encode(esm303::kRequestStatus), true, [done = std::move(done)](common::Result<std::string> r) {
                      if (!r) return done(r.error());
                      const auto st = *esm303::parse_status(*r);  // checked by answers()
                      StandState s;
                      s.motion = st.direction == esm303::Direction::up     ? StandState::Motion::up
                                 : st.direction == esm303::Direction::down ? StandState::Motion::down
                                                                           : StandState::Motion::stopped;
                      s.mode = st.mode == esm303::StandMode::c ? 'C' : st.mode == esm303::StandMode::l ? 'L' : 'M';
                      done(s);
                    }});
  }
  void read_limits(std::function<void(common::Result<StandLimits>)> done) override {
    struct Partial {
      StandLimits limits;
      std::optional<common::Error> error;
    };
    auto limits = std::make_shared<Partial>();
    auto value = [](const std::string& line) {
      if (auto t = esm303::parse_travel(line)) return *t;
      if (auto t = esm303::parse_travel(line + " mm")) return *t;
      return 0.0;
    };
    impl_->enqueue({esm303::encode(esm303::kReadLowerLimit), true,
                    [limits, value](common::Result<std::string> r) {
                      if (r) limits->limits.lower_mm = value(*r);
                      else limits->error = r.error();
                    }});
    impl_->enqueue({esm303::encode(esm303::kReadUpperLimit), true,
                    [limits, value, done = std::move(done)](common::Result<std::string> r) {
                      if (limits->error) return done(*limits->error);
                      if (!r) return done(r.error());
                      limits->limits.upper_mm = value(*r);
                      done(limits->limits);
                    }});
  }
  void start_polling() override {
    if (impl_->polling) return;
    impl_->polling = true;
    if (impl_->link.is_open()) impl_->arm_poll(std::chrono::milliseconds(0));
  }
  void stop_polling() override {
    impl_->polling = false;
    impl_->poll_timer.cancel();
  }
  void set_poll_interval(std::chrono::milliseconds interval) override { impl_->set_poll_interval(interval); }
  void on_position(std::function<void(const common::PositionSample&)> cb) override { impl_->position_cb = std::move(cb); }
  void on_fault(std::function<void(const common::Error&)> cb) override { impl_->fault_cb = std::move(cb); }
  std::int64_t last_reply_mono_ns() const override { return impl_->last_reply_ns; }
  const StandStats& stats() const override { return impl_->stats; }

 private:
  std::shared_ptr<Esm303Impl> impl_;
};

}  // namespace

std::unique_ptr<Stand> make_esm303_stand(asio::io_context& io, StandSettings settings) {
  return std::make_unique<Esm303Stand>(io, std::move(settings));
}

}  // namespace rig::daq
