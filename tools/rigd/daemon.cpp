#include "daemon.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <SQLiteCpp/SQLiteCpp.h>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "notify.hpp"
#include "rig/common/build_info.hpp"
#include "rig/common/time.hpp"
#include "rig/daq/errors.hpp"

namespace rig::rigd {

namespace asio = boost::asio;
using common::monotonic_ns_now;
using common::unix_ns_now;
using json = nlohmann::json;

namespace {
constexpr auto kTick = std::chrono::milliseconds(10);  // timeout checks; well under the 50 ms stop budget

daq::FrameFormat frame_format(const std::string& s) {
  if (s == "cas10") return daq::FrameFormat::cas10;
  if (s == "and18") return daq::FrameFormat::and18;
  return daq::FrameFormat::cas22;
}
}  // namespace

Daemon::Daemon(Config cfg)
    : cfg_(std::move(cfg)),
      signals_(io_, SIGINT, SIGTERM),
      reconnect_timer_(io_),
      tick_timer_(io_),
      watchdog_timer_(io_),
      control_(io_, [this](const Request& r, ControlSession& s) { return handle(r, s); }) {}

Daemon::~Daemon() = default;

void Daemon::start_up() {
  namespace fs = std::filesystem;
  spdlog::info("rigd {} ({}) config {}", common::version(), common::build_id(), cfg_.source);
  // The database first: a corrupt or newer database stops start-up with its own message.
  store_ = std::make_unique<db::Store>(db::Store::open(cfg_.database));
  store_->set_operator("rigd");
  if (int n = store_->abort_running_trials("daemon restart"); n > 0)
    spdlog::warn("{} trial(s) left running by an earlier daemon marked aborted (daemon restart)", n);
  db::SampleWriterOptions wo;
  wo.max_latency = std::chrono::milliseconds(cfg_.commit_interval_ms);
  writer_ = std::make_unique<db::SampleWriter>(cfg_.database, wo, [this](const db::WriteError& e) {
    asio::post(io_, [this, e] { on_storage_error(e); });
  });
  fs::create_directories(cfg_.recovery_dir);

  daq::IndicatorSettings is;
  is.serial = {cfg_.indicator.port, cfg_.indicator.baud, cfg_.indicator.framing};
  is.format = frame_format(cfg_.indicator.format);
  is.mode = cfg_.indicator.mode == "command" ? daq::IndicatorMode::command : daq::IndicatorMode::stream;
  is.device_id = cfg_.indicator.device_id;
  is.poll_interval = std::chrono::milliseconds(cfg_.indicator.poll_interval_ms);
  indicator_ = std::make_unique<daq::Indicator>(io_, is);
  indicator_->on_sample([this](const common::ForceSample& s) { on_force(s); });
  indicator_->on_fault([this](const common::Error& e) { on_indicator_fault(e); });

  daq::StandSettings ss;
  ss.serial = {cfg_.stand.port, cfg_.stand.baud, cfg_.stand.framing};
  ss.poll_interval = std::chrono::milliseconds(cfg_.stand.poll_interval_ms);
  stand_ = daq::make_esm303_stand(io_, ss);
  stand_->on_position([this](const common::PositionSample& p) { on_position(p); });
  stand_->on_fault([this](const common::Error& e) { on_stand_fault(e); });

  control_.listen(cfg_.socket, cfg_.socket_mode, cfg_.socket_group);
  signals_.async_wait([this](boost::system::error_code ec, int sig) {
    if (!ec) on_signal(sig);
  });
  try_connect();
  if (auto wd = watchdog_interval()) schedule_watchdog(*wd / 2);
  notify("READY=1\nSTATUS=serving " + cfg_.socket);
  spdlog::info("ready: database {}, control socket {}", cfg_.database, cfg_.socket);
}

int Daemon::run() {
  try {
    start_up();
  } catch (const std::exception& e) {
    spdlog::critical("start-up failed: {}", e.what());
    std::cerr << "rigd: " << e.what() << "\n";
    return 2;
  }
  io_.run();
  return 0;
}

void Daemon::on_signal(int sig) {
  spdlog::info("signal {}: stopping", sig);
  stopping_ = true;
  if (trial_) {
    trial_->runner.abort(sig == SIGTERM ? "daemon stopping (SIGTERM)" : "daemon stopping (SIGINT)", monotonic_ns_now());
    execute_actions();
    finish_trial_if_done();
  } else if (stand_->is_open()) {
    (void)stand_->stop_now();
  }
  if (!writer_->flush_durable(std::chrono::seconds(5))) {
    std::string path = cfg_.recovery_dir + "/pending-" + std::to_string(unix_ns_now()) + ".jsonl";
    std::size_t n = writer_->dump_pending(path);
    spdlog::error("could not commit everything before stopping: {} record(s) written to {}", n, path);
  }
  notify("STOPPING=1");
  reconnect_timer_.cancel();
  tick_timer_.cancel();
  watchdog_timer_.cancel();
  control_.close();
  indicator_->close();
  stand_->close();
  io_.stop();
}

// ---- instruments ----

void Daemon::try_connect() {
  if (stopping_) return;
  if (!indicator_->is_open()) {
    auto st = indicator_->open();
    if (st) {
      indicator_connected_ = true;
      indicator_error_.clear();
      frame_times_.clear();
      spdlog::info("indicator connected on {}", cfg_.indicator.port);
    } else if (st.error().message != indicator_error_) {
      indicator_error_ = st.error().message;
      spdlog::warn("indicator: {}", indicator_error_);
    }
  }
  if (!stand_->is_open()) {
    auto st = stand_->open();
    if (st) {
      stand_connected_ = true;
      stand_error_.clear();
      // Whatever the stand was doing before we came up (a crash mid-trial), stop it.
      if (auto s = stand_->stop_now(); !s) spdlog::error("stand: stop on connect failed: {}", s.error().message);
      stand_->start_polling();
      if (!trial_) arm_stop_confirmation();
      spdlog::info("stand connected on {} (told to stop)", cfg_.stand.port);
    } else if (st.error().message != stand_error_) {
      stand_error_ = st.error().message;
      spdlog::warn("stand: {}", stand_error_);
    }
  }
  schedule_reconnect();
}

void Daemon::schedule_reconnect() {
  reconnect_timer_.expires_after(std::chrono::milliseconds(cfg_.reconnect_interval_ms));
  reconnect_timer_.async_wait([this](boost::system::error_code ec) {
    if (!ec) try_connect();
  });
}

// The tick drives the runner's timeouts; it runs only while a trial is on (started with
// the trial, stops with it): an idle daemon wakes only for frames and the watchdog.
void Daemon::schedule_tick() {
  tick_timer_.expires_after(kTick);
  tick_timer_.async_wait([this](boost::system::error_code ec) {
    if (ec || !trial_) return;
    trial_->runner.on_tick(monotonic_ns_now());
    execute_actions();
    finish_trial_if_done();
    if (trial_) schedule_tick();
  });
}

void Daemon::schedule_watchdog(std::chrono::microseconds half) {
  // Petted from the event loop itself: if the loop stalls, systemd stops hearing from us.
  notify("WATCHDOG=1");
  watchdog_timer_.expires_after(half);
  watchdog_timer_.async_wait([this, half](boost::system::error_code ec) {
    if (!ec) schedule_watchdog(half);
  });
}

double Daemon::frame_rate_hz() const {
  if (frame_times_.size() < 2) return 0.0;
  const double span_s = (frame_times_.back() - frame_times_.front()) * 1e-9;
  // Not enough history yet for a rate over the window: report nothing rather than a guess.
  if (span_s < 0.5 * cfg_.frame_rate_window_ms * 1e-3) return 0.0;
  return (frame_times_.size() - 1) / span_s;
}

void Daemon::on_force(const common::ForceSample& raw) {
  frame_times_.push_back(raw.mono_ns);
  const std::int64_t window = static_cast<std::int64_t>(cfg_.frame_rate_window_ms) * 1'000'000;
  while (!frame_times_.empty() && raw.mono_ns - frame_times_.front() > window) frame_times_.pop_front();
  if (!trial_) {
    last_force_n_ = raw.force_n;
    return;
  }
  auto& t = *trial_;
  t.runner.on_force(raw);
  common::ForceSample s = raw;
  s.force_n = raw.force_n - t.runner.zero_offset_n();  // stored after the (software) zero
  last_force_n_ = s.force_n;
  writer_->enqueue(t.id, s, raw.mono_ns);
  ++t.n_force;
  execute_actions();
  // Live stream, at most 20 lines/s, for `rig run`.
  if (s.mono_ns - t.last_live_ns >= 50'000'000 && control_.subscriber_count() > 0) {
    t.last_live_ns = s.mono_ns;
    json j{{"event", "sample"}, {"trial_id", t.id}, {"phase", common::to_string(t.runner.phase())},
           {"depth_mm", t.runner.depth_mm()}, {"force_n", s.force_n}, {"travel_mm", last_travel_mm_},
           {"t_s", (s.mono_ns - t.started_mono_ns) * 1e-9}};
    control_.broadcast(j.dump(-1, ' ', false, json::error_handler_t::replace));
  }
  finish_trial_if_done();
}

void Daemon::on_position(const common::PositionSample& p) {
  last_travel_mm_ = p.travel_mm;
  have_travel_ = true;
  stand_error_.clear();  // it answers again
  last_position_mono_ns_ = p.mono_ns;
  if (!trial_) {
    if (confirm_stop_) confirm_stopped(p);
    return;
  }
  trial_->runner.on_position(p);
  writer_->enqueue(trial_->id, p, p.mono_ns);
  ++trial_->n_position;
  execute_actions();
  finish_trial_if_done();
}

// After a trial ends (and when the stand connects) rigd watches the travel until the
// crosshead has been at rest for kRestNs, and repeats the stop while it still moves. A
// stop sent while the stand did not listen (a mute stand, a cable that came back) is
// otherwise lost and the cone keeps driving into the specimen (tests/reliability,
// SerialChaos "mute stand"). One display digit (0.01 mm) of change counts as motion.
void Daemon::arm_stop_confirmation() {
  confirm_stop_ = true;
  confirm_have_ref_ = false;
  confirm_resends_ = 0;
}

void Daemon::confirm_stopped(const common::PositionSample& p) {
  constexpr double kMovedMm = 0.01;
  constexpr std::int64_t kRestNs = 1'500'000'000, kResendNs = 200'000'000;
  if (!confirm_have_ref_) {
    confirm_have_ref_ = true;
    confirm_ref_mm_ = p.travel_mm;
    confirm_ref_ns_ = p.mono_ns;
    return;
  }
  if (std::abs(p.travel_mm - confirm_ref_mm_) >= kMovedMm) {
    if (p.mono_ns - confirm_last_stop_ns_ >= kResendNs) {
      confirm_last_stop_ns_ = p.mono_ns;
      ++confirm_resends_;
      spdlog::warn("stand: still moving ({:.2f} -> {:.2f} mm) with no trial running: stop sent again", confirm_ref_mm_,
                   p.travel_mm);
      if (auto st = stand_->stop_now(); !st) spdlog::error("stand: stop failed: {}", st.error().message);
    }
    confirm_ref_mm_ = p.travel_mm;
    confirm_ref_ns_ = p.mono_ns;
  } else if (p.mono_ns - confirm_ref_ns_ >= kRestNs) {
    confirm_stop_ = false;
    if (confirm_resends_ > 0) spdlog::info("stand: at rest after {} repeated stop(s)", confirm_resends_);
  }
}

void Daemon::on_indicator_fault(const common::Error& e) {
  spdlog::error("indicator fault: {}", e.message);
  indicator_connected_ = false;
  indicator_error_ = e.message;
  indicator_->close();
  if (trial_) {
    trial_->runner.on_fault("indicator: " + e.message, monotonic_ns_now());
    execute_actions();
    finish_trial_if_done();
  }
}

void Daemon::on_stand_fault(const common::Error& e) {
  stand_error_ = e.message;
  if (e.code == daq::errc::reply_timeout) {
    // One unanswered query is not yet a fault: the runner aborts when the stand has been
    // silent for [safety] stand_timeout_ms (a loaded host can delay a reply past the
    // driver's 200 ms). The port stays open so a stop can still be written to it.
    spdlog::warn("stand: {}", e.message);
    return;
  }
  spdlog::error("stand fault: {}", e.message);
  if (trial_) {
    trial_->runner.on_fault("stand: " + e.message, monotonic_ns_now());
    execute_actions();  // the stop goes out (if the port is still there)
    finish_trial_if_done();
  }
  // A vanished port is closed and reopened by the reconnect loop.
  stand_connected_ = false;
  stand_->close();
}

void Daemon::on_storage_error(const db::WriteError& e) {
  storage_error_ = e.message;
  spdlog::error("storage: {} ({} record(s) kept in memory)", e.message, e.pending_samples);
  std::string path = cfg_.recovery_dir + "/pending-" + std::to_string(unix_ns_now()) + ".jsonl";
  if (trial_) {
    trial_->runner.abort("storage failure: " + e.message, monotonic_ns_now());
    execute_actions();
    finish_trial_if_done();
  }
  std::size_t n = writer_->dump_pending(path);
  spdlog::error("storage: {} pending record(s) also written to {}; they stay queued and are committed "
                "when the database accepts writes again", n, path);
}

void Daemon::execute_actions() {
  if (!trial_) return;
  for (const auto& a : trial_->runner.take_actions()) {
    switch (a.kind) {
      case daq::ActionKind::stop:
        if (auto st = stand_->stop_now(); !st) spdlog::error("stand: stop failed: {}", st.error().message);
        break;
      case daq::ActionKind::set_speed:
        stand_->set_speed(a.speed_mm_min);
        break;
      case daq::ActionKind::move_down:
        stand_->move_down();
        break;
      case daq::ActionKind::move_up:
        stand_->move_up();
        break;
      case daq::ActionKind::zero_indicator:
        indicator_->zero([this](common::Status st) {
          if (trial_) {
            trial_->runner.on_zero_result(st.ok(), st.ok() ? "" : st.error().message, monotonic_ns_now());
            execute_actions();
            finish_trial_if_done();
          }
        });
        break;
    }
  }
  for (const auto& ev : trial_->runner.take_phase_events()) {
    writer_->enqueue(trial_->id, ev);
    if (ev.phase == common::Phase::penetration && trial_->runner.contact_found())
      writer_->enqueue_contact(trial_->id, trial_->runner.contact_travel_mm(), trial_->runner.contact_mono_ns());
    spdlog::info("trial {}: {}", trial_->id, common::to_string(ev.phase));
    control_.broadcast(json{{"event", "phase"}, {"trial_id", trial_->id}, {"phase", common::to_string(ev.phase)}}.dump(-1, ' ', false, json::error_handler_t::replace));
  }
}

void Daemon::finish_trial_if_done() {
  if (!trial_ || !trial_->runner.finished()) return;
  auto& r = trial_->runner;
  const db::Id id = trial_->id;
  const bool ok = r.outcome() == daq::Outcome::completed;
  writer_->finish_trial(id, ok ? db::TrialStatus::completed : db::TrialStatus::aborted, r.abort_reason(), unix_ns_now());
  LastTrial lt{id, ok ? "completed" : "aborted", r.abort_reason()};
  // The end of a trial is committed durably; results are computed from the stored raw samples.
  // Not while the writer is failing: the flush would only hold the event loop (and the
  // watchdog, the control socket, the other instrument) for its whole timeout.
  if (!writer_->failing() && writer_->flush_durable(std::chrono::seconds(3))) {
    try {
      auto res = store_->compute_results(id);
      lt.compressive_n = res.compressive_n;
      lt.adhesive_n = res.adhesive_n;
    } catch (const std::exception& e) {
      spdlog::error("trial {}: results not computed: {}", id, e.what());
    }
  } else {
    spdlog::error("trial {}: end of trial not committed yet (storage failing): samples are kept in memory", id);
  }
  if (ok) spdlog::info("trial {} completed: compressive {:.3f} N, adhesive {:.3f} N", id, lt.compressive_n, lt.adhesive_n);
  else spdlog::warn("trial {} aborted: {} ({} force samples kept)", id, lt.reason, trial_->n_force);
  control_.broadcast(json{{"event", "finished"}, {"trial_id", id}, {"status", lt.status}, {"reason", lt.reason},
                          {"compressive_n", lt.compressive_n}, {"adhesive_n", lt.adhesive_n},
                          {"force_samples", trial_->n_force}, {"position_samples", trial_->n_position}}
                         .dump(-1, ' ', false, json::error_handler_t::replace));
  last_trial_ = lt;
  trial_.reset();
  arm_stop_confirmation();
}

// ---- control ----

std::string Daemon::handle(const Request& req, ControlSession&) {
  if (std::holds_alternative<StatusRequest>(req)) return status_json();
  if (std::holds_alternative<SubscribeRequest>(req)) return json{{"ok", true}, {"subscribed", true}}.dump(-1, ' ', false, json::error_handler_t::replace);
  if (const auto* a = std::get_if<AbortRequest>(&req)) {
    if (!trial_) return json{{"ok", false}, {"error", "no trial is running"}}.dump(-1, ' ', false, json::error_handler_t::replace);
    const db::Id id = trial_->id;
    trial_->runner.abort(a->reason, monotonic_ns_now());
    execute_actions();
    finish_trial_if_done();
    return json{{"ok", true}, {"trial_id", id}, {"aborted", true}}.dump(-1, ' ', false, json::error_handler_t::replace);
  }
  if (const auto* in = std::get_if<InjectRequest>(&req)) return inject(*in);
  return start_trial(std::get<StartRequest>(req));
}

// Storage fault injection on the writer's own connection, for the reliability tests
// (tests/reliability): SQLite's PRAGMA query_only makes every write fail with
// SQLITE_READONLY, PRAGMA max_page_count (lowered to the current size) every growth with
// SQLITE_FULL - what a read-only remount or a full disk do, without root. Off unless the
// daemon was started with RIGD_FAULT_INJECTION=1 in its environment.
std::string Daemon::inject(const InjectRequest& in) {
  const char* on = std::getenv("RIGD_FAULT_INJECTION");
  if (!on || std::string(on) != "1")
    return json{{"ok", false}, {"error", "fault injection is off (start rigd with RIGD_FAULT_INJECTION=1)"}}.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string sql;
  switch (in.storage) {
    case InjectRequest::Storage::readonly: sql = "PRAGMA query_only = 1"; break;
    case InjectRequest::Storage::full: sql = "PRAGMA max_page_count = 1"; break;
    case InjectRequest::Storage::clear: sql = "PRAGMA query_only = 0; PRAGMA max_page_count = 1073741823"; break;
  }
  std::string error;
  writer_->run_on_connection([&](SQLite::Database& db) {
    try {
      db.exec(sql);
    } catch (const std::exception& e) {
      error = e.what();
    }
  });
  spdlog::warn("fault injection: {}{}", sql, error.empty() ? "" : " failed: " + error);
  if (!error.empty()) return json{{"ok", false}, {"error", error}}.dump(-1, ' ', false, json::error_handler_t::replace);
  return json{{"ok", true}, {"injected", sql}}.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string Daemon::start_trial(const StartRequest& r) {
  auto refuse = [](const std::string& why) { return json{{"ok", false}, {"error", why}}.dump(-1, ' ', false, json::error_handler_t::replace); };
  if (stopping_) return refuse("the daemon is stopping");
  if (trial_) return refuse("trial " + std::to_string(trial_->id) + " is running");
  if (!indicator_->is_open()) return refuse("the indicator is not connected (" + indicator_error_ + ")");
  if (!stand_->is_open() || !have_travel_ || monotonic_ns_now() - last_position_mono_ns_ > 1'000'000'000)
    return refuse("the stand is not answering" + (stand_error_.empty() ? std::string() : " (" + stand_error_ + ")"));
  if (writer_->failing()) return refuse("the database is not accepting writes: " + storage_error_);
  auto method = common::find_builtin_method(r.method);
  try {
    if (!method) {
      auto rec = store_->find_method(r.method);
      if (!rec) return refuse("no method named '" + r.method + "' (see `rig method list`)");
      method = rec->method;
    }
    if (!store_->specimen(r.specimen_id)) return refuse("no specimen " + std::to_string(r.specimen_id));
  } catch (const std::exception& e) {
    return refuse(std::string("database: ") + e.what());
  }
  const double rate = frame_rate_hz();
  if (rate <= 0.0) return refuse("the indicator's frame rate is still being measured: retry in a second");
  if (auto why = daq::frame_rate_problem(rate, *method)) return refuse(*why);

  daq::RunnerConfig rc;
  rc.method = *method;
  rc.soft_lower_mm = cfg_.safety.soft_lower_mm;
  rc.soft_upper_mm = cfg_.safety.soft_upper_mm;
  // Several frame periods of silence, never less than the configured timeout.
  rc.indicator_timeout_ns = std::max<std::int64_t>(cfg_.safety.indicator_timeout_ms * 1'000'000LL,
                                                   static_cast<std::int64_t>(5e9 / rate));
  rc.stand_timeout_ns = cfg_.safety.stand_timeout_ms * 1'000'000LL;
  rc.software_zero = cfg_.indicator.mode != "command";

  json settings{{"indicator", {{"port", cfg_.indicator.port}, {"baud", cfg_.indicator.baud},
                               {"framing", cfg_.indicator.framing}, {"format", cfg_.indicator.format},
                               {"mode", cfg_.indicator.mode}, {"device_id", cfg_.indicator.device_id},
                               {"measured_frame_rate_hz", rate}, {"zero", rc.software_zero ? "software" : "ddMZ"}}},
                {"stand", {{"port", cfg_.stand.port}, {"protocol", cfg_.stand.protocol}, {"baud", cfg_.stand.baud},
                           {"poll_interval_ms", cfg_.stand.poll_interval_ms}}},
                {"safety", {{"soft_lower_mm", rc.soft_lower_mm}, {"soft_upper_mm", rc.soft_upper_mm},
                            {"indicator_timeout_ms", rc.indicator_timeout_ns / 1'000'000},
                            {"stand_timeout_ms", cfg_.safety.stand_timeout_ms}}}};
  db::Id id = 0;
  try {
    db::TrialStart ts;
    ts.specimen_id = r.specimen_id;
    ts.method_id = store_->ensure_method(*method);
    ts.operator_name = r.operator_name;
    ts.instrument_settings_json = settings.dump(-1, ' ', false, json::error_handler_t::replace);
    id = store_->begin_trial(ts);
  } catch (const std::exception& e) {
    return refuse(std::string("database: ") + e.what());
  }
  const auto now = monotonic_ns_now();
  trial_.emplace(ActiveTrial{id, method->name, daq::TrialRunner(rc), now});
  spdlog::info("trial {} started: specimen {}, method {} v{}, indicator {:.1f} frames/s", id, r.specimen_id,
               method->name, method->version, rate);
  trial_->runner.start(now);
  execute_actions();
  schedule_tick();
  return json{{"ok", true}, {"trial_id", id}, {"frame_rate_hz", rate}}.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string Daemon::status_json() {
  json j{{"ok", true}, {"version", common::version()}, {"build", common::build_id()},
         {"state", trial_ ? "running" : (stopping_ ? "stopping" : "idle")}};
  j["indicator"] = {{"connected", indicator_->is_open()}, {"port", cfg_.indicator.port},
                    {"frame_rate_hz", frame_rate_hz()}, {"force_n", last_force_n_}, {"error", indicator_error_}};
  j["stand"] = {{"connected", stand_->is_open()}, {"port", cfg_.stand.port}, {"travel_mm", last_travel_mm_},
                {"error", stand_error_}};
  auto ws = writer_->stats();
  j["storage"] = {{"database", cfg_.database}, {"ok", !ws.failing}, {"error", ws.failing ? ws.last_error : ""},
                  {"pending", ws.pending}, {"commit_p99_ms", ws.latency.p99_ms}};
  if (trial_)
    j["trial"] = {{"id", trial_->id}, {"method", trial_->method_name}, {"phase", common::to_string(trial_->runner.phase())},
                  {"depth_mm", trial_->runner.depth_mm()}, {"force_n", last_force_n_},
                  {"force_samples", trial_->n_force}};
  if (last_trial_)
    j["last_trial"] = {{"id", last_trial_->id}, {"status", last_trial_->status}, {"reason", last_trial_->reason},
                       {"compressive_n", last_trial_->compressive_n}, {"adhesive_n", last_trial_->adhesive_n}};
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

int rigd_main(int argc, char** argv) {
  CLI::App app{"rigd: the SoilRig acquisition daemon"};
  std::string config_path;
  bool verbose = false, print_config = false;
  app.add_option("-c,--config", config_path, "TOML configuration (default: embedded defaults, see README)");
  app.add_flag("-v,--verbose", verbose, "debug logging");
  app.add_flag("--check-config", print_config, "parse the configuration, print the result and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  // Logs go to stderr (journald under systemd); stdout stays free for --check-config.
  spdlog::set_default_logger(spdlog::stderr_color_mt("rigd"));
  if (verbose) spdlog::set_level(spdlog::level::debug);
  Config cfg;
  try {
    cfg = config_path.empty() ? default_config() : load_config(config_path);
  } catch (const std::exception& e) {
    std::cerr << "rigd: configuration error: " << e.what() << "\n";
    return 2;
  }
  if (print_config) {
    std::cout << "config " << cfg.source << ": database " << cfg.database << ", socket " << cfg.socket
              << ", indicator " << cfg.indicator.port << " " << cfg.indicator.baud << " " << cfg.indicator.framing
              << " " << cfg.indicator.format << "/" << cfg.indicator.mode << ", stand " << cfg.stand.port << "\n";
    return 0;
  }
  Daemon d(std::move(cfg));
  return d.run();
}

}  // namespace rig::rigd
