// TwinParams: named sets (paper Tables 6 and 7), validation, JSON/TOML (de)serialisation.
#include "rig/sim/params.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <toml++/toml.h>

#include "rig/sim/contact_laws.hpp"

namespace rig::sim {

using json = nlohmann::ordered_json;

std::string_view to_string(NormalModel m) {
  return m == NormalModel::eepa ? "eepa" : "hertz_mindlin";
}
std::string_view to_string(RollingModel m) {
  return m == RollingModel::elastic_plastic ? "elastic_plastic" : "constant_torque";
}
std::string_view to_string(DampingMode m) {
  return m == DampingMode::total ? "total" : "viscous_only";
}

double rayleigh_time_step_s(double radius_m, double density_kg_m3, double shear_modulus_pa,
                            double poisson) {
  return std::numbers::pi * radius_m * std::sqrt(density_kg_m3 / shear_modulus_pa) /
         (0.1631 * poisson + 0.8766);
}

std::string_view to_string(RateLaw l) {
  return l == RateLaw::compressive_resistance ? "compressive_resistance" : "soil_stiffness";
}

double RateParams::factor(double speed_mm_min, double cone_diameter_mm) const {
  if (exponent == 0.0) return 1.0;
  const double strain_rate_per_s = speed_mm_min / 60.0 / cone_diameter_mm;
  return std::pow(strain_rate_per_s / reference_strain_rate_per_s, exponent);
}

namespace {

// ---- a tiny reflection: each struct lists its fields once, for both directions.
struct Writer {
  json& j;
  template <class T> void operator()(const char* k, T& v) { j[k] = v; }
  void operator()(const char* k, NormalModel& v) { j[k] = std::string(to_string(v)); }
  void operator()(const char* k, DampingMode& v) { j[k] = std::string(to_string(v)); }
  void operator()(const char* k, RollingModel& v) { j[k] = std::string(to_string(v)); }
  void operator()(const char* k, RateLaw& v) { j[k] = std::string(to_string(v)); }
};

struct Reader {
  const json& j;
  std::string path;
  template <class T> void operator()(const char* k, T& v) {
    auto it = j.find(k);
    if (it == j.end()) return;
    const std::string key = path + k;
    try {
      if constexpr (std::is_same_v<T, bool>) {
        if (!it->is_boolean()) throw std::invalid_argument("expected true or false");
        v = it->template get<bool>();
      } else if constexpr (std::is_same_v<T, std::string>) {
        if (!it->is_string()) throw std::invalid_argument("expected a string");
        v = it->template get<std::string>();
      } else if constexpr (std::is_integral_v<T>) {
        if (!it->is_number_integer() && !(it->is_number() && std::floor(it->template get<double>()) == it->template get<double>()))
          throw std::invalid_argument("expected an integer");
        const double d = it->template get<double>();
        if (d < 0 && std::is_unsigned_v<T>) throw std::invalid_argument("must be >= 0");
        v = static_cast<T>(d);
      } else {
        if (!it->is_number()) throw std::invalid_argument("expected a number");
        v = it->template get<double>();
      }
    } catch (const nlohmann::json::exception& e) {
      throw std::invalid_argument("parameter '" + key + "': " + e.what());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("parameter '" + key + "': " + e.what() + ", got " + it->dump());
    }
  }
  // An enum key: one of its two spellings, or an error naming the key and both.
  template <class E>
  void read_enum(const char* k, E& v, const char* a, E va, const char* b, E vb) {
    auto it = j.find(k);
    if (it == j.end()) return;
    const std::string s = it->is_string() ? it->template get<std::string>() : "";
    if (s == a) v = va;
    else if (s == b) v = vb;
    else throw std::invalid_argument("parameter '" + path + k + "': expected \"" + a + "\" or \"" + b + "\", got " + it->dump());
  }
  void operator()(const char* k, NormalModel& v) {
    read_enum(k, v, "eepa", NormalModel::eepa, "hertz_mindlin", NormalModel::hertz_mindlin);
  }
  void operator()(const char* k, DampingMode& v) {
    read_enum(k, v, "total", DampingMode::total, "viscous_only", DampingMode::viscous_only);
  }
  void operator()(const char* k, RollingModel& v) {
    read_enum(k, v, "elastic_plastic", RollingModel::elastic_plastic, "constant_torque", RollingModel::constant_torque);
  }
  void operator()(const char* k, RateLaw& v) {
    read_enum(k, v, "compressive_resistance", RateLaw::compressive_resistance, "soil_stiffness",
              RateLaw::soil_stiffness);
  }
};

template <class V> void fields(Material& m, V&& v) {
  v("shear_modulus_pa", m.shear_modulus_pa);
  v("poisson", m.poisson);
  v("density_kg_m3", m.density_kg_m3);
}
template <class V> void fields(ContactParams& c, V&& v) {
  v("model", c.model);
  v("restitution", c.restitution);
  v("friction", c.friction);
  v("rolling_friction", c.rolling_friction);
  v("surface_energy_j_m2", c.surface_energy_j_m2);
  v("pull_off_force_n", c.pull_off_force_n);
  v("plasticity_ratio", c.plasticity_ratio);
  v("slope_exponent", c.slope_exponent);
  v("tensile_exponent", c.tensile_exponent);
  v("tangential_stiffness_multiplier", c.tangential_stiffness_multiplier);
  v("damping", c.damping);
  v("rolling_model", c.rolling_model);
  v("rolling_damping_ratio", c.rolling_damping_ratio);
  v("overstress_ratio", c.overstress_ratio);
  v("overstress_relaxation_s", c.overstress_relaxation_s);
}
template <class V> void fields(ContainerParams& c, V&& v) {
  v("diameter_mm", c.diameter_mm);
  v("height_mm", c.height_mm);
}
template <class V> void fields(common::ConeGeometry& c, V&& v) {
  v("apex_angle_deg", c.apex_angle_deg);
  v("base_diameter_mm", c.base_diameter_mm);
  v("cylinder_length_mm", c.cylinder_length_mm);
}
template <class V> void fields(BedParams& b, V&& v) {
  v("particle_radius_m", b.particle_radius_m);
  v("parameters_radius_m", b.parameters_radius_m);
  v("radius_spread", b.radius_spread);
  v("particle_count", b.particle_count);
  v("packing_fraction_guess", b.packing_fraction_guess);
  v("count_iterations", b.count_iterations);
  v("insertion_packing", b.insertion_packing);
  v("settle_ke_fraction", b.settle_ke_fraction);
  v("settle_hold_s", b.settle_hold_s);
  v("settle_min_s", b.settle_min_s);
  v("settle_max_s", b.settle_max_s);
  v("tune_density", b.tune_density);
  v("density_tolerance", b.density_tolerance);
  v("surface_probe_mm", b.surface_probe_mm);
  v("frictionless_settling", b.frictionless_settling);
}
template <class V> void fields(ReplayParams& r, V&& v) {
  v("extraction_speedup", r.extraction_speedup);
  v("allow_unvalidated_speedup", r.allow_unvalidated_speedup);
  v("extraction_window_mm", r.extraction_window_mm);
  v("end_when_free_mm", r.end_when_free_mm);
  v("approach_gap_mm", r.approach_gap_mm);
  v("curve_max_points", r.curve_max_points);
  v("force_average_s", r.force_average_s);
  v("vtk_interval_s", r.vtk_interval_s);
  v("vtk_dir", r.vtk_dir);
  v("progress_interval_s", r.progress_interval_s);
}
template <class V> void fields(PoreParams& p, V&& v) {
  v("storage_modulus_pa", p.storage_modulus_pa);
  v("consolidation_m2_s", p.consolidation_m2_s);
  v("cell_mm", p.cell_mm);
}
template <class V> void fields(RateParams& r, V&& v) {
  v("exponent", r.exponent);
  v("reference_strain_rate_per_s", r.reference_strain_rate_per_s);
  v("acts_on", r.acts_on);
}
template <class V> void fields(NumericsParams& n, V&& v) {
  v("rayleigh_fraction", n.rayleigh_fraction);
  v("fixed_dt_s", n.fixed_dt_s);
  v("skin_m", n.skin_m);
  v("gravity_m_s2", n.gravity_m_s2);
  v("density_scale", n.density_scale);
  v("inertial_number_max", n.inertial_number_max);
}

// Group name -> visit the struct with a Writer/Reader.
template <class F> void groups(TwinParams& p, F&& f) {
  f("soil", p.soil);
  f("steel", p.steel);
  f("particle_particle", p.particle_particle);
  f("particle_container", p.particle_container);
  f("particle_tool", p.particle_tool);
  f("container", p.container);
  f("cone", p.cone);
  f("bed", p.bed);
  f("replay", p.replay);
  f("pore", p.pore);
  f("rate", p.rate);
  f("numerics", p.numerics);
}

// Keys a group accepts (for the "unknown key" error).
template <class S> std::vector<std::string> keys_of(S& s) {
  std::vector<std::string> k;
  fields(s, [&](const char* key, auto&) { k.emplace_back(key); });
  return k;
}

void apply_params(TwinParams& p, const json& j) {
  if (!j.is_object()) throw std::invalid_argument("twin parameters: expected a JSON/TOML object (table)");
  if (auto it = j.find("base"); it != j.end()) {
    if (!it->is_string()) throw std::invalid_argument("parameter 'base': expected a set name");
    p = TwinParams::named(it->get<std::string>());
  }
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k == "base") continue;
    if (k == "name") {
      if (!it->is_string()) throw std::invalid_argument("parameter 'name': expected a string");
      p.name = it->get<std::string>();
      continue;
    }
    bool known = false;
    groups(p, [&](const char* g, auto& s) {
      if (k != g) return;
      known = true;
      if (!it->is_object()) throw std::invalid_argument("parameter '" + k + "': expected a table of keys");
      const auto allowed = keys_of(s);
      for (auto f = it->begin(); f != it->end(); ++f)
        if (std::find(allowed.begin(), allowed.end(), f.key()) == allowed.end())
          throw std::invalid_argument("unknown parameter '" + k + "." + f.key() + "'");
      fields(s, Reader{*it, k + "."});
    });
    if (!known) throw std::invalid_argument("unknown parameter group '" + k + "'");
  }
}

}  // namespace

