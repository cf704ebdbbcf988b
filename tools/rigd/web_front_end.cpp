// The browser view's front end (web_front_end.hpp).
#include "web_front_end.hpp"

#include <spdlog/spdlog.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "json_line.hpp"
#include "rig/common/time.hpp"
#include "status.hpp"
#include "web_documents.hpp"

namespace rig::rigd {

using json = nlohmann::json;
namespace fs = std::filesystem;

WebFrontEnd::WebFrontEnd(boost::asio::io_context& io, const control::Config& cfg, Instruments& instruments, Storage& storage,
                         TrialSession& trials, MotionSession& motion)
    : io_(io), cfg_(cfg), instruments_(instruments), storage_(storage), trials_(trials), motion_(motion) {}

WebFrontEnd::~WebFrontEnd() = default;

fs::path WebFrontEnd::static_dir() const {
  if (!cfg_.web.static_dir.empty()) return cfg_.web.static_dir;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec).parent_path();
  const fs::path installed = exe / ".." / "share" / "soilrig" / "web";
  return fs::is_directory(installed, ec) ? installed : exe / "web";
}

WebApi WebFrontEnd::api() {
  WebApi api;
  // The record names whom the token (or the proxy) names, with the transport: rigd's own
  // uid asked nothing. No uid: the kernel names none for a browser.
  auto web_caller = [](const std::string& name) { return db::Caller{-1, name}; };
  api.status = [this] { return status_json(instruments_, storage_, trials_); };
  api.start = [this, web_caller](std::int64_t specimen, const std::string& method, const std::string& op,
                                 const std::string& caller) {
    control::StartRequest r;
    r.specimen_id = specimen;
    r.method = method;
    r.operator_name = op;
    return trials_.start(r, web_caller(caller));
  };
  api.abort = [this, web_caller](const std::string& reason, const std::string& caller) {
    return motion_.abort(control::AbortRequest{reason}, web_caller(caller));
  };
  api.specimens_and_methods = [this] { return catalogue_json(storage_.store()); };
  api.trials = [this](const std::map<std::string, std::string>& f) { return trials_json(storage_.store(), f); };
  api.trial = [this](std::int64_t id) { return trial_document(storage_.store(), id); };
  api.download = [this](std::int64_t id, const std::string& kind) { return trial_download(storage_.store(), id, kind); };
  api.calibration = [this] { return calibration_json(storage_.store()); };
  api.static_file = [dir = static_dir()](const std::string& rel) { return read_whole_file(dir / rel); };
  return api;
}

void WebFrontEnd::start() {
  for (const auto& w : control::exposure_warnings(cfg_)) spdlog::warn("exposure: {}", w);
  if (!cfg_.web.enabled) return;
  control::WebAccess access;
  access.control_tokens = cfg_.web.control_tokens;
  access.proxy_user_header = cfg_.web.proxy_user_header;
  access.allowed_hosts = cfg_.web.allowed_hosts;
  access.view_needs_token = cfg_.web.view_needs_token;
  if (!cfg_.web.token_file.empty()) {
    std::ifstream in(cfg_.web.token_file);
    if (!in) throw std::runtime_error("web: token_file " + cfg_.web.token_file + ": cannot read it");
    std::stringstream text;
    text << in.rdbuf();
    for (auto& t : control::parse_token_lines(text.str(), cfg_.web.token_file)) access.control_tokens.push_back(std::move(t));
  }
  server_ = std::make_unique<WebServer>(io_, api(), access);
  if (!cfg_.web.listen.empty()) server_->listen_tcp(cfg_.web.listen);
  if (!cfg_.web.unix_socket.empty()) server_->listen_unix(cfg_.web.unix_socket);
}

void WebFrontEnd::close() {
  if (server_) server_->close();
}

void WebFrontEnd::event(const std::string& line) {
  if (server_) server_->broadcast(line);
}

// Every force sample of the running trial goes to the live clients, batched: one message
// per kBatchNs (20 Hz), so a browser redraws at 20 Hz yet has the whole curve.
void WebFrontEnd::trial_point(const TrialPoint& p) {
  if (!server_ || server_->live_clients() == 0) return;
  if (batch_.empty()) batch_first_unix_ms_ = (common::unix_ns_now() - (common::monotonic_ns_now() - p.mono_ns)) / 1'000'000;
  batch_.push_back({p.t_s, p.depth_mm, p.force_n, p.travel_mm});
  if (p.mono_ns - batch_sent_ns_ >= kBatchNs) flush_points(p.trial_id, p.phase, p.force_samples);
}

void WebFrontEnd::trial_ending(db::Id trial_id, common::Phase phase, std::size_t force_samples) {
  flush_points(trial_id, phase, force_samples);
}

void WebFrontEnd::flush_points(db::Id trial_id, common::Phase phase, std::size_t force_samples) {
  if (!server_ || batch_.empty()) {
    batch_.clear();
    return;
  }
  json pts = json::array();
  for (const auto& p : batch_) pts.push_back({p.t_s, p.depth_mm, p.force_n, p.travel_mm});
  server_->broadcast(json_line({{"event", "points"}, {"trial_id", trial_id}, {"phase", common::to_string(phase)},
                                {"first", force_samples - batch_.size()},
                                {"first_arrival_unix_ms", batch_first_unix_ms_}, {"points", pts}}));
  batch_.clear();
  batch_sent_ns_ = common::monotonic_ns_now();
}

}  // namespace rig::rigd
