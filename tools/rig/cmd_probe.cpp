// rig probe [PORT...]: which instrument answers on each port, and at which settings
// (rig::daq::probe_port: the ESM303 status query and the CI-600A read command at each rate,
// never a motion command). Prints a table, then the [indicator] and [stand] sections of
// rigd's TOML that match; --json the same for machines; --write FILE puts the sections
// into rigd's configuration file (a copy of the old one kept as FILE.bak-<UTC time>).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "command_registry.hpp"
#include "rig/control/config.hpp"  // rigd's parser: the written file must load in rigd
#include "field_text.hpp"
#include "probe_config_text.hpp"
#include "rig/daq/errors.hpp"
#include "rig/daq/probe.hpp"
#include "rig/daq/serial_port.hpp"

namespace {

namespace daq = rig::daq;
using rig::cli::TomlKeys;

struct ProbeArgs {
  std::vector<std::string> ports;
  bool json = false;
  std::string write;
  int device_id = 0;
  int window_ms = 200;
};

struct Probed {
  std::string name;  // what goes into the configuration: the by-id link when there is one
  daq::ProbeResult result;
};

std::string trimmed(const std::string& s) {
  const auto a = s.find_first_not_of(' ');
  return a == std::string::npos ? std::string() : s.substr(a);
}

std::string settings_text(const daq::ProbeResult& r) {
  if (r.indicator) {
    const auto& i = *r.indicator;
    std::string s = std::to_string(i.baud) + " " + i.framing + " " + std::string(daq::to_string(i.format)) + " " +
                    std::string(daq::to_string(i.mode));
    if (i.mode == daq::IndicatorMode::command) s += " id " + std::to_string(i.device_id);
    if (i.sample) s += ", reads " + rig::cli::shown(trimmed(i.sample->weight_text)) + " " + std::string(daq::unit_name(i.sample->unit));
    else s += ", no frame for id " + std::to_string(i.device_id);
    return s;
  }
  if (r.stand) return std::to_string(r.stand->baud) + " " + r.stand->framing + " " + rig::cli::shown(r.stand->identity);
  if (r.error) return rig::cli::shown(r.error->message);
  std::string s = "tried";
  for (const auto& t : r.tried) s += " " + std::to_string(t.baud);
  return s + " 8N1";
}

std::string answer_text(const daq::ProbeResult& r) {
  if (r.outcome != daq::ProbeOutcome::error) return std::string(daq::to_string(r.outcome));
  return r.error && r.error->code == daq::make_error_code(daq::errc::port_busy) ? "busy" : "cannot open";
}

void print_table(const std::vector<Probed>& probed) {
  using Row = std::array<std::string, 4>;
  std::vector<Row> rows{{"PORT", "ANSWER", "SETTINGS", "TIME"}};
  for (const auto& p : probed)
    rows.push_back({rig::cli::shown(p.result.port), answer_text(p.result), settings_text(p.result),
                    std::to_string(p.result.took.count()) + " ms"});
  rig::cli::print_columns(std::cout, rows);
}

// The keys of rigd's [indicator] and [stand] (rig/control/config.hpp) for what was found.
TomlKeys indicator_keys(const Probed& p) {
  const auto& i = *p.result.indicator;
  return {{"port", rig::cli::toml_string(p.name)},
          {"baud", std::to_string(i.baud)},
          {"framing", rig::cli::toml_string(i.framing)},
          {"format", rig::cli::toml_string(std::string(daq::to_string(i.format)))},
          {"mode", rig::cli::toml_string(std::string(daq::to_string(i.mode)))},
          {"device_id", std::to_string(i.device_id)}};
}
TomlKeys stand_keys(const Probed& p) {
  const auto& s = *p.result.stand;
  return {{"port", rig::cli::toml_string(p.name)},
          {"baud", std::to_string(s.baud)},
          {"framing", rig::cli::toml_string(s.framing)},
          {"protocol", rig::cli::toml_string(s.protocol)}};
}

// The first port of each kind (an indicator with no frame for our ID is not enough).
struct Found {
  const Probed* indicator = nullptr;
  const Probed* stand = nullptr;
};
Found first_found(const std::vector<Probed>& probed) {
  Found f;
  for (const auto& p : probed) {
    if (!f.indicator && p.result.indicator && p.result.indicator->sample) f.indicator = &p;
    if (!f.stand && p.result.stand) f.stand = &p;
  }
  return f;
}

void print_sections(const Found& f) {
  std::cout << "\n";
  if (f.indicator) std::cout << rig::cli::render_section("indicator", indicator_keys(*f.indicator));
  else std::cout << "# [indicator]: no port answered as a CI-600A\n";
  std::cout << "\n";
  if (f.stand) std::cout << rig::cli::render_section("stand", stand_keys(*f.stand));
  else std::cout << "# [stand]: no port answered as an ESM303 stand\n";
}

nlohmann::json to_json(const Probed& p) {
  const auto& r = p.result;
  nlohmann::json j{{"port", r.port}, {"config_port", p.name}, {"answer", answer_text(r)}, {"took_ms", r.took.count()}};
  if (r.indicator) {
    const auto& i = *r.indicator;
    j["indicator"] = {{"baud", i.baud}, {"framing", i.framing}, {"format", std::string(daq::to_string(i.format))},
                      {"mode", std::string(daq::to_string(i.mode))}, {"device_id", i.device_id}};
    if (i.sample)
      j["indicator"]["sample"] = nlohmann::json{{"weight_text", i.sample->weight_text},
                                                {"unit", std::string(daq::unit_name(i.sample->unit))},
                                                {"force_n", i.sample->force_n},
                                                {"stable", i.sample->stable()}};
  }
  if (r.stand)
    j["stand"] = {{"baud", r.stand->baud}, {"framing", r.stand->framing}, {"protocol", r.stand->protocol},
                  {"identity", r.stand->identity}};
  if (r.error) j["error"] = r.error->message;
  j["tried"] = nlohmann::json::array();
  for (const auto& t : r.tried)
    j["tried"].push_back({{"baud", t.baud}, {"bytes", t.bytes}, {"seen", t.seen}, {"took_ms", t.took.count()}});
  return j;
}

void print_json(const std::vector<Probed>& probed, const Found& f) {
  nlohmann::json out{{"ports", nlohmann::json::array()}};
  for (const auto& p : probed) out["ports"].push_back(to_json(p));
  std::string sections;
  if (f.indicator) sections += rig::cli::render_section("indicator", indicator_keys(*f.indicator));
  if (f.stand) sections += (sections.empty() ? "" : "\n") + rig::cli::render_section("stand", stand_keys(*f.stand));
  out["toml"] = sections;
  std::cout << out.dump(2) << "\n";
}

std::string utc_stamp() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y%m%dT%H%M%SZ", &tm);
  return b;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("probe: cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The sections into FILE: the old file copied to FILE.bak-<UTC>, the new text checked with
// rigd's own parser before it replaces FILE (through a temporary file and a rename).
void write_config(const std::string& file, const Found& f) {
  namespace fs = std::filesystem;
  if (!f.indicator || !f.stand)
    throw std::runtime_error(std::string("probe: --write refused: no ") + (f.indicator ? "stand" : "indicator") +
                             " was identified, so its section would be a guess; " + file + " is unchanged");
  const bool existed = fs::exists(file);
  std::string text = existed ? read_text(file) : std::string();
  text = rig::cli::splice_section(text, "indicator", indicator_keys(*f.indicator));
  text = rig::cli::splice_section(text, "stand", stand_keys(*f.stand));
  const auto cfg = rig::control::parse_config(text, file);  // throws naming the key and line
  if (cfg.indicator.port != f.indicator->name || cfg.stand.port != f.stand->name)
    throw std::runtime_error("probe: " + file + " has another [indicator] or [stand] table rigd would read; not written");
  std::string backup;
  if (existed) {
    backup = file + ".bak-" + utc_stamp();
    fs::copy_file(file, backup, fs::copy_options::none);  // throws if the backup exists
  }
  const std::string tmp = file + ".tmp-probe";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.flush()) throw std::runtime_error("probe: cannot write " + tmp);
  }
  if (existed) fs::permissions(tmp, fs::status(file).permissions());
  fs::rename(tmp, file);
  std::cerr << "rig: probe: wrote [indicator] and [stand] into " << file
            << (backup.empty() ? std::string(" (new file)") : " (the old file is " + backup + ")") << "\n";
}

