// The browser view's reach into the daemon (web_routes.hpp's WebApi): status and
// start/abort through the control socket's own handlers (the same checks and refusals),
// the trial list, a trial's curves and downloads from the database (db/export for the
// CSVs, report/svg_plot for the SVG), the live points batched for the WebSocket.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "daemon.hpp"
#include "json_line.hpp"
#include "rig/common/alignment.hpp"
#include "rig/common/time.hpp"
#include "rig/db/export.hpp"
#include "rig/report/svg_plot.hpp"

namespace rig::rigd {

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::optional<std::string> read_file(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return std::nullopt;
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every 4th point of a long curve at most 4000 points: the browser draws it whole.
json curve_json(const common::Curve& c) {
  const std::size_t step = std::max<std::size_t>(1, c.size() / 4000);
  json t = json::array(), d = json::array(), f = json::array();
  for (std::size_t i = 0; i < c.size(); i += step) {
    t.push_back(c[i].t_s);
    d.push_back(c[i].displacement_mm);
    f.push_back(c[i].force_n);
  }
  return {{"t_s", t}, {"displacement_mm", d}, {"force_n", f}};
}

json trial_summary(const db::TrialRecord& t) {
  return {{"id", t.id}, {"specimen_id", t.specimen_id}, {"specimen", t.specimen_label}, {"texture", t.texture},
          {"water_content_pct", t.water_content_pct}, {"method", t.method_name}, {"method_version", t.method_version},
          {"status", db::to_string(t.status)}, {"abort_reason", t.abort_reason}, {"started_at", t.started_at},
          {"ended_at", t.ended_at}, {"operator", t.operator_name}, {"excluded", t.exclusion.has_value()}};
}

}  // namespace

fs::path Daemon::web_static_dir() const {
  if (!cfg_.web.static_dir.empty()) return cfg_.web.static_dir;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec).parent_path();
  const fs::path installed = exe / ".." / "share" / "soilrig" / "web";
  return fs::is_directory(installed, ec) ? installed : exe / "web";
}

WebApi Daemon::make_web_api() {
  WebApi api;
  // The record names whom the token (or the proxy) names, with the transport: rigd's own
  // uid asked nothing. No uid: the kernel names none for a browser.
  auto web_caller = [](const std::string& name) { return db::Caller{-1, name}; };
  api.status = [this] { return status_json(); };
  api.start = [this, web_caller](std::int64_t specimen, const std::string& method, const std::string& op,
                                 const std::string& caller) {
    StartRequest r;
    r.specimen_id = specimen;
    r.method = method;
    r.operator_name = op;
    return start_trial(r, web_caller(caller));
  };
  api.abort = [this, web_caller](const std::string& reason, const std::string& caller) {
    return abort_trial(AbortRequest{reason}, web_caller(caller));
  };
  api.specimens_and_methods = [this] {
    json specs = json::array(), methods = json::array();
    for (const auto& s : store_->list_specimens())
      if (!s.superseded_by_id)
        specs.push_back({{"id", s.id}, {"label", s.specimen.label}, {"texture", s.specimen.texture},
                         {"water_content_pct", s.specimen.water_content_pct}});
    for (const auto& m : common::builtin_methods()) methods.push_back(m.name);
    for (const auto& m : store_->list_methods())
      if (std::find(methods.begin(), methods.end(), m.method.name) == methods.end()) methods.push_back(m.method.name);
    return json_line({{"ok", true}, {"specimens", specs}, {"methods", methods}});
  };
  api.trials = [this](const std::map<std::string, std::string>& f) {
    json out = json::array();
    auto want = [&f](const char* k, const std::string& v) {
      auto it = f.find(k);
      return it == f.end() || it->second.empty() || it->second == v;
    };
    for (const auto& t : store_->list_trials()) {
      std::ostringstream w;
      w << t.water_content_pct;
      if (want("texture", t.texture) && want("method", t.method_name) && want("water", w.str()))
        out.push_back(trial_summary(t));
    }
    return json_line({{"ok", true}, {"trials", out}});
  };
  api.trial = [this](std::int64_t id) { return trial_document(id); };
  api.download = [this](std::int64_t id, const std::string& kind) { return trial_download(id, kind); };
  api.calibration = [this] {
    json list = json::array();
    json active;
    for (const auto& c : store_->list_calibrations()) {
      list.push_back({{"name", c.name}, {"created_at", c.created_at}, {"active", c.active}});
      if (c.active) active = {{"name", c.name}, {"payload", json::parse(c.payload_json, nullptr, false)}};
    }
    return json_line({{"ok", true}, {"active", active}, {"calibrations", list}});
  };
  api.static_file = [dir = web_static_dir()](const std::string& rel) { return read_file(dir / rel); };
  return api;
}

