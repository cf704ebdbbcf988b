// rig-emulate: a CAS CI-600A weighing indicator and a Mark-10 ESM303-style stand on two
// pseudo-terminals, over one physical model (the stand moves the cone, the soil law
// gives the force). `rig-emulate --help` lists the flags; see tools/emulate/README.md.
#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstring>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

#include "cli_docs.hpp"
#include "emulator.hpp"
#include "rig/common/build_info.hpp"
#include "rig/emulate/config.hpp"

namespace {

using rig::emulate::EmulatorConfig;

// --config is applied before the other flags so that the flags override the file.
std::string find_config_arg(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" && i + 1 < argc) return argv[i + 1];
    if (a.rfind("--config=", 0) == 0) return a.substr(9);
  }
  return {};
}

// A flat list of option registrations (~85 lines): one place to read every flag; splitting
// it would only scatter the command line's reference.
void add_options(CLI::App& app, EmulatorConfig& c, std::string& config_path, std::string& log_level) {
  auto& ind = c.indicator;
  app.add_option("--config", config_path, "TOML file with the settings (flags override it)");
  app.add_option("--indicator-link", c.indicator_link, "symlink to create to the indicator's pty");
  app.add_option("--stand-link", c.stand_link, "symlink to create to the stand's pty");
  app.add_option("--control", c.control_path, "control socket path (default /tmp/rig-emulate-<pid>.sock)");
  app.add_option("--duration", c.duration_s, "exit after this many seconds (0 = until SIGINT/SIGTERM)");
  app.add_option("--seed", c.seed, "seed of the noise and fault random generators");
  app.add_option_function<double>("--absent-until", [&c](double s) { c.indicator_absent_s = c.stand_absent_s = s; },
                                  "both ports appear only this many seconds after start");
  app.add_option("--indicator-absent-until", c.indicator_absent_s, "the indicator's port appears after this many s");
  app.add_option("--stand-absent-until", c.stand_absent_s, "the stand's port appears after this many s");
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error|off (logs go to stderr; the last one given wins)")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast)
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));

  // Indicator (CI-600A menus in brackets).
  app.add_option_function<std::string>("--format", [&ind](const std::string& s) { ind.format = rig::emulate::parse_frame_format(s); },
                                       "frame format cas22|cas10|and18 [2206]");
  app.add_option_function<std::string>("--mode", [&c](const std::string& s) { c.mode = rig::emulate::parse_output_mode(s); },
                                       "output mode stream|command (command type 1) [2207]");
  app.add_option("--device-id", ind.device_id, "device id 0-99 (binary byte in the 22-byte frame, dd in commands)");
  app.add_option_function<std::string>("--padding", [&ind](const std::string& s) { ind.padding = rig::emulate::parse_padding(s); },
                                       "weight padding space|zero");
  app.add_option_function<std::string>("--unit", [&ind](const std::string& s) { ind.unit = rig::emulate::parse_weight_unit(s); },
                                       "unit kg|g|lb|t");
  app.add_option("--resolution", ind.resolution, "display division in the unit (default 0.02 kg = 20 gf)");
  app.add_option("--interval", c.interval_10ms, "transmit interval in 10 ms, 0 = as fast as the A/D [2202]");
  app.add_option("--adc-rate", c.adc_rate, "A/D readings per second: 10|15|40|100|200 [2102]");
  app.add_option("--baud", c.baud, "line rate emulated on the pty, 1200-115200 [2203]");
  app.add_flag("--line-check", c.line_check, "a reader at another --baud than this gets garbage, and is not heard");
  app.add_option_function<std::string>("--framing", [&c](const std::string& s) { c.framing = rig::emulate::parse_framing(s); },
                                       "8N1|7E1|7O1|7O2|8E1|8O1 (sets bits per character) [2204]");
  app.add_option("--noise-steps", ind.noise_steps, "load-cell noise SD in divisions (default 0.5)");
  app.add_option_function<int>("--lamp-extra", [&ind](int v) {
        if (v < 0 || v > 0x3F) throw CLI::ValidationError("--lamp-extra", "must be 0-63");
        ind.lamp_extra_bits = static_cast<std::uint8_t>(v);
      }, "extra lamp-byte bits (default 4: bit2, as in the real capture 0xC5)");
  app.add_option_function<double>("--overload-kgf", [&ind](double v) { ind.overload_n = v * 9.80665; },
                                  "overload threshold in kgf (default 150)");
  // Stand.
  app.add_option("--stand-speed", c.stand.programmed_speed_mm_min, "the stand's programmed speed, mm/min (default 100)");
  app.add_option("--lower-limit-mm", c.stand.lower_limit_mm, "lower soft travel limit, mm (default -100)");
  app.add_option("--upper-limit-mm", c.stand.upper_limit_mm, "upper soft travel limit, mm (default 100)");
  // Soil law (soil_law.hpp) and the specimen it stands for (soil_specimen.hpp).
  app.add_option_function<std::string>("--texture", [&c](const std::string& s) {
        try {
          c.specimen_request.texture = rig::emulate::table10_texture(s);
        } catch (const std::invalid_argument& e) {
          throw CLI::ValidationError("--texture", e.what());
        }
        c.specimen_request.texture_from = "--texture";
      }, "specimen texture, as in the paper's Table 10 (" + rig::emulate::table10_textures() +
         "; case-insensitive); needs --water");
  app.add_option_function<double>("--water", [&c](double v) {
        c.specimen_request.water_pct = v;
        c.specimen_request.water_from = "--water";
      }, "specimen water content, % (10-25; linear between the tables' 10, 15, 20, 25 %); needs --texture. "
         "Sets --compressive-n and --adhesive-n from Table 10 (500 mm/min) and --rate-exponent and "
         "--adhesion-rate-per-decade so that 50 mm/min gives Table 11");
  app.add_option("--surface-mm", c.soil.surface_mm, "travel at which the tip touches the soil (default -10)");
  app.add_option_function<double>("--compressive-n", [&c](double v) {
        c.soil.compressive_n_at_ref = v;
        c.compressive_n_given = true;
      }, "loading force at the reference depth and 500 mm/min, N (default 60, or the specimen's Table 10 "
         "value; given, it overrides the specimen's)");
  app.add_option("--ref-depth-mm", c.soil.ref_depth_mm, "reference depth, mm (default 30)");
  app.add_option("--exponent", c.soil.exponent, "loading exponent (default 1.2)");
  app.add_option_function<double>("--rate-exponent", [&c](double v) {
        c.soil.rate_exponent = v;
        c.rate_exponent_given = true;
      }, "compressive force x (speed / 500 mm/min)^this (default with a specimen ln(F500/F50)/ln 10 of its "
         "Tables 10 and 11 peaks, 0.08-0.42; 0 without one; 0 = no rate dependence)");
  app.add_option("--unload-mm", c.soil.unload_mm, "elastic unloading travel, mm (default 0.3)");
  app.add_option_function<double>("--adhesive-n", [&c](double v) {
        c.soil.adhesive_n = v;
        c.adhesive_n_given = true;
      }, "peak adhesive (tensile) force at 500 mm/min, N (default 1.5, or the specimen's Table 10 value; "
         "given, it overrides the specimen's)");
  app.add_option_function<double>("--adhesion-rate-per-decade", [&c](double v) {
        c.soil.adhesion_rate_per_decade = v;
        c.adhesion_rate_given = true;
      }, "adhesion x (1 + this x log10(speed / 500 mm/min)), -1 to 1 (default with a specimen "
         "(A500 - A50) / A500 of its Tables 10 and 11 peaks; 0 without one; 0 = speed-independent)");
  app.add_option("--adhesion-rise-mm", c.soil.adhesion_rise_mm, "travel over which the tension builds, mm (default 1.0)");
  app.add_option_function<double>("--replicate-sd-pct", [&c](double v) {
        c.soil.replicate_sd_pct = v;
        c.replicate_sd_given = true;
      }, "SD of each penetration's peaks, % (replicate scatter, drawn from --seed; default 5 with a specimen, "
         "0 without)");
  // Faults at start-up (also at run time through the control socket).
  app.add_option("--garbage", c.faults.garbage_rate, "probability per frame of random bytes before it");
  app.add_option("--truncate", c.faults.truncate_rate, "probability per frame of cutting it short");
  app.add_option("--drop", c.faults.drop_rate, "probability per frame of not sending it");
  app.add_option("--burst", c.faults.burst_frames, "the first transmission to a reader sends this many frames back to back");
  app.add_flag("--overload", c.faults.overload, "send OL frames");
  app.add_flag("--silence", c.faults.silence, "the indicator sends and answers nothing");
  app.add_flag("--stand-mute", c.faults.stand_mute, "the stand ignores commands and answers nothing");
}

}  // namespace

int main(int argc, char** argv) {
  auto logger = spdlog::stderr_color_mt("rig-emulate");
  spdlog::set_default_logger(logger);
  EmulatorConfig cfg;
  std::string config_path, log_level = "info";
  CLI::App app{"rig-emulate: CAS CI-600A indicator and Mark-10 ESM303 stand emulators on pseudo-terminals"};
  try {
    if (const std::string file = find_config_arg(argc, argv); !file.empty()) rig::emulate::apply_toml_file(file, cfg);
    add_options(app, cfg, config_path, log_level);
    rig::cli_docs::add_doc_options(app, {"rig-emulate", std::string(rig::common::version()), {"rig", "rigd"}});
    app.parse(argc, argv);
    cfg.resolve_specimen();
    cfg.validate();
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "rig-emulate: error: " << e.what() << "\n";
    return 2;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  try {
    rig::emulate::Emulator emulator(std::move(cfg));
    return emulator.run();
  } catch (const std::exception& e) {
    std::cerr << "rig-emulate: error: " << e.what() << "\n";
    return 1;
  }
}
