// CI-600A driver: bytes from the port (PortLink) -> IndicatorFramer -> ForceSamples; in
// command mode (CI-605 manual, RS-232 chapter, menu 2207 "command type 1") ddRW polling
// and ddMZ / ddMT zero and tare.
#include "rig/daq/indicator.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <deque>
#include <optional>

#include "port_link.hpp"
#include "rig/daq/ci600_framer.hpp"
#include "rig/daq/frame_clock.hpp"

namespace rig::daq {

namespace asio = boost::asio;

namespace {
// With read_hold, the reader waits for a frame as it arrives (a prompt read: an anchor of
// FrameClock) at least this often; the frames between anchors are stamped from them.
constexpr std::int64_t kAnchorEveryNs = 100'000'000;

std::int64_t line_byte_ns(const SerialSettings& s) {
  const auto fr = parse_framing(s.framing);
  if (!fr || s.baud <= 0) return 0;  // refused at open()
  return byte_time_ns(s.baud, fr->data_bits, fr->parity != 'N', fr->stop_bits);
}
}  // namespace

struct Indicator::Impl : std::enable_shared_from_this<Indicator::Impl> {
  struct Op {
    IndicatorCommand cmd;
    std::function<void(common::Status)> done;  // empty for the RW poll
  };

  asio::io_context& io;
  IndicatorSettings settings;
  detail::PortLink link;
  IndicatorFramer framer;
  FrameClock clock;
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
  bool writing = false;  // wbuf is owned by a write until its handler runs

  Impl(asio::io_context& io_, IndicatorSettings s)
      : io(io_),
        settings(std::move(s)),
        link(io_, "indicator", settings.serial,
             {[this](Bytes b, const detail::PortLink::ReadInfo& r) { return on_bytes(b, r); },
              [this](const common::Error& e) { fault(e); }},
             settings.effective_read_hold()),
        framer(settings.format, settings.cas10_unit, true,
               !settings.serial.framing.empty() && settings.serial.framing[0] == '7'),
        clock(line_byte_ns(settings.serial)),
        poll_timer(io_),
        reply_timer(io_) {}

  std::string name() const { return link.name(); }

  common::Status open() {
    if (link.is_open()) return common::ok_status();
    if (settings.mode == IndicatorMode::command && (settings.device_id < 0 || settings.device_id > 99))
      return make_error(errc::bad_settings, "indicator device_id " + std::to_string(settings.device_id) +
                                                " must be 0..99 in command mode (ASCII dd)");
    if (settings.read_hold.count() < 0 || settings.read_hold > std::chrono::milliseconds(kMaxReadHoldMs))
      return make_error(errc::bad_settings, "indicator read_hold " + std::to_string(settings.read_hold.count()) +
                                                " ms must be 0.." + std::to_string(kMaxReadHoldMs) + " ms");
    if (auto st = link.open(shared_from_this()); !st) return st;
    framer.reset();
    clock.reset();
    spdlog::info("indicator: opened {} ({} baud {}, {} frames, {} mode)", name(), settings.serial.baud,
                 settings.serial.framing, to_string(settings.format), to_string(settings.mode));
    if (settings.mode == IndicatorMode::command) arm_poll(std::chrono::milliseconds(0));
    return common::ok_status();
  }

  void close() {
    if (!link.is_open()) return;
    link.close();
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

  // The frames of a read, stamped (FrameClock), then handed on in stream order.
  detail::PortLink::Next on_bytes(Bytes bytes, const detail::PortLink::ReadInfo& r) {
    const std::uint64_t g = link.generation();
    ++stats.reads;
    std::vector<IndicatorFramer::Event> events;
    std::vector<std::size_t> frame_after;  // per frame: the read's bytes after its last byte
    if (r.prompt) {
      framer.push(bytes, events);  // all stamped with the read's time: offsets not needed
      for (const auto& ev : events)
        if (std::holds_alternative<IndicatorFrame>(ev)) frame_after.push_back(0);
    } else {
      for (std::size_t i = 0; i < bytes.size(); ++i) {
        const std::size_t before = events.size();
        framer.push(bytes.subspan(i, 1), events);
        for (std::size_t e = before; e < events.size(); ++e)
          if (std::holds_alternative<IndicatorFrame>(events[e])) frame_after.push_back(bytes.size() - 1 - i);
      }
    }
    stats.bad_bytes = framer.discarded_bytes();
    std::vector<std::int64_t> stamps(frame_after.size());
    clock.stamp({r.mono_ns, r.drained_mono_ns, r.prompt}, frame_after, stamps);
    std::size_t f = 0;
    for (auto& ev : events) {
      if (auto* fr = std::get_if<IndicatorFrame>(&ev)) {
        const std::int64_t mono = stamps[f++];
        on_frame_event(*fr, mono, r.wall_ns - (r.mono_ns - mono));
      } else {
        on_reply(std::get<CommandReply>(ev));
      }
      if (g != link.generation()) return detail::PortLink::Next::on_data;  // a callback closed the port
    }
    // A frame half in, or an anchor due: read the next one as it arrives.
    if (r.prompt && framer.buffered_bytes() > 0) return detail::PortLink::Next::on_data;
    if (!r.prompt && r.mono_ns - clock.last_anchor_ns() >= kAnchorEveryNs) return detail::PortLink::Next::on_data;
    return detail::PortLink::Next::after_hold;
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
    const std::uint64_t g = link.generation();
    // Copies: a callback may close or destroy the Indicator while it runs.
    if (auto cb = frame_cb) cb(fr, s);
    if (g != link.generation()) return;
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
    poll_timer.async_wait([self = shared_from_this(), g = link.generation()](const boost::system::error_code& ec) {
      if (ec || g != self->link.generation() || !self->link.is_open()) return;
      if (!self->inflight) {
        if (!self->pending.empty()) self->send_next();
        else self->send(Op{IndicatorCommand::request_weight, nullptr});
      }
      self->arm_poll(self->settings.poll_interval);
    });
  }

  void send_next() {
    if (inflight || writing || pending.empty() || !link.is_open()) return;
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
    link.write(wbuf, shared_from_this(), [this](bool ok) {
      writing = false;
      if (ok) send_next();
    });
    reply_timer.expires_after(settings.reply_timeout);
    reply_timer.async_wait([self = shared_from_this(), g = link.generation(), seq](const boost::system::error_code& ec) {
      if (ec || g != self->link.generation() || seq != self->op_seq || !self->inflight) return;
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
    if (!link.is_open()) {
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
bool Indicator::is_open() const { return impl_->link.is_open(); }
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
