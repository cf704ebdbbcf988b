// rigd's two instruments: connecting (and reconnecting), the samples they send, their
// faults, and the stand's rest at shutdown.
#include "instruments.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "rig/common/time.hpp"
#include "rig/daq/errors.hpp"

namespace rig::rigd {

using common::monotonic_ns_now;
using json = nlohmann::json;

Instruments::Instruments(boost::asio::io_context& io, const control::Config& cfg)
    : cfg_(cfg), reconnect_timer_(io), shutdown_timer_(io) {
  daq::IndicatorSettings is;
  is.serial = {cfg_.indicator.port, cfg_.indicator.baud, cfg_.indicator.framing};
  is.format = cfg_.indicator.format;
  is.mode = cfg_.indicator.mode;
  is.device_id = cfg_.indicator.device_id;
  is.poll_interval = std::chrono::milliseconds(cfg_.indicator.poll_interval_ms);
  is.read_hold = std::chrono::milliseconds(cfg_.indicator.read_hold_ms);
  indicator_ = std::make_unique<daq::Indicator>(io, is);
  indicator_->on_sample([this](const common::ForceSample& s) { on_force(s); });
  indicator_->on_fault([this](const common::Error& e) { on_indicator_fault(e); });

  daq::StandSettings ss;
  ss.serial = {cfg_.stand.port, cfg_.stand.baud, cfg_.stand.framing};
  ss.poll_interval = std::chrono::milliseconds(cfg_.stand.poll_interval_ms);
  stand_ = daq::make_esm303_stand(io, ss);
  stand_->on_position([this](const common::PositionSample& p) { on_position(p); });
  stand_->on_fault([this](const common::Error& e) { on_stand_fault(e); });
}

// An absent stand is retried by try_connect; one held by another process (a second rigd
// on the same port) is a refusal: that stand is the other daemon's to stop, not ours.
void Instruments::open_stand_first() {
  auto st = connect_stand();
  if (!st && st.error().code == daq::errc::port_busy)
    throw std::runtime_error("stand: " + st.error().message + ": is another rigd driving it? Stop that one first");
}

void Instruments::start() { try_connect(); }

// Opens whichever instrument is not open, and comes back after the reconnect interval. A
// failure to open is logged when its message changes, not on every attempt.
void Instruments::try_connect() {
  if (stopping_) return;
  if (!indicator_->is_open()) connect_indicator();
  if (!stand_->is_open()) connect_stand();
  schedule_reconnect();
}

void Instruments::schedule_reconnect() {
  reconnect_timer_.expires_after(std::chrono::milliseconds(cfg_.reconnect_interval_ms));
  reconnect_timer_.async_wait([this](boost::system::error_code ec) {
    if (!ec) try_connect();
  });
}

void Instruments::connect_indicator() {
  auto st = indicator_->open();
  if (st) {
    indicator_error_.clear();
    frame_times_.clear();
    spdlog::info("indicator connected on {}", cfg_.indicator.port);
  } else if (st.error().message != indicator_error_) {
    indicator_error_ = st.error().message;
    spdlog::warn("indicator: {}", indicator_error_);
  }
}

common::Status Instruments::connect_stand() {
  auto st = stand_->open();
  if (st) {
    stand_error_.clear();
    // Whatever the stand was doing before we came up (a crash mid-trial), stop it.
    if (auto s = stand_->stop_now(); !s) spdlog::error("stand: stop on connect failed: {}", s.error().message);
    stand_->start_polling();
    if (listener_.stand_connected) listener_.stand_connected();
    spdlog::info("stand connected on {} (told to stop)", cfg_.stand.port);
  } else if (st.error().message != stand_error_) {
    stand_error_ = st.error().message;
    spdlog::warn("stand: {}", stand_error_);
  }
  return st;
}

void Instruments::stop_stand() {
  if (auto st = stand_->stop_now(); !st) spdlog::error("stand: stop failed: {}", st.error().message);
}

bool Instruments::stand_answering(std::int64_t now_ns) const {
  return stand_->is_open() && have_travel_ && now_ns - last_position_mono_ns_ <= 1'000'000'000;
}

bool Instruments::indicator_answering(std::int64_t now_ns) const {
  return indicator_->is_open() && !frame_times_.empty() && now_ns - frame_times_.back() <= 1'000'000'000;
}

double Instruments::frame_rate_hz() const {
  if (frame_times_.size() < 2) return 0.0;
  const double span_s = (frame_times_.back() - frame_times_.front()) * 1e-9;
  // Not enough history yet for a rate over the window: report nothing rather than a guess.
  if (span_s < 0.5 * cfg_.frame_rate_window_ms * 1e-3) return 0.0;
  return (frame_times_.size() - 1) / span_s;
}

void Instruments::on_force(const common::ForceSample& raw) {
  if (listener_.before_force) listener_.before_force(monotonic_ns_now());
  frame_times_.push_back(raw.mono_ns);
  const std::int64_t window = static_cast<std::int64_t>(cfg_.frame_rate_window_ms) * 1'000'000;
  while (!frame_times_.empty() && raw.mono_ns - frame_times_.front() > window) frame_times_.pop_front();
  last_force_n_ = raw.force_n;
  if (listener_.force) listener_.force(raw);
}

void Instruments::on_position(const common::PositionSample& p) {
  last_travel_mm_ = p.travel_mm;
  have_travel_ = true;
  stand_error_.clear();  // it answers again
  last_position_mono_ns_ = p.mono_ns;
  if (listener_.position) listener_.position(p);
}

void Instruments::on_indicator_fault(const common::Error& e) {
  spdlog::error("indicator fault: {}", e.message);
  indicator_error_ = e.message;
  indicator_->close();
  if (listener_.fault) listener_.fault("indicator: " + e.message);
}

void Instruments::on_stand_fault(const common::Error& e) {
  stand_error_ = e.message;
  if (e.code == daq::errc::reply_timeout) {
    // One unanswered query is not yet a fault: the runner aborts when the stand has been
    // silent for [safety] stand_timeout_ms (a loaded host can delay a reply past the
    // driver's 200 ms). The port stays open so a stop can still be written to it.
    if (auto line = stand_timeout_log_.admit(e.message, monotonic_ns_now())) spdlog::warn("stand: {}", *line);
    return;
  }
  spdlog::error("stand fault: {}", e.message);
  // The stop goes out (if the port is still there) before the port is closed.
  if (listener_.fault) listener_.fault("stand: " + e.message);
  // A vanished port is closed and reopened by the reconnect loop.
  stand_->close();
}

// An instrument's readings are shown only while it answers: the port is open and its
// last reading is younger than its [safety] timeout, and at least 2 s (four frames at the
// CI-600A's factory transmit interval, menu 2202 = 50: 2 frames/s; a slow indicator is
// not a missing one). Otherwise force_n / travel_mm are left out (never the last value of
// a cable that is gone) and last_seen_s says how old the last reading is.
void Instruments::describe(json& status, std::int64_t now_ns) const {
  auto one = [now_ns](bool open, bool seen, std::int64_t seen_ns, int timeout_ms) {
    json d{{"connected", open}};
    const std::int64_t stale_ns = std::max<std::int64_t>(timeout_ms, 2000) * 1'000'000;
    const bool answering = open && seen && now_ns - seen_ns <= stale_ns;
    d["answering"] = answering;
    d["last_seen_s"] = seen ? json((now_ns - seen_ns) * 1e-9) : json(nullptr);
    return std::pair{d, answering};
  };
  auto [ind, ind_fresh] = one(indicator_->is_open(), !frame_times_.empty(),
                                   frame_times_.empty() ? 0 : frame_times_.back(), cfg_.safety.indicator_timeout_ms);
  ind["port"] = cfg_.indicator.port;
  ind["frame_rate_hz"] = ind_fresh ? frame_rate_hz() : 0.0;
  if (ind_fresh) ind["force_n"] = last_force_n_;
  ind["error"] = indicator_error_;
  status["indicator"] = ind;
  auto [st, st_fresh] = one(stand_->is_open(), have_travel_, last_position_mono_ns_, cfg_.safety.stand_timeout_ms);
  st["port"] = cfg_.stand.port;
  if (st_fresh) st["travel_mm"] = last_travel_mm_;
  st["error"] = stand_error_;
  status["stand"] = st;
}

void Instruments::shut_down(std::function<void()> done) {
  stopping_ = true;
  reconnect_timer_.cancel();
  indicator_->close();
  confirm_rest(monotonic_ns_now() + 1'000'000'000, done);
}

// The port is not closed on a stop that may have been lost on the line: rigd asks the stand
// whether it moves (ESM303 'p': U/D/S) and repeats the stop until it answers S, for at most
// 1 s (well inside the unit's TimeoutStopSec).
void Instruments::confirm_rest(std::int64_t deadline_ns, const std::function<void()>& done) {
  if (!stand_->is_open()) return close_stand(done);
  stand_->request_status([this, deadline_ns, done](common::Result<daq::StandState> st) {
    if (st && st->motion == daq::StandState::Motion::stopped) {
      spdlog::info("stand: at rest");
      return close_stand(done);
    }
    if (monotonic_ns_now() >= deadline_ns) {
      spdlog::error("stand: not confirmed at rest within 1 s of the stop ({}): closing it anyway",
                    st ? "it reports motion" : st.error().message);
      return close_stand(done);
    }
    if (st) spdlog::warn("stand: still moving after the stop: stop sent again");
    if (!stand_->is_open()) return close_stand(done);
    if (auto s = stand_->stop_now(); !s) spdlog::error("stand: stop failed: {}", s.error().message);
    shutdown_timer_.expires_after(std::chrono::milliseconds(20));
    shutdown_timer_.async_wait([this, deadline_ns, done](boost::system::error_code) { confirm_rest(deadline_ns, done); });
  });
}

void Instruments::close_stand(const std::function<void()>& done) {
  shutdown_timer_.cancel();
  stand_->close();
  done();
}

}  // namespace rig::rigd