TwinParams TwinParams::named(std::string_view name) {
  TwinParams p;
  // Shared by both sets. Particle–container and particle–tool are soil–steel contacts
  // (Table 6/7 "soil-steel"); the container is modelled as steel (a modelling choice, sim/README.md:
  // E* from soil and steel for every wall).
  auto soil_steel = [](ContactParams& c, double e, double mu, double mur) {
    c.restitution = e;
    c.friction = mu;
    c.rolling_friction = mur;
  };
  // Adhesion defaults (calibrated in the paper, §2.7 ranges Δγ 0.1–1.0 J/m², f0 −0.01 to
  // −0.15 N): soil–soil and soil–container at the low ends; the tool at mid-range, to be
  // replaced by the calibration.
  p.particle_particle.surface_energy_j_m2 = 0.1;
  p.particle_particle.pull_off_force_n = -0.01;
  p.particle_container.surface_energy_j_m2 = 0.1;
  p.particle_container.pull_off_force_n = -0.01;
  p.particle_tool.surface_energy_j_m2 = 0.5;
  p.particle_tool.pull_off_force_n = -0.05;
  if (name == "sandy-loam") {
    // Table 6.
    p.name = "sandy-loam";
    p.particle_particle.restitution = 0.45;
    p.particle_particle.friction = 0.81;
    p.particle_particle.rolling_friction = 0.29;
    soil_steel(p.particle_container, 0.35, 0.85, 0.23);
    soil_steel(p.particle_tool, 0.35, 0.85, 0.23);
  } else if (name == "cohesive") {
    // Table 7: sandy clay loam and loam.
    p.name = "cohesive";
    p.particle_particle.restitution = 0.30;
    p.particle_particle.friction = 0.36;
    p.particle_particle.rolling_friction = 0.18;
    soil_steel(p.particle_container, 0.40, 0.24, 0.12);
    soil_steel(p.particle_tool, 0.40, 0.24, 0.12);
  } else {
    throw std::invalid_argument("no twin parameter set named '" + std::string(name) +
                                "' (known: sandy-loam, cohesive)");
  }
  return p;
}