std::vector<Probed> probe_all(const ProbeArgs& a) {
  std::vector<std::string> ports = a.ports;
  if (ports.empty())
    for (const auto& p : daq::list_ports()) ports.push_back(p.path);
  daq::ProbeOptions o;
  o.device_id = a.device_id;
  o.base_window = std::chrono::milliseconds(a.window_ms);
  std::vector<Probed> probed;
  for (const auto& port : ports) {
    std::string name = port;
    if (port.rfind("/dev/tty", 0) == 0)
      if (std::string alias = daq::serial_alias(port); !alias.empty()) name = alias;
    probed.push_back({name, daq::probe_port(port, o)});
  }
  return probed;
}

void add_probe_commands(CLI::App& app, rig::cli::GlobalOptions&) {
  static ProbeArgs a;
  auto* cmd = app.add_subcommand("probe", "Find the indicator and the stand: which instrument answers on each port, at which settings");
  cmd->add_option("ports", a.ports, "ports to probe (default: those `rig ports` lists; a port rigd holds is reported busy)");
  cmd->add_flag("--json", a.json, "print JSON: every port's result and the TOML sections");
  cmd->add_option("--write", a.write, "put the [indicator] and [stand] sections into this rigd configuration file (old file kept as FILE.bak-<UTC time>)");
  cmd->add_option("--device-id", a.device_id, "the indicator's device ID for the read command, menu 2207 (default 0)")->check(CLI::Range(0, 99));
  cmd->add_option("--window-ms", a.window_ms, "wait per rate beyond a reply's line time (default 200)")->check(CLI::Range(50, 5000));
  cmd->callback([] {
    const auto probed = probe_all(a);
    const Found f = first_found(probed);
    if (a.json) print_json(probed, f);
    else if (probed.empty()) std::cout << "no serial ports found (name pseudo-terminals such as rig-emulate's: rig probe PATH...)\n";
    else {
      print_table(probed);
      print_sections(f);
    }
    if (!a.write.empty()) write_config(a.write, f);
    if (!f.indicator && !f.stand) throw std::runtime_error("probe: no instrument answered");
  });
}

const bool registered = rig::cli::register_group("probe", &add_probe_commands);

}  // namespace