// A trial's page: its record, results, curve, the curves of its replicates (same
// condition, db::Store::replicate_series) and of the twin's replays of it.
std::optional<std::string> Daemon::trial_document(std::int64_t id) {
  const auto t = store_->trial(id);
  if (!t) return std::nullopt;
  json j{{"ok", true}, {"trial", trial_summary(*t)}};
  if (t->status != db::TrialStatus::running) {
    const auto res = store_->results_or_compute(id);
    j["results"] = {{"compressive_n", res.has_penetration ? json(res.compressive_n) : json()},
                    {"adhesive_n", res.has_extraction ? json(res.adhesive_n) : json()},
                    {"n_samples", res.n_samples}};
  }
  j["curve"] = curve_json(common::align(store_->load_raw(id)));
  json reps = json::array();
  for (const auto& s : store_->replicate_series()) {
    if (std::find(s.trial_ids.begin(), s.trial_ids.end(), id) == s.trial_ids.end()) continue;
    for (db::Id other : s.trial_ids)
      if (other != id) reps.push_back({{"id", other}, {"curve", curve_json(common::align(store_->load_raw(other)))}});
  }
  j["replicates"] = reps;
  json twins = json::array();
  for (const auto& run : store_->list_simulation_runs(id)) {
    auto full = store_->simulation_run(run.id, true);
    if (full) twins.push_back({{"id", run.id}, {"seed", run.seed}, {"curve", curve_json(full->curve)}});
  }
  j["twin_runs"] = twins;
  return json_line(j);
}

std::optional<std::string> Daemon::trial_download(std::int64_t id, const std::string& kind) {
  if (!store_->trial(id)) return std::nullopt;
  if (kind == "svg") {
    report::Plot p;
    p.title = "Trial " + std::to_string(id);
    p.x = {"Displacement", "mm", {}, {}};
    p.y = {"Force", "N", {}, {}};
    p.zero_line = true;
    report::Series s;
    for (const auto& c : common::align(store_->load_raw(id))) {
      s.x.push_back(c.displacement_mm);
      s.y.push_back(c.force_n);
    }
    p.series.push_back(s);
    return report::render_svg(p);
  }
  // db::export_trial_csv writes files (fsync'ed, audited): into a private temporary
  // directory, read back, removed.
  std::error_code ec;
  const fs::path dir = fs::temp_directory_path() / ("rigd-web-" + std::to_string(getpid()) + "-" + std::to_string(id));
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  const auto paths = db::export_trial_csv(*store_, id, (dir / "trial.csv").string());
  auto body = read_file(kind == "csv" ? paths.data_csv : paths.meta_csv);
  fs::remove_all(dir, ec);
  return body;
}

// Every force sample of the running trial goes to the live clients, batched: one message
// per kWebBatchNs (20 Hz), so a browser redraws at 20 Hz yet has the whole curve.
void Daemon::web_point(std::int64_t mono_ns, double force_n) {
  if (!web_ || web_->live_clients() == 0 || !trial_) return;
  auto& t = *trial_;
  if (web_batch_.empty())
    web_batch_first_unix_ms_ = (common::unix_ns_now() - (common::monotonic_ns_now() - mono_ns)) / 1'000'000;
  web_batch_.push_back({(mono_ns - t.started_mono_ns) * 1e-9, t.runner.depth_mm(), force_n, last_travel_mm_});
  if (mono_ns - web_batch_sent_ns_ >= kWebBatchNs) flush_web_points();
}

void Daemon::flush_web_points() {
  if (!web_ || web_batch_.empty() || !trial_) {
    web_batch_.clear();
    return;
  }
  json pts = json::array();
  for (const auto& p : web_batch_) pts.push_back({p.t_s, p.depth_mm, p.force_n, p.travel_mm});
  web_->broadcast(json_line({{"event", "points"}, {"trial_id", trial_->id}, {"phase", common::to_string(trial_->runner.phase())},
                             {"first", trial_->n_force - web_batch_.size()},
                             {"first_arrival_unix_ms", web_batch_first_unix_ms_}, {"points", pts}}));
  web_batch_.clear();
  web_batch_sent_ns_ = common::monotonic_ns_now();
}

void Daemon::publish(const std::string& event_line) {
  control_.broadcast(event_line);
  if (web_) web_->broadcast(event_line);
}

// After the control socket is up: the exposure warnings of both ([control] and [web]) are
// logged here, once, before the web starts.
void Daemon::start_web() {
  for (const auto& w : exposure_warnings(cfg_)) spdlog::warn("exposure: {}", w);
  if (!cfg_.web.enabled) return;
  WebAccess access;
  access.control_tokens = cfg_.web.control_tokens;
  access.proxy_user_header = cfg_.web.proxy_user_header;
  access.allowed_hosts = cfg_.web.allowed_hosts;
  access.view_needs_token = cfg_.web.view_needs_token;
  if (!cfg_.web.token_file.empty()) {
    std::ifstream in(cfg_.web.token_file);
    if (!in) throw std::runtime_error("web: token_file " + cfg_.web.token_file + ": cannot read it");
    std::stringstream text;
    text << in.rdbuf();
    for (auto& t : parse_token_lines(text.str(), cfg_.web.token_file)) access.control_tokens.push_back(std::move(t));
  }
  web_ = std::make_unique<WebServer>(io_, make_web_api(), access);
  if (!cfg_.web.listen.empty()) web_->listen_tcp(cfg_.web.listen);
  if (!cfg_.web.unix_socket.empty()) web_->listen_unix(cfg_.web.unix_socket);
}

}  // namespace rig::rigd
