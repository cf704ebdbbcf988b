// Fuzzes rigd's TOML configuration reader (control/src/config.cpp, rig::control::parse_config).
// Invariants: it either returns a configuration inside the documented ranges (every float
// finite: TOML's nan/inf literals are refused; [campaign]'s executor one of two, its
// sbatch options starting with '-') or throws a
// std::runtime_error whose message starts with the source name (the file, and the line or
// key after it). Any other exception, a crash or a sanitizer report is a finding.
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "rig/control/config.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rig::control::Config c = rig::control::parse_config(text, "fuzz.toml");
    FUZZ_CHECK(c.source == "fuzz.toml");
    FUZZ_CHECK(c.commit_interval_ms >= 10 && c.commit_interval_ms <= 250);
    FUZZ_CHECK(c.socket_mode >= 0 && c.socket_mode <= 0777);
    static const std::set<int> bauds{1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200};
    FUZZ_CHECK(bauds.count(c.indicator.baud) && bauds.count(c.stand.baud));
    FUZZ_CHECK(std::isfinite(c.safety.soft_lower_mm) && std::isfinite(c.safety.soft_upper_mm));
    FUZZ_CHECK(c.safety.soft_lower_mm < c.safety.soft_upper_mm);
    FUZZ_CHECK(c.safety.indicator_timeout_ms >= 50 && c.safety.stand_timeout_ms >= 50);
    FUZZ_CHECK(c.indicator.device_id >= 0 && c.indicator.device_id <= 99);
    FUZZ_CHECK(rig::daq::frame_format_from_string(rig::daq::to_string(c.indicator.format)) == c.indicator.format);
    FUZZ_CHECK(rig::daq::indicator_mode_from_string(rig::daq::to_string(c.indicator.mode)) == c.indicator.mode);
    FUZZ_CHECK(c.reconnect_interval_ms >= 50 && c.frame_rate_window_ms >= 200);
    // [campaign]: only the two executors, sbatch options that are options, counts in range.
    FUZZ_CHECK(!c.campaign.executor || *c.campaign.executor == "local" || *c.campaign.executor == "slurm");
    FUZZ_CHECK(!c.campaign.retries || (*c.campaign.retries >= 0 && *c.campaign.retries <= 100));
    FUZZ_CHECK(!c.campaign.time_limit_min || *c.campaign.time_limit_min >= 1);
    FUZZ_CHECK(!c.campaign.max_array_size || *c.campaign.max_array_size >= 1);
    if (c.campaign.sbatch_options)
      for (const auto& o : *c.campaign.sbatch_options) FUZZ_CHECK(!o.empty() && o[0] == '-');
  } catch (const std::runtime_error& e) {
    FUZZ_CHECK(std::string(e.what()).rfind("fuzz.toml", 0) == 0);
  }
  return 0;
}
