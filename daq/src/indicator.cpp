// CI-600A driver: bytes from the port -> IndicatorFramer -> ForceSamples (DESIGN.md
// "CAS CI-600A"); command type 1 polling and zero/tare in command mode.
#include "rig/daq/indicator.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <array>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
#include <deque>
#include <optional>

#include "io_errors.hpp"
#include "rig/common/time.hpp"
#include "rig/daq/ci600_framer.hpp"

namespace rig::daq {

namespace asio = boost::asio;

struct Indicator::Impl : std::enable_shared_from_this<Indicator::Impl> {
  struct Op {
    IndicatorCommand cmd;
    std::function<void(common::Status)> done;  // empty for the RW poll
  };

  asio::io_context& io;
  IndicatorSettings settings;
  std::optional<asio::posix::stream_descriptor> sd;
  std::string port_path;
  IndicatorFramer framer;
  std::array<std::uint8_t, 1024> rbuf{};
  std::uint64_t gen = 0;  // bumped by open/close: handlers of an older port do nothing
  Stats stats;
  std::function<void(const common::ForceSample&)> sample_cb;
  std::function<void(const IndicatorFrame&, const common::ForceSample&)> frame_cb;
  std::function<void(const common::Error&)> fault_cb;

  // Command mode.
  asio::steady_timer poll_timer;
  asio::steady_timer reply_timer;
  std::deque<Op> pending;
  std::optional<Op> inflight;
  std::uint64_t op_seq = 0;
  std::string wbuf;
  bool writing = false;  // wbuf is owned by an async_write until its handler runs

  Impl(asio::io_context& io_, IndicatorSettings s)
      : io(io_), settings(std::move(s)), framer(settings.format, settings.cas10_unit, true, !settings.serial.framing.empty() && settings.serial.framing[0] == '7'),
        poll_timer(io_), reply_timer(io_) {}

  std::string name() const { return port_path.empty() ? settings.serial.port : port_path; }

  common::Status open() {
    if (sd) return common::ok_status();
    if (settings.mode == IndicatorMode::command && (settings.device_id < 0 || settings.device_id > 99))
      return make_error(errc::bad_settings, "indicator device_id " + std::to_string(settings.device_id) +
                                                " must be 0..99 in command mode (ASCII dd)");
    auto p = open_serial(settings.serial);
    if (!p) return p.error();
    port_path = p->path;
    boost::system::error_code ec;
    sd.emplace(io);
    sd->assign(p->fd, ec);
    if (ec) {
      ::close(p->fd);
      sd.reset();
      return make_error(errc::open_failed, "indicator port " + port_path + ": " + ec.message());
    }
    ++gen;
    framer.reset();
    spdlog::info("indicator: opened {} ({} baud {}, {} frames, {} mode)", port_path, settings.serial.baud,
                 settings.serial.framing, to_string(settings.format),
                 settings.mode == IndicatorMode::command ? "command" : "stream");
    start_read();
    if (settings.mode == IndicatorMode::command) arm_poll(std::chrono::milliseconds(0));
    return common::ok_status();
  }

  void close() {
    if (!sd) return;
    ++gen;
    boost::system::error_code ec;
    sd->cancel(ec);
    sd->close(ec);
    sd.reset();
    writing = false;
    poll_timer.cancel();
    reply_timer.cancel();
    std::deque<Op> dropped;
    dropped.swap(pending);
    if (inflight) dropped.push_front(std::move(*inflight));
    inflight.reset();
    for (auto& op : dropped) {
      if (!op.done) continue;
      asio::post(io, [done = std::move(op.done), n = name()] {
        done(make_error(errc::not_open, "indicator port " + n + " closed before the command was answered"));
      });
    }
    spdlog::info("indicator: closed {}", name());
  }

  void fault(common::Error e) {
    spdlog::warn("indicator: {}", e.message);
    close();
    // A copy: the callback may destroy the Indicator (and so reset fault_cb) while it runs.
    if (auto cb = fault_cb) cb(e);
  }

