#include "rig/emulate/config.hpp"

#include <toml++/toml.h>

#include <functional>
#include <map>
#include <stdexcept>
#include <string>

namespace rig::emulate {

OutputMode parse_output_mode(std::string_view s) {
  if (s == "stream") return OutputMode::stream;
  if (s == "command") return OutputMode::command;
  throw std::invalid_argument("mode '" + std::string(s) + "': expected stream or command");
}
std::string_view to_string(OutputMode m) { return m == OutputMode::stream ? "stream" : "command"; }

void EmulatorConfig::validate() const {
  indicator.validate();
  validate_adc_rate(adc_rate);
  validate_baud(baud);
  if (interval_10ms < 0 || interval_10ms > 9999) throw std::invalid_argument("indicator: 'interval' must be 0-9999 (10 ms units)");
  stand.validate();
  soil.validate();
  faults.validate();
  if (duration_s < 0) throw std::invalid_argument("'duration' must be >= 0 s");
  if (indicator_absent_s < 0 || stand_absent_s < 0) throw std::invalid_argument("'absent-until' must be >= 0 s");
  if (indicator_absent_s > 0 && indicator_link.empty())
    throw std::invalid_argument("an absent indicator needs --indicator-link (the pty name is not known yet)");
  if (stand_absent_s > 0 && stand_link.empty())
    throw std::invalid_argument("an absent stand needs --stand-link (the pty name is not known yet)");
}

void EmulatorConfig::resolve_specimen() {
  const SpecimenRequest& r = specimen_request;
  if (!r.texture && !r.water_pct) return;
  if (!r.water_pct)
    throw std::invalid_argument(r.texture_from + " needs a water content too (--water PCT or [soil] water-pct)");
  if (!r.texture)
    throw std::invalid_argument(r.water_from + " needs a texture too (--texture TEXT or [soil] texture; Table 10 has: " +
                                table10_textures() + ")");
  try {
    specimen = table10_specimen(*r.texture, *r.water_pct);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(r.water_from + ": " + e.what());  // the texture was checked when it was set
  }
  if (!compressive_n_given) soil.compressive_n_at_ref = specimen->compressive_n;
  if (!adhesive_n_given) soil.adhesive_n = specimen->adhesive_n;
  // The specimen's rate terms go through Tables 10 and 11 (soil_law.hpp); an explicit
  // rate-exponent or adhesion-rate-per-decade wins.
  if (!rate_exponent_given) soil.rate_exponent = specimen_rate_exponent(*specimen);
  if (!adhesion_rate_given) soil.adhesion_rate_per_decade = specimen_adhesion_rate_per_decade(*specimen);
  if (!replicate_sd_given) soil.replicate_sd_pct = kSpecimenReplicateSdPct;
}

namespace {

using Setter = std::function<void(const toml::node&)>;

struct Where {
  std::string file;
  std::string key;
  const toml::node* node;
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error(origin() + " " + why);
  }
  // "FILE:LINE: 'section.key'"
  std::string origin() const { return file + ":" + std::to_string(node->source().begin.line) + ": '" + key + "'"; }
};

double as_double(const toml::node& n, const Where& w) {
  if (auto v = n.value<double>()) return *v;  // integers convert too
  w.fail("must be a number");
}
long long as_int(const toml::node& n, const Where& w) {
  if (auto v = n.as_integer()) return v->get();
  w.fail("must be an integer");
}
bool as_bool(const toml::node& n, const Where& w) {
  if (auto v = n.as_boolean()) return v->get();
  w.fail("must be true or false");
}
std::string as_string(const toml::node& n, const Where& w) {
  if (auto v = n.as_string()) return v->get();
  w.fail("must be a string");
}

// Each table: key -> setter. Setters may throw std::invalid_argument; rethrown with
// the file and line.
using Table = std::map<std::string, std::function<void(const toml::node&, const Where&)>>;

Table top_level(EmulatorConfig& c) {
  return {
      {"indicator-link", [&c](auto& n, auto& w) { c.indicator_link = as_string(n, w); }},
      {"stand-link", [&c](auto& n, auto& w) { c.stand_link = as_string(n, w); }},
      {"control", [&c](auto& n, auto& w) { c.control_path = as_string(n, w); }},
      {"duration", [&c](auto& n, auto& w) { c.duration_s = as_double(n, w); }},
      {"absent-until", [&c](auto& n, auto& w) { c.indicator_absent_s = c.stand_absent_s = as_double(n, w); }},
      {"seed", [&c](auto& n, auto& w) { c.seed = static_cast<std::uint64_t>(as_int(n, w)); }},
  };
}

Table indicator_table(EmulatorConfig& c) {
  auto& i = c.indicator;
  return {
      {"format", [&i](auto& n, auto& w) { i.format = parse_frame_format(as_string(n, w)); }},
      {"mode", [&c](auto& n, auto& w) { c.mode = parse_output_mode(as_string(n, w)); }},
      {"device-id", [&i](auto& n, auto& w) { i.device_id = static_cast<int>(as_int(n, w)); }},
      {"padding", [&i](auto& n, auto& w) { i.padding = parse_padding(as_string(n, w)); }},
      {"unit", [&i](auto& n, auto& w) { i.unit = parse_weight_unit(as_string(n, w)); }},
      {"resolution", [&i](auto& n, auto& w) { i.resolution = as_double(n, w); }},
      {"interval", [&c](auto& n, auto& w) { c.interval_10ms = static_cast<int>(as_int(n, w)); }},
      {"adc-rate", [&c](auto& n, auto& w) { c.adc_rate = static_cast<int>(as_int(n, w)); }},
      {"baud", [&c](auto& n, auto& w) { c.baud = static_cast<int>(as_int(n, w)); }},
      {"framing", [&c](auto& n, auto& w) { c.framing = parse_framing(as_string(n, w)); }},
      {"noise-steps", [&i](auto& n, auto& w) { i.noise_steps = as_double(n, w); }},
      {"lamp-extra", [&i](auto& n, auto& w) {
         const auto v = as_int(n, w);
         if (v < 0 || v > 0x3F) w.fail("must be 0-63 (bits 0-5 of the lamp byte)");
         i.lamp_extra_bits = static_cast<std::uint8_t>(v);
       }},
      {"overload-kgf", [&i](auto& n, auto& w) { i.overload_n = as_double(n, w) * 9.80665; }},
      {"absent-until", [&c](auto& n, auto& w) { c.indicator_absent_s = as_double(n, w); }},
  };
}

Table stand_table(EmulatorConfig& c) {
  auto& s = c.stand;
  return {
      {"speed", [&s](auto& n, auto& w) { s.programmed_speed_mm_min = as_double(n, w); }},
      {"lower-limit-mm", [&s](auto& n, auto& w) { s.lower_limit_mm = as_double(n, w); }},
      {"upper-limit-mm", [&s](auto& n, auto& w) { s.upper_limit_mm = as_double(n, w); }},
      {"absent-until", [&c](auto& n, auto& w) { c.stand_absent_s = as_double(n, w); }},
  };
}

Table soil_table(EmulatorConfig& c) {
  auto& p = c.soil;
  return {
      {"surface-mm", [&p](auto& n, auto& w) { p.surface_mm = as_double(n, w); }},
      {"compressive-n", [&c](auto& n, auto& w) {
         c.soil.compressive_n_at_ref = as_double(n, w);
         c.compressive_n_given = true;
       }},
      {"ref-depth-mm", [&p](auto& n, auto& w) { p.ref_depth_mm = as_double(n, w); }},
      {"exponent", [&p](auto& n, auto& w) { p.exponent = as_double(n, w); }},
      {"rate-exponent", [&c](auto& n, auto& w) {
         c.soil.rate_exponent = as_double(n, w);
         c.rate_exponent_given = true;
       }},
      {"unload-mm", [&p](auto& n, auto& w) { p.unload_mm = as_double(n, w); }},
      {"replicate-sd-pct", [&c](auto& n, auto& w) {
         c.soil.replicate_sd_pct = as_double(n, w);
         c.replicate_sd_given = true;
       }},
      {"adhesive-n", [&c](auto& n, auto& w) {
         c.soil.adhesive_n = as_double(n, w);
         c.adhesive_n_given = true;
       }},
      {"texture", [&c](auto& n, auto& w) {
         c.specimen_request.texture = table10_texture(as_string(n, w));
         c.specimen_request.texture_from = w.origin();
       }},
      {"water-pct", [&c](auto& n, auto& w) {
         c.specimen_request.water_pct = as_double(n, w);
         c.specimen_request.water_from = w.origin();
       }},
      {"adhesion-rise-mm", [&p](auto& n, auto& w) { p.adhesion_rise_mm = as_double(n, w); }},
      {"adhesion-rate-per-decade", [&c](auto& n, auto& w) {
         c.soil.adhesion_rate_per_decade = as_double(n, w);
         c.adhesion_rate_given = true;
       }},
  };
}

Table faults_table(EmulatorConfig& c) {
  auto& f = c.faults;
  return {
      {"garbage", [&f](auto& n, auto& w) { f.garbage_rate = as_double(n, w); }},
      {"truncate", [&f](auto& n, auto& w) { f.truncate_rate = as_double(n, w); }},
      {"drop", [&f](auto& n, auto& w) { f.drop_rate = as_double(n, w); }},
      {"burst", [&f](auto& n, auto& w) { f.burst_frames = static_cast<int>(as_int(n, w)); }},
      {"overload", [&f](auto& n, auto& w) { f.overload = as_bool(n, w); }},
      {"silence", [&f](auto& n, auto& w) { f.silence = as_bool(n, w); }},
      {"stand-mute", [&f](auto& n, auto& w) { f.stand_mute = as_bool(n, w); }},
  };
}

void apply_table(const toml::table& t, const Table& setters, const std::string& file, const std::string& prefix,
                 const std::map<std::string, Table>* sections) {
  for (const auto& [k, node] : t) {
    const std::string key(k.str());
    const Where w{file, prefix + key, &node};
    if (sections != nullptr) {
      if (auto s = sections->find(key); s != sections->end()) {
        const auto* sub = node.as_table();
        if (sub == nullptr) w.fail("must be a table ([" + key + "])");
        apply_table(*sub, s->second, file, key + ".", nullptr);
        continue;
      }
    }
    auto it = setters.find(key);
    if (it == setters.end()) w.fail("is not a known key");
    try {
      it->second(node, w);
    } catch (const std::invalid_argument& e) {
      w.fail(std::string("is invalid: ") + e.what());
    }
  }
}

}  // namespace

void apply_toml_file(const std::string& path, EmulatorConfig& cfg) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  const std::map<std::string, Table> sections{{"indicator", indicator_table(cfg)},
                                              {"stand", stand_table(cfg)},
                                              {"soil", soil_table(cfg)},
                                              {"faults", faults_table(cfg)}};
  apply_table(root, top_level(cfg), path, "", &sections);
}

}  // namespace rig::emulate
