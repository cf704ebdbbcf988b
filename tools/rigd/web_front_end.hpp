#pragma once
// The browser view's front end ([web] enabled): the server (web_server.hpp) and its WebApi
// (web_routes.hpp), whose calls go to the objects that carry them out: status
// (status.hpp), start (TrialSession), abort (MotionSession, as the control socket's), the
// documents from the database (web_documents.hpp), the pages from the static folder. It
// hands the sessions' events to the live clients (/ws), and every force sample of a trial
// in 20 Hz batches (`points`).
#include <utility>  // before Asio: Boost 1.74 awaitable.hpp uses std::exchange without it
#include <boost/asio/io_context.hpp>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "rig/control/config.hpp"
#include "events.hpp"
#include "instruments.hpp"
#include "motion_session.hpp"
#include "storage.hpp"
#include "trial_session.hpp"
#include "web_server.hpp"

namespace rig::rigd {

class WebFrontEnd final : public EventListener {
 public:
  WebFrontEnd(boost::asio::io_context& io, const control::Config& cfg, Instruments& instruments, Storage& storage,
              TrialSession& trials, MotionSession& motion);
  ~WebFrontEnd() override;
  // After the control socket is up: logs the exposure warnings ([control] and [web]), then
  // with [web] enabled listens (throws on failure: a token file that cannot be read, an
  // address in use).
  void start();
  void close();
  // What the routes call (web_routes.hpp); the server's, and the tests'.
  WebApi api();

  void event(const std::string& line) override;
  bool wants_live() const override { return server_ && server_->live_clients() > 0; }
  void trial_point(const TrialPoint& p) override;
  void trial_ending(db::Id trial_id, common::Phase phase, std::size_t force_samples) override;

 private:
  std::filesystem::path static_dir() const;
  void flush_points(db::Id trial_id, common::Phase phase, std::size_t force_samples);

  boost::asio::io_context& io_;
  const control::Config& cfg_;
  Instruments& instruments_;
  Storage& storage_;
  TrialSession& trials_;
  MotionSession& motion_;
  std::unique_ptr<WebServer> server_;
  struct WebPoint {
    double t_s, depth_mm, force_n, travel_mm;
  };
  static constexpr std::int64_t kBatchNs = 50'000'000;
  std::vector<WebPoint> batch_;
  std::int64_t batch_sent_ns_ = 0;
  std::int64_t batch_first_unix_ms_ = 0;  // when the batch's oldest point arrived (the browser's latency)
};

}  // namespace rig::rigd