  void start_read() {
    sd->async_read_some(asio::buffer(rbuf), [self = shared_from_this(), g = gen](const boost::system::error_code& ec,
                                                                                std::size_t n) {
      self->on_read(g, ec, n);
    });
  }

  void on_read(std::uint64_t g, const boost::system::error_code& ec, std::size_t n) {
    if (g != gen || !sd) return;
    if (ec) {
      if (ec == asio::error::operation_aborted) return;
      fault(detail::io_fault("indicator", name(), "read", ec));
      return;
    }
    // The frame's last byte arrived in this read: stamp every frame it completes now.
    const std::int64_t mono = common::monotonic_ns_now();
    const std::int64_t wall = common::unix_ns_now();
    std::vector<IndicatorFramer::Event> events;
    framer.push(Bytes(rbuf.data(), n), events);
    stats.bad_bytes = framer.discarded_bytes();
    for (auto& ev : events) {
      if (auto* fr = std::get_if<IndicatorFrame>(&ev)) {
        on_frame_event(*fr, mono, wall);
      } else {
        on_reply(std::get<CommandReply>(ev));
      }
      if (g != gen) return;  // a callback closed (or reopened) the port
    }
    start_read();
  }

  void on_frame_event(const IndicatorFrame& fr, std::int64_t mono, std::int64_t wall) {
    ++stats.frames;
    stats.last_frame_mono_ns = mono;
    common::ForceSample s;
    s.mono_ns = mono;
    s.wall_ns = wall;
    s.force_n = fr.force_n;
    s.stable = fr.stable();
    s.overload = fr.overload();
    s.net = fr.net;
    if (inflight && inflight->cmd == IndicatorCommand::request_weight) complete(common::ok_status());
    const std::uint64_t g = gen;
    // Copies: a callback may close or destroy the Indicator while it runs.
    if (auto cb = frame_cb) cb(fr, s);
    if (g != gen) return;
    if (auto cb = sample_cb) cb(s);
  }

  void on_reply(const CommandReply& r) {
    ++stats.replies;
    if (!inflight) {
      spdlog::debug("indicator: unsolicited reply on {}", name());
      return;
    }
    const auto code = command_code(inflight->cmd);
    const std::string what = inflight->cmd == IndicatorCommand::zero ? "zero"
                             : inflight->cmd == IndicatorCommand::tare ? "tare" : "send a frame";
    switch (r.kind) {
      case ReplyKind::echo:
        if (r.command != code) {
          spdlog::debug("indicator: echo {} while waiting for {}", r.command, code);
          return;
        }
        // RW: the echo (if the firmware sends one) precedes the frame; wait for the frame.
        if (inflight->cmd != IndicatorCommand::request_weight) complete(common::ok_status());
        return;
      case ReplyKind::cannot_execute:
        complete(make_error(errc::device_refused, "indicator could not " + what + " (unstable?)"));
        return;
      case ReplyKind::unknown_command:
        complete(make_error(errc::unknown_command, "indicator on " + name() + " did not understand " +
                                                       std::string(code) + " (is menu 2207 set to command type 1?)"));
        return;
    }
  }

  // ---- command mode
  void arm_poll(std::chrono::milliseconds after) {
    poll_timer.expires_after(after);
    poll_timer.async_wait([self = shared_from_this(), g = gen](const boost::system::error_code& ec) {
      if (ec || g != self->gen || !self->sd) return;
      if (!self->inflight) {
        if (!self->pending.empty()) self->send_next();
        else self->send(Op{IndicatorCommand::request_weight, nullptr});
      }
      self->arm_poll(self->settings.poll_interval);
    });
  }

  void send_next() {
    if (inflight || writing || pending.empty() || !sd) return;
    Op op = std::move(pending.front());
    pending.pop_front();
    send(std::move(op));
  }

