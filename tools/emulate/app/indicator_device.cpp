#include "indicator_device.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "rig/emulate/line_timing.hpp"

namespace rig::emulate {

IndicatorDevice::IndicatorDevice(const EmulatorConfig& cfg, World& world, FaultSettings& faults)
    : cfg_(cfg),
      world_(world),
      faults_(faults),
      model_(cfg.indicator, cfg.seed),
      port_("indicator", cfg.indicator_link),
      fault_rng_(cfg.seed ^ 0x9E3779B97F4A7C15ULL),
      adc_period_s_(1.0 / cfg.adc_rate),
      tx_period_s_(cfg.interval_10ms > 0 ? cfg.interval_10ms * 0.010 : 1.0 / cfg.adc_rate),
      period_s_(frame_period_s(cfg.interval_10ms, cfg.adc_rate, cfg.baud, cfg.framing,
                               frame_length(cfg.indicator.format))) {}

double IndicatorDevice::next_deadline_s() const {
  return cfg_.mode == OutputMode::stream ? std::min(next_adc_s_, next_tx_s_) : next_adc_s_;
}

void IndicatorDevice::tick(double t_s) {
  if (t_s >= next_adc_s_) {
    model_.set_forced_overload(faults_.overload);
    model_.sample(t_s, world_.force_at(t_s));
    next_adc_s_ += adc_period_s_;
    if (next_adc_s_ <= t_s) next_adc_s_ = t_s + adc_period_s_;  // fell behind: do not catch up in a rush
  }
  if (cfg_.mode == OutputMode::stream && t_s >= next_tx_s_) {
    transmit_frames(t_s);
    next_tx_s_ += tx_period_s_;
    if (next_tx_s_ < t_s - tx_period_s_) next_tx_s_ = t_s + tx_period_s_;
    next_tx_s_ = std::max(next_tx_s_, line_free_s_);
  }
}

void IndicatorDevice::transmit_frames(double t_s) {
  // Nobody on the line: the bytes would be lost anyway; keep a pending burst for the reader.
  if (faults_.silence || !port_.has_reader()) return;
  const int n = std::max(1, faults_.burst_frames);
  faults_.burst_frames = 0;
  const std::string frame = model_.frame();
  std::string bytes;
  int frames = 0;
  for (int i = 0; i < n; ++i) {
    std::string one = mangle_frame(faults_, frame, fault_rng_, counters_);
    if (!one.empty()) ++frames;
    bytes += one;
  }
  if (bytes.empty()) return;
  // At the wrong rate the reader's UART samples the bits at the wrong instants: bytes
  // that are not the ones sent, here all with bit 7 set (no CR, LF or digit survives).
  if (!line_matches())
    for (char& ch : bytes) ch = static_cast<char>(0x80 | ((static_cast<unsigned char>(ch) * 37u) & 0x7F));
  if (port_.write(bytes) > 0) frames_sent_ += static_cast<std::uint64_t>(frames);
  line_free_s_ = std::max(line_free_s_, t_s) + line_time_s(bytes.size(), cfg_.baud, cfg_.framing);
}

bool IndicatorDevice::line_matches() const { return !cfg_.line_check || port_.reader_baud() == cfg_.baud; }

void IndicatorDevice::on_input(double t_s) {
  const std::string in = port_.read_available();
  if (in.empty() || cfg_.mode != OutputMode::command || faults_.silence || !line_matches()) return;
  lines_.feed(in, [&](std::string_view line) {
    const IndicatorCommand c = parse_indicator_command(line, cfg_.indicator.device_id);
    spdlog::debug("indicator: command '{}'", c.text);
    switch (c.kind) {
      case IndicatorCommandKind::read_weight:
        // The reply is the latest A/D reading; bring it up to date first.
        model_.set_forced_overload(faults_.overload);
        model_.sample(t_s, world_.force_at(t_s));
        transmit_frames(t_s);
        break;
      case IndicatorCommandKind::zero:
      case IndicatorCommandKind::tare: {
        const bool done = c.kind == IndicatorCommandKind::zero ? model_.zero() : model_.tare();
        port_.write(done ? c.text + "\r\n" : std::string(kReplyCannotExecute));
        break;
      }
      case IndicatorCommandKind::unknown:
        port_.write(kReplyUnknown);
        break;
      case IndicatorCommandKind::other_device:
        break;  // addressed to another indicator on the line
    }
  });
}

}  // namespace rig::emulate
