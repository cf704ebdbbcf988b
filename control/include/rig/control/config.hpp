#pragma once
// rigd's configuration: a TOML file (systemd/rigd.toml is the annotated reference).
// Every key is optional; the embedded defaults run on the emulators' links under
// $RIG_HOME (see README "Where the data lives"). Errors are exceptions that name the key
// and the line.
#include <chrono>
#include <string>
#include <vector>

#include "rig/common/units.hpp"        // kLoadCellSafeLimit_n
#include "rig/control/campaign_config.hpp"
#include "rig/control/web_access.hpp"  // ControlToken
#include "rig/daq/ci600_command.hpp"   // IndicatorMode
#include "rig/daq/ci600_frame.hpp"     // FrameFormat

namespace rig::control {

struct PortConfig {
  std::string port;            // path (/dev/ttyUSB0, a pty link) or usb:VVVV:PPPP[:SERIAL]; empty = none
  int baud = 9600;             // CI-600A menu 2203; the manual states no factory default: 9600 8N1 assumed
  std::string framing = "8N1";
};

struct IndicatorConfig : PortConfig {
  daq::FrameFormat format = daq::FrameFormat::cas22;    // "cas22" | "cas10" | "and18" (menu 2206)
  daq::IndicatorMode mode = daq::IndicatorMode::stream;  // "stream" | "command" (menu 2207)
  int device_id = 0;
  int poll_interval_ms = 10;     // command mode: RW period
  // Stream mode: read the stream every this many ms, not on every frame (daq::Indicator's
  // read_hold): a fifth of the wake-ups at 200 frames/s, each frame still stamped to its
  // arrival (daq::FrameClock). 0 reads every frame as it comes.
  int read_hold_ms = 20;
};

struct StandConfig : PortConfig {
  std::string protocol = "esm303";
  int poll_interval_ms = 20;     // travel query period: 0.17 mm between readings at 500 mm/min
};

struct SafetyConfig {
  double soft_lower_mm = -80.0;  // absolute stand travel; the emulated specimen sits at -10 mm
  double soft_upper_mm = 80.0;
  int indicator_timeout_ms = 500;
  int stand_timeout_ms = 500;
  // No zero (nor start) above this reading: 2 % of the 981 N (100 kgf) load cell (paper
  // Table 2). A clear cone reads the load cell's offset, a few indicator steps of 0.196 N.
  double zero_preload_limit_n = 0.02 * 981.0;
  // The load cell's protection, over any method's force_limit_n: a trial or a motion aborts
  // beyond the smaller of the two. 90 % of the 981 N (100 kgf) capacity, paper Table 2
  // (common::kLoadCellSafeLimit_n); a lab may set it lower, never above the capacity.
  double force_limit_n = common::kLoadCellSafeLimit_n;
};

// The browser view (rigd's web_server.hpp). Off unless enabled; TCP on loopback only by default.
struct WebConfig {
  bool enabled = false;
  std::string listen = "127.0.0.1:8080";  // HOST:PORT; "" = no TCP listener
  std::string unix_socket;                // [web] unix: for a reverse proxy; "" = none
  std::string static_dir;                 // pages and uPlot; default: beside the rigd binary
  std::vector<ControlToken> control_tokens;  // web_access.hpp: a token and its user
  std::string token_file;                 // "USER TOKEN" (or "TOKEN") a line, readable by the soilrig group
  std::string proxy_user_header;          // on the Unix socket only: the proxy's header naming the user
  // More names than localhost and the listen address that a TCP request's Host header may
  // carry (the DNS-rebinding guard, web_access.hpp host_allowed): "rig.lab.example".
  std::vector<std::string> allowed_hosts;
  // Viewing (status, trials, the raw CSVs, the live stream) needs a token as control does;
  // false: open to whoever reaches the listener (on loopback: every local user).
  bool view_needs_token = false;
};

struct Config {
  std::string source = "<embedded defaults>";
  std::string database;          // default: $RIG_HOME/soilrig.db
  std::string recovery_dir;      // default: $RIG_HOME/recovery
  int commit_interval_ms = 100;  // <= 250 ms: at most a quarter second of samples lost in a crash
  // A running trial is aborted ("storage: no commit for X s") when records have waited this
  // long without a commit: a writer blocked in SQLite (another connection holding the write
  // lock, a hung disk) reports no error until SQLite's 5 s busy timeout, or never.
  int commit_stall_ms = 2000;
  std::string socket;            // default: $RIG_HOME/rigd.sock
  int socket_mode = 0660;        // who may control the rig: the socket's owner and group
  std::string socket_group;      // optional group name for the socket
  IndicatorConfig indicator;
  StandConfig stand;
  SafetyConfig safety;
  int reconnect_interval_ms = 1000;
  int frame_rate_window_ms = 1000;
  WebConfig web;
  CampaignConfig campaign;       // for `rig` only (campaign_config.hpp)
};

Config default_config();
Config load_config(const std::string& path);   // throws std::runtime_error("FILE:LINE: key 'x': ...")
Config parse_config(const std::string& toml_text, const std::string& source_name);
// What the configuration opens wider than the lab likely means, one sentence each, for
// rigd to log as warnings at start-up: [control] socket_mode with any bit for others (any
// local user could move the stand), and [web] listen off loopback with tokens configured
// (rigd speaks plain HTTP: the tokens cross the network in clear).
std::vector<std::string> exposure_warnings(const Config& c);

}  // namespace rig::control