std::vector<std::string> TwinParams::names() { return {"sandy-loam", "cohesive"}; }

void TwinParams::apply_json(std::string_view text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(std::string("twin parameters: JSON parse error: ") + e.what());
  }
  TwinParams copy = *this;
  apply_params(copy, j);
  *this = copy;
}

TwinParams TwinParams::from_json(std::string_view text) {
  TwinParams p = named("sandy-loam");
  p.apply_json(text);
  validate(p);
  return p;
}

TwinParams TwinParams::from_toml(std::string_view text) {
  toml::table t;
  try {
    t = toml::parse(text);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "twin parameters: TOML error at line " << e.source().begin.line << ", column "
       << e.source().begin.column << ": " << e.description();
    throw std::invalid_argument(os.str());
  }
  std::ostringstream js;
  js << toml::json_formatter{t};
  return from_json(js.str());
}

TwinParams TwinParams::from_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument("twin parameters: cannot open '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  const bool is_toml = path.size() >= 5 && path.substr(path.size() - 5) == ".toml";
  try {
    return is_toml ? from_toml(ss.str()) : from_json(ss.str());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

void TwinParams::set(std::string_view key, std::string_view value) {
  const auto dot = key.find('.');
  json v;
  try {
    v = json::parse(value);
  } catch (const json::parse_error&) {
    v = std::string(value);  // bare words: enums and strings
  }
  json j;
  if (dot == std::string_view::npos) j[std::string(key)] = v;
  else j[std::string(key.substr(0, dot))][std::string(key.substr(dot + 1))] = v;
  apply_json(j.dump());
}

void TwinParams::assign(std::string_view kv) {
  const auto eq = kv.find('=');
  if (eq == std::string_view::npos)
    throw std::invalid_argument("--set '" + std::string(kv) + "': expected key=value, e.g. particle_tool.surface_energy_j_m2=0.4");
  set(kv.substr(0, eq), kv.substr(eq + 1));
}

std::string TwinParams::to_json() const {
  TwinParams p = *this;
  json j;
  j["name"] = p.name;
  groups(p, [&](const char* g, auto& s) {
    json sub = json::object();
    fields(s, Writer{sub});
    j[g] = sub;
  });
  return j.dump(2);
}

std::string TwinParams::to_toml() const {
  const json j = json::parse(to_json());
  std::ostringstream os;
  os << "# DEM twin parameters (rig sim params)\n";
  os << "name = " << j["name"].dump() << "\n";
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!it->is_object()) continue;
    os << "\n[" << it.key() << "]\n";
    for (auto f = it->begin(); f != it->end(); ++f) {
      if (f->is_number_float()) {
        char b[64];
        const auto r = std::to_chars(b, b + sizeof b, f->get<double>());  // shortest round-trip
        std::string s(b, r.ptr);
        if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
        os << f.key() << " = " << s << "\n";
      } else {
        os << f.key() << " = " << f->dump() << "\n";
      }
    }
  }
  return os.str();
}