  void send(Op op) {
    auto bytes = encode_command(settings.device_id, op.cmd);
    if (!bytes) {  // device id checked at open(); kept for completeness
      if (op.done) asio::post(io, [d = std::move(op.done), e = bytes.error()] { d(e); });
      return;
    }
    if (writing) {  // the previous command is still leaving (only after a timeout): wait for it
      if (op.done) pending.push_front(std::move(op));
      return;
    }
    wbuf = std::move(*bytes);
    inflight = std::move(op);
    const std::uint64_t seq = ++op_seq;
    writing = true;
    asio::async_write(*sd, asio::buffer(wbuf), [self = shared_from_this(), g = gen](const boost::system::error_code& ec, std::size_t) {
      if (g != self->gen) return;
      self->writing = false;
      if (ec) {
        if (ec != asio::error::operation_aborted) self->fault(detail::io_fault("indicator", self->name(), "write", ec));
        return;
      }
      self->send_next();
    });
    reply_timer.expires_after(settings.reply_timeout);
    reply_timer.async_wait([self = shared_from_this(), g = gen, seq](const boost::system::error_code& ec) {
      if (ec || g != self->gen || seq != self->op_seq || !self->inflight) return;
      self->on_reply_timeout();
    });
  }

  void on_reply_timeout() {
    const auto code = std::string(command_code(inflight->cmd));
    if (inflight->cmd == IndicatorCommand::request_weight) {
      ++stats.request_timeouts;
      spdlog::debug("indicator: no frame for RW within {} ms on {}", settings.reply_timeout.count(), name());
      complete(common::ok_status());
      return;
    }
    complete(make_error(errc::reply_timeout, "indicator on " + name() + " did not answer " + code + " within " +
                                                 std::to_string(settings.reply_timeout.count()) + " ms"));
  }

  // Finishes the command in flight; its callback runs from the io_context (never inside).
  void complete(common::Status st) {
    if (!inflight) return;
    Op op = std::move(*inflight);
    inflight.reset();
    ++op_seq;  // invalidates the reply timer
    reply_timer.cancel();
    if (op.done) asio::post(io, [d = std::move(op.done), st = std::move(st)]() mutable { d(std::move(st)); });
    send_next();
  }

  void command(IndicatorCommand cmd, std::function<void(common::Status)> done) {
    if (!done) done = [](common::Status) {};
    if (!sd) {
      asio::post(io, [done, n = name()] { done(make_error(errc::not_open, "indicator port " + n + " is not open")); });
      return;
    }
    if (settings.mode != IndicatorMode::command) {
      asio::post(io, [done, cmd] {
        done(make_error(errc::not_supported, std::string("indicator streams (menu 2207 stream mode): hardware ") +
                                                 (cmd == IndicatorCommand::zero ? "zero" : "tare") +
                                                 " needs command mode"));
      });
      return;
    }
    pending.push_back(Op{cmd, std::move(done)});
    send_next();
  }
};

Indicator::Indicator(asio::io_context& io, IndicatorSettings settings)
    : impl_(std::make_shared<Impl>(io, std::move(settings))) {}
Indicator::~Indicator() {
  impl_->fault_cb = nullptr;
  impl_->sample_cb = nullptr;
  impl_->frame_cb = nullptr;
  impl_->close();
}
common::Status Indicator::open() { return impl_->open(); }
void Indicator::close() { impl_->close(); }
bool Indicator::is_open() const { return impl_->sd.has_value(); }
void Indicator::on_sample(std::function<void(const common::ForceSample&)> cb) { impl_->sample_cb = std::move(cb); }
void Indicator::on_frame(std::function<void(const IndicatorFrame&, const common::ForceSample&)> cb) {
  impl_->frame_cb = std::move(cb);
}
void Indicator::on_fault(std::function<void(const common::Error&)> cb) { impl_->fault_cb = std::move(cb); }
void Indicator::zero(std::function<void(common::Status)> done) { impl_->command(IndicatorCommand::zero, std::move(done)); }
void Indicator::tare(std::function<void(common::Status)> done) { impl_->command(IndicatorCommand::tare, std::move(done)); }
const Indicator::Stats& Indicator::stats() const { return impl_->stats; }
const IndicatorSettings& Indicator::settings() const { return impl_->settings; }

}  // namespace rig::daq