void validate(const TwinParams& p) {
  auto req = [](bool ok, const std::string& key, const std::string& why) {
    if (!ok) throw std::invalid_argument("parameter '" + key + "': " + why);
  };
  auto mat = [&](const Material& m, const std::string& g) {
    req(std::isfinite(m.shear_modulus_pa) && m.shear_modulus_pa > 0, g + ".shear_modulus_pa", "must be > 0 Pa");
    req(std::isfinite(m.poisson) && m.poisson > -1 && m.poisson < 0.5, g + ".poisson", "must be in (-1, 0.5)");
    req(std::isfinite(m.density_kg_m3) && m.density_kg_m3 > 0, g + ".density_kg_m3", "must be > 0 kg/m^3");
  };
  mat(p.soil, "soil");
  mat(p.steel, "steel");
  validate(p.particle_particle, "particle_particle");
  validate(p.particle_container, "particle_container");
  validate(p.particle_tool, "particle_tool");
  req(p.container.diameter_mm >= 0 && p.container.diameter_mm <= 1000, "container.diameter_mm", "must be in [0, 1000] mm (0: from the specimen)");
  req(p.container.height_mm >= 0 && p.container.height_mm <= 1000, "container.height_mm", "must be in [0, 1000] mm (0: from the specimen)");
  req(p.cone.apex_angle_deg > 1 && p.cone.apex_angle_deg < 179, "cone.apex_angle_deg", "must be in (1, 179) deg");
  req(p.cone.base_diameter_mm > 0, "cone.base_diameter_mm", "must be > 0 mm");
  req(p.cone.cylinder_length_mm >= 0, "cone.cylinder_length_mm", "must be >= 0 mm");
  const auto& b = p.bed;
  req(b.particle_radius_m > 1e-5 && b.particle_radius_m < 0.1, "bed.particle_radius_m", "must be in (1e-5, 0.1) m");
  req(b.parameters_radius_m == 0 || (b.parameters_radius_m > 1e-5 && b.parameters_radius_m < 0.1),
      "bed.parameters_radius_m", "must be 0 (the particles' own radius) or in (1e-5, 0.1) m");
  req(b.radius_spread >= 0 && b.radius_spread < 0.5, "bed.radius_spread", "must be in [0, 0.5)");
  req(b.particle_count >= 0 && b.particle_count <= 2000000, "bed.particle_count", "must be in [0, 2e6] (0: automatic)");
  req(b.packing_fraction_guess > 0.1 && b.packing_fraction_guess < 0.75, "bed.packing_fraction_guess", "must be in (0.1, 0.75)");
  req(b.count_iterations >= 1 && b.count_iterations <= 10, "bed.count_iterations", "must be in [1, 10]");
  req(b.insertion_packing > 0.01 && b.insertion_packing <= 0.35, "bed.insertion_packing", "must be in (0.01, 0.35]");
  req(b.settle_ke_fraction > 0 && b.settle_ke_fraction < 1, "bed.settle_ke_fraction", "must be in (0, 1)");
  req(b.settle_hold_s >= 0, "bed.settle_hold_s", "must be >= 0 s");
  req(b.settle_min_s >= 0, "bed.settle_min_s", "must be >= 0 s");
  req(b.settle_max_s > b.settle_min_s, "bed.settle_max_s", "must be > bed.settle_min_s");
  req(b.density_tolerance > 0 && b.density_tolerance < 0.5, "bed.density_tolerance", "must be in (0, 0.5)");
  req(b.surface_probe_mm > 0.05 && b.surface_probe_mm < 50, "bed.surface_probe_mm", "must be in (0.05, 50) mm");
  req(p.replay.extraction_speedup >= 1 && p.replay.extraction_speedup <= 1000, "replay.extraction_speedup", "must be in [1, 1000] (1 = real speed)");
  auto every_family = [&p](auto&& holds) {
    return holds(p.particle_particle) && holds(p.particle_container) && holds(p.particle_tool);
  };
  const bool rolling_spring =
      every_family([](const ContactParams& c) { return c.rolling_model == RollingModel::elastic_plastic; });
  // The speed-up was measured with the rate-independent twin. The viscous overstress makes
  // the extraction's resistance depend on its speed, and with the pore field a faster
  // extraction drains less (V = v d / c grows with it): neither is assumed quasi-static.
  const bool overstress_free = every_family([](const ContactParams& c) { return c.overstress_ratio == 0; });
  const bool pore_free = !p.pore.enabled();
  const std::string max_speedup = contact::num(kQuasiStaticSpeedupMax);
  req(p.replay.extraction_speedup == 1.0 || p.replay.allow_unvalidated_speedup ||
          (rolling_spring && overstress_free && pore_free && p.replay.extraction_speedup <= kQuasiStaticSpeedupMax),
      "replay.extraction_speedup",
      !pore_free ? "a quasi-static speed-up is validated only without the pore field (pore.storage_modulus_pa = 0): "
                   "with it a faster extraction drains less; set replay.allow_unvalidated_speedup = true to use it "
                   "anyway"
      : !overstress_free
          ? "a quasi-static speed-up is validated only without the viscous overstress (overstress_ratio = 0 on "
            "all three contact families): with it the extraction's resistance depends on its speed; set "
            "replay.allow_unvalidated_speedup = true to use it anyway"
      : rolling_spring ? "a quasi-static speed-up is validated up to x" + max_speedup +
                             " (sim/README.md \"Extraction window and speed-up\"); set "
                             "replay.allow_unvalidated_speedup = true to go beyond it anyway"
                       : std::string("a quasi-static speed-up is validated only with the elastic-plastic rolling on all "
                                     "three contact families (with the constant torque it is not quasi-static: -12 % at "
                                     "x2; tests/sim/speedup_slow.cpp); set replay.allow_unvalidated_speedup = true to use "
                                     "it anyway"));
  req(p.replay.extraction_window_mm >= 0 && p.replay.extraction_window_mm <= 100, "replay.extraction_window_mm",
      "must be in [0, 100] mm (0 = the whole stroke)");
  req(p.replay.end_when_free_mm >= 0 && p.replay.end_when_free_mm <= 100, "replay.end_when_free_mm",
      "must be in [0, 100] mm (0 = run back to the contact point)");
  req(p.replay.approach_gap_mm >= 0 && p.replay.approach_gap_mm < 50, "replay.approach_gap_mm", "must be in [0, 50) mm");
  req(p.replay.curve_max_points >= 16, "replay.curve_max_points", "must be >= 16");
  req(p.replay.force_average_s >= 0 && p.replay.force_average_s <= 1, "replay.force_average_s", "must be in [0, 1] s");
  req(p.replay.vtk_interval_s >= 0, "replay.vtk_interval_s", "must be >= 0 s");
  req(p.replay.progress_interval_s > 0, "replay.progress_interval_s", "must be > 0 s");
  req(std::isfinite(p.pore.storage_modulus_pa) && p.pore.storage_modulus_pa >= 0 && p.pore.storage_modulus_pa <= 1e8,
      "pore.storage_modulus_pa", "must be in [0, 1e8] Pa (0: no pore field)");
  req(std::isfinite(p.pore.consolidation_m2_s) && p.pore.consolidation_m2_s >= 1e-8 && p.pore.consolidation_m2_s <= 1e-1,
      "pore.consolidation_m2_s", "must be in [1e-8, 0.1] m^2/s");
  req(std::isfinite(p.pore.cell_mm) && p.pore.cell_mm >= 2 && p.pore.cell_mm <= 50, "pore.cell_mm",
      "must be in [2, 50] mm");
  req(std::isfinite(p.rate.exponent) && p.rate.exponent >= 0 && p.rate.exponent < 1, "rate.exponent",
      "must be in [0, 1) (0: rate-independent; 1 would make compression proportional to the speed)");
  req(std::isfinite(p.rate.reference_strain_rate_per_s) && p.rate.reference_strain_rate_per_s > 0,
      "rate.reference_strain_rate_per_s", "must be > 0 1/s");
  req(p.numerics.rayleigh_fraction > 0 && p.numerics.rayleigh_fraction <= 1, "numerics.rayleigh_fraction", "must be in (0, 1]");
  req(p.numerics.fixed_dt_s >= 0 && p.numerics.fixed_dt_s < 1e-2, "numerics.fixed_dt_s", "must be in [0, 0.01) s (0: Rayleigh rule)");
  req(p.numerics.skin_m >= 0 && p.numerics.skin_m < p.bed.particle_radius_m * 2, "numerics.skin_m", "must be in [0, particle diameter) m");
  req(std::isfinite(p.numerics.gravity_m_s2) && p.numerics.gravity_m_s2 >= 0, "numerics.gravity_m_s2", "must be >= 0 m/s^2");
  req(std::isfinite(p.numerics.density_scale) && p.numerics.density_scale >= 1 && p.numerics.density_scale <= 1e4,
      "numerics.density_scale", "must be in [1, 10000] (1: no scaling)");
  req(p.numerics.density_scale == 1 || !p.pore.enabled(), "numerics.density_scale",
      "must be 1 with a pore field (its storage stiffness on a particle is checked against the unscaled step)");
  req(std::isfinite(p.numerics.inertial_number_max) && p.numerics.inertial_number_max > 0 &&
          p.numerics.inertial_number_max < 1,
      "numerics.inertial_number_max", "must be in (0, 1)");
}

}  // namespace rig::sim
