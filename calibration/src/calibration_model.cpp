#include "rig/calibration/calibration_model.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "rig/common/reference.hpp"
#include "rig/calibration/rate_fit.hpp"

namespace rig::calibration {
namespace {

using nlohmann::json;

double interp(const std::vector<double>& x, const std::vector<double>& y, double v, bool& clamped) {
  if (x.empty()) throw std::runtime_error("empty mapping");
  if (v <= x.front()) {
    clamped = clamped || v < x.front();
    return y.front();
  }
  if (v >= x.back()) {
    clamped = clamped || v > x.back();
    return y.back();
  }
  const auto it = std::upper_bound(x.begin(), x.end(), v);
  const std::size_t k = static_cast<std::size_t>(it - x.begin());
  const double t = (v - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + t * (y[k] - y[k - 1]);
}

json fit_json(const common::FitMetrics& m) {
  return {{"n", m.n}, {"r2", m.r2}, {"pearson_r2", m.pearson_r2}, {"rmse", m.rmse}, {"mae", m.mae},
          {"mape_pct", m.mape_pct}, {"mean_bias", m.mean_bias}};
}
// JSON has no infinities: nlohmann writes a non-finite number (R² = -inf for constant
// measurements) as null; read null back as NaN.
double num(const json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return std::nan("");
  return j[key].get<double>();
}
common::FitMetrics fit_from(const json& j) {
  common::FitMetrics m;
  m.n = j.value("n", std::size_t{0});
  m.r2 = num(j, "r2");
  m.pearson_r2 = num(j, "pearson_r2");
  m.rmse = num(j, "rmse");
  m.mae = num(j, "mae");
  m.mape_pct = num(j, "mape_pct");
  m.mean_bias = num(j, "mean_bias");
  return m;
}
json quad_json(const std::optional<common::QuadraticFit>& q) {
  if (!q) return nullptr;
  return {{"a", q->a}, {"b", q->b}, {"c", q->c}, {"r2", q->r2}, {"rmse", q->rmse}, {"n", q->n}};
}
std::optional<common::QuadraticFit> quad_from(const json& j) {
  if (j.is_null()) return std::nullopt;
  common::QuadraticFit q;
  q.a = j.at("a");
  q.b = j.at("b");
  q.c = j.at("c");
  q.r2 = j.value("r2", 0.0);
  q.rmse = j.value("rmse", 0.0);
  q.n = j.value("n", std::size_t{0});
  return q;
}

json rate_json(const std::optional<CalibratedCondition::Rate>& r) {
  if (!r) return nullptr;
  return {{"exponent", r->exponent},
          {"se", r->se},
          {"ci95", {r->ci_low, r->ci_high}},
          {"raw_exponent", r->raw_exponent},
          {"note", r->note},
          {"speeds_mm_min", r->speeds_mm_min},
          {"shear_modulus_pa", r->shear_modulus_pa},
          {"compressive_exp_n", r->compressive_exp_n},
          {"compressive_sim_mean_n", r->compressive_sim_mean_n},
          {"compressive_sim_se_n", r->compressive_sim_se_n},
          {"adhesive_exp_n", r->adhesive_exp_n},
          {"sources", r->sources}};
}
CalibratedCondition::Rate rate_from(const json& j) {
  CalibratedCondition::Rate r;
  r.exponent = j.at("exponent");
  r.se = j.value("se", 0.0);
  if (j.contains("ci95")) {
    r.ci_low = j["ci95"].at(0);
    r.ci_high = j["ci95"].at(1);
  }
  r.raw_exponent = j.value("raw_exponent", r.exponent);
  r.note = j.value("note", "");
  auto vec = [&](const char* k) {
    return j.contains(k) ? j[k].get<std::vector<double>>() : std::vector<double>{};
  };
  r.speeds_mm_min = vec("speeds_mm_min");
  r.shear_modulus_pa = vec("shear_modulus_pa");
  r.compressive_exp_n = vec("compressive_exp_n");
  r.compressive_sim_mean_n = vec("compressive_sim_mean_n");
  r.compressive_sim_se_n = vec("compressive_sim_se_n");
  r.adhesive_exp_n = vec("adhesive_exp_n");
  if (j.contains("sources")) r.sources = j["sources"].get<std::vector<std::string>>();
  return r;
}

}  // namespace

const CalibratedCondition* Calibration::condition(const std::string& texture, double w) const {
  const std::string t = common::normalize_texture(texture);
  for (const auto& c : conditions)
    if (c.texture == t && std::abs(c.water_content_pct - w) < 1e-6) return &c;
  return nullptr;
}

double Calibration::min_speed_mm_min() const {
  return speeds_mm_min.empty() ? penetration_speed_mm_min : *std::min_element(speeds_mm_min.begin(), speeds_mm_min.end());
}
double Calibration::max_speed_mm_min() const {
  return speeds_mm_min.empty() ? penetration_speed_mm_min : *std::max_element(speeds_mm_min.begin(), speeds_mm_min.end());
}

bool Calibration::used_series(const std::string& texture, double w, double speed, const std::string& source) const {
  const CalibratedCondition* k = condition(texture, w);
  if (!k) return false;
  if (std::abs(speed - penetration_speed_mm_min) < 1e-6) return k->source == source;
  if (!k->rate) return false;
  for (std::size_t i = 0; i < k->rate->speeds_mm_min.size() && i < k->rate->sources.size(); ++i)
    if (std::abs(k->rate->speeds_mm_min[i] - speed) < 1e-6 && k->rate->sources[i] == source) return true;
  return false;
}

const TextureMapping* Calibration::mapping_for(const std::string& texture) const {
  const std::string t = common::normalize_texture(texture);
  for (const auto& m : mapping)
    if (m.texture == t) return &m;
  return nullptr;
}

ToolParameters Calibration::at(const std::string& texture, double w) const {
  if (const TextureMapping* m = mapping_for(texture)) {
    ToolParameters p;
    p.surface_energy_j_m2 = interp(m->water_content_pct, m->surface_energy_j_m2, w, p.clamped);
    p.pull_off_force_n = interp(m->water_content_pct, m->pull_off_force_n, w, p.clamped);
    if (!m->bed_shear_modulus_pa.empty())
      p.bed_shear_modulus_pa = interp(m->water_content_pct, m->bed_shear_modulus_pa, w, p.clamped);
    if (!m->bed_pull_off_force_n.empty())
      p.bed_pull_off_force_n = interp(m->water_content_pct, m->bed_pull_off_force_n, w, p.clamped);
    if (!m->rate_exponent.empty()) {
      p.rate_exponent = interp(m->water_content_pct, m->rate_exponent, w, p.clamped);
      p.rate_reference_strain_rate_per_s = rate_reference_strain_rate_per_s;
      p.rate_acts_on = rate_acts_on;
    }
    return p;
  }
  std::string known;
  for (const auto& m : mapping) known += (known.empty() ? "" : ", ") + m.texture;
  throw std::runtime_error("calibration '" + name + "' has no parameters for texture '" + texture +
                           "' (calibrated: " + (known.empty() ? "none" : known) + ")");
}

void finish(Calibration& c) {
  std::map<std::string, std::vector<const CalibratedCondition*>> by;
  for (const auto& k : c.conditions) by[k.texture].push_back(&k);
  c.mapping.clear();
  for (auto& [tex, list] : by) {
    std::sort(list.begin(), list.end(),
              [](auto* a, auto* b) { return a->water_content_pct < b->water_content_pct; });
    TextureMapping m;
    m.texture = tex;
    bool all_g = true, all_f0 = true;
    for (auto* k : list) {
      m.water_content_pct.push_back(k->water_content_pct);
      m.surface_energy_j_m2.push_back(k->surface_energy_j_m2);
      m.pull_off_force_n.push_back(k->pull_off_force_n);
      all_g = all_g && k->bed_shear_modulus_pa.has_value();
      all_f0 = all_f0 && k->bed_pull_off_force_n.has_value();
    }
    const bool all_rate = std::all_of(list.begin(), list.end(), [](auto* k) { return k->rate.has_value(); });
    std::vector<RateFit> rates;
    for (auto* k : list) {
      if (all_g) m.bed_shear_modulus_pa.push_back(*k->bed_shear_modulus_pa);
      if (all_f0) m.bed_pull_off_force_n.push_back(*k->bed_pull_off_force_n);
      if (all_rate) {
        m.rate_exponent.push_back(k->rate->exponent);
        RateFit r;
        r.exponent = k->rate->exponent;
        r.se = k->rate->se;
        rates.push_back(r);
      }
    }
    if (all_rate) {
      const PooledRate pr = pool_rate_exponents(rates);
      m.pooled_rate_exponent = pr.exponent;
      m.pooled_rate_se = pr.se;
      m.pooled_rate_ci_low = pr.ci_low;
      m.pooled_rate_ci_high = pr.ci_high;
      m.pooled_rate_between_sd = pr.between_sd;
      m.pooled_rate_conditions = pr.conditions;
    }
    if (list.size() >= 3) {
      m.surface_energy_quadratic = common::fit_quadratic(m.water_content_pct, m.surface_energy_j_m2);
      m.pull_off_quadratic = common::fit_quadratic(m.water_content_pct, m.pull_off_force_n);
    }
    c.mapping.push_back(std::move(m));
  }
  std::vector<double> ae, as, ce, cs;
  for (const auto& k : c.conditions) {
    ae.push_back(k.adhesive_exp_n);
    as.push_back(k.adhesive_sim_mean_n);
    ce.push_back(k.compressive_exp_n);
    cs.push_back(k.compressive_sim_mean_n);
  }
  if (!ae.empty()) {
    c.adhesion_fit = common::fit_metrics(ae, as);
    c.compression_fit = common::fit_metrics(ce, cs);
  }
}

// One JSON object literal, field after field of the record: longer than ~60 lines because
// the record is, and splitting it would only scatter the format.
std::string to_json(const Calibration& c) {
  json conds = json::array();
  for (const auto& k : c.conditions)
    conds.push_back({{"texture", k.texture},
                     {"water_content_pct", k.water_content_pct},
                     {"source", k.source},
                     {"surface_energy_j_m2", k.surface_energy_j_m2},
                     {"pull_off_force_n", k.pull_off_force_n},
                     {"adhesive_exp_n", k.adhesive_exp_n},
                     {"compressive_exp_n", k.compressive_exp_n},
                     {"adhesive_sim_mean_n", k.adhesive_sim_mean_n},
                     {"adhesive_sim_sd_n", k.adhesive_sim_sd_n},
                     {"compressive_sim_mean_n", k.compressive_sim_mean_n},
                     {"compressive_sim_sd_n", k.compressive_sim_sd_n},
                     {"seeds", k.seeds},
                     {"fit_error", k.rel_error},
                     {"converged", k.converged},
                     {"evaluations", k.evaluations},
                     {"failed_runs", k.failed_runs},
                     {"note", k.note},
                     {"run_ids", k.run_ids},
                     {"bed_shear_modulus_pa", k.bed_shear_modulus_pa ? json(*k.bed_shear_modulus_pa) : json(nullptr)},
                     {"bed_pull_off_force_n", k.bed_pull_off_force_n ? json(*k.bed_pull_off_force_n) : json(nullptr)},
                     {"compressive_fit_error", k.compressive_rel_error},
                     {"compressive_converged", k.compressive_converged},
                     {"compression_evaluations", k.compression_evaluations},
                     {"compression_note", k.compression_note},
                     {"rate", rate_json(k.rate)}});
  json mapping = json::object();
  for (const auto& m : c.mapping)
    mapping[m.texture] = {{"interpolation", "piecewise-linear in water content, constant outside"},
                          {"water_content_pct", m.water_content_pct},
                          {"surface_energy_j_m2", m.surface_energy_j_m2},
                          {"pull_off_force_n", m.pull_off_force_n},
                          {"bed_shear_modulus_pa", m.bed_shear_modulus_pa},
                          {"bed_pull_off_force_n", m.bed_pull_off_force_n},
                          {"surface_energy_quadratic", quad_json(m.surface_energy_quadratic)},
                          {"pull_off_quadratic", quad_json(m.pull_off_quadratic)},
                          {"rate_exponent", m.rate_exponent},
                          {"pooled_rate",
                           m.pooled_rate_conditions == 0
                               ? json(nullptr)
                               : json{{"exponent", m.pooled_rate_exponent},
                                      {"se", m.pooled_rate_se},
                                      {"ci95", {m.pooled_rate_ci_low, m.pooled_rate_ci_high}},
                                      {"between_conditions_sd", m.pooled_rate_between_sd},
                                      {"conditions", m.pooled_rate_conditions}}}};
  json j = {{"format", "soilrig-calibration-1"},
            {"name", c.name},
            {"objective", c.fits_compression
                              ? "compression: the soil's shear modulus per condition to the seed-mean compressive peak; "
                                "then paper eq. 6: "
                                "sum of squared relative errors of the seed-mean adhesion"
                              : "paper eq. 6: sum of squared relative errors of the seed-mean adhesion"},
            {"penetration_speed_mm_min", c.penetration_speed_mm_min},
            {"speeds_mm_min", c.speeds_mm_min},
            {"rate_law",
             c.speeds_mm_min.size() < 2
                 ? json("one speed: beta not identified, 0")
                 : json(c.rate_acts_on == sim::RateLaw::soil_stiffness
                            ? "G_pen = G (strain rate / reference)^beta in the penetration, strain rate = speed / "
                              "cone base diameter; G at the reference"
                            : "F = F_twin (strain rate / reference)^beta on the compressive force, strain rate = "
                              "speed / cone base diameter; the twin at G, fitted at the reference")},
            {"rate_acts_on", std::string(sim::to_string(c.rate_acts_on))},
            {"rate_reference_strain_rate_per_s", c.rate_reference_strain_rate_per_s},
            {"method", c.method_name},
            {"seeds", c.seeds},
            {"extraction_speedup", c.extraction_speedup},
            {"applies_to", std::string(to_string(c.applies_to))},
            {"params_overlay", json::parse(c.params_overlay_json.empty() ? "{}" : c.params_overlay_json)},
            {"bounds",
             {{"surface_energy_min_j_m2", c.surface_energy_min_j_m2},
              {"surface_energy_max_j_m2", c.surface_energy_max_j_m2},
              {"pull_off_min_n", c.pull_off_min_n},
              {"pull_off_max_n", c.pull_off_max_n},
              {"bed_shear_modulus_min_pa", c.bed_shear_modulus_min_pa},
              {"bed_shear_modulus_max_pa", c.bed_shear_modulus_max_pa},
              {"bed_pull_off_min_n", c.bed_pull_off_min_n},
              {"bed_pull_off_max_n", c.bed_pull_off_max_n}}},
            {"fits_compression", c.fits_compression},
            {"rel_tol", c.rel_tol},
            {"conditions", conds},
            {"mapping", mapping},
            {"adhesion_fit", fit_json(c.adhesion_fit)},
            {"compression_fit", fit_json(c.compression_fit)},
            {"evaluations", c.evaluations},
            {"simulations", c.simulations},
            {"beds_settled", c.beds_settled},
            {"failed_runs", c.failed_runs},
            {"eq6_objective", c.objective},
            {"wall_s", c.wall_s},
            {"build_id", c.build_id},
            {"created_at", c.created_at},
            {"notes", c.notes}};
  return j.dump(1);
}

// The inverse of to_json, key after key (each naming itself in the error): long for the same
// reason; older records lack some keys and get the defaults noted next to them.
Calibration calibration_from_json(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("calibration payload is not JSON: ") + e.what());
  }
  std::string key;
  try {
    Calibration c;
    key = "name";
    c.name = j.value("name", "");
    key = "penetration_speed_mm_min";
    c.penetration_speed_mm_min = j.value("penetration_speed_mm_min", 500.0);
    key = "speeds_mm_min";  // older records: one speed, the reference
    c.speeds_mm_min = j.contains("speeds_mm_min") ? j["speeds_mm_min"].get<std::vector<double>>()
                                                  : std::vector<double>{c.penetration_speed_mm_min};
    c.rate_reference_strain_rate_per_s = j.value("rate_reference_strain_rate_per_s", 0.0);
    key = "rate_acts_on";  // absent: a record of the stiffness law, the only one before it
    const std::string acts_on = j.value("rate_acts_on", std::string(sim::to_string(sim::RateLaw::soil_stiffness)));
    if (acts_on == sim::to_string(sim::RateLaw::soil_stiffness)) c.rate_acts_on = sim::RateLaw::soil_stiffness;
    else if (acts_on == sim::to_string(sim::RateLaw::compressive_resistance))
      c.rate_acts_on = sim::RateLaw::compressive_resistance;
    else
      throw std::runtime_error("calibration payload: bad 'rate_acts_on': expected \"compressive_resistance\" or "
                               "\"soil_stiffness\", got \"" + acts_on + "\"");
    c.method_name = j.value("method", "");
    c.seeds = j.value("seeds", std::size_t{0});
    c.extraction_speedup = j.value("extraction_speedup", 1.0);
    key = "applies_to";
    try {
      c.applies_to = parse_apply_to(j.value("applies_to", "soil"));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("calibration payload: bad 'applies_to': ") + e.what());
    }
    c.params_overlay_json = j.contains("params_overlay") ? j["params_overlay"].dump() : "{}";
    key = "bounds";
    if (j.contains("bounds")) {
      const auto& b = j["bounds"];
      c.surface_energy_min_j_m2 = b.value("surface_energy_min_j_m2", 0.0);
      c.surface_energy_max_j_m2 = b.value("surface_energy_max_j_m2", 0.0);
      c.pull_off_min_n = b.value("pull_off_min_n", 0.0);
      c.pull_off_max_n = b.value("pull_off_max_n", 0.0);
      c.bed_shear_modulus_min_pa = b.value("bed_shear_modulus_min_pa", 0.0);  // older records: no stiffness fit
      c.bed_shear_modulus_max_pa = b.value("bed_shear_modulus_max_pa", 0.0);
      c.bed_pull_off_min_n = b.value("bed_pull_off_min_n", 0.0);  // older records: no cohesion fit
      c.bed_pull_off_max_n = b.value("bed_pull_off_max_n", 0.0);
    }
    c.fits_compression = j.value("fits_compression", false);
    c.rel_tol = j.value("rel_tol", 0.0);
    key = "conditions";
    for (const auto& k : j.at("conditions")) {
      CalibratedCondition x;
      x.texture = k.at("texture");
      x.water_content_pct = k.at("water_content_pct");
      x.source = k.value("source", "");
      x.surface_energy_j_m2 = k.at("surface_energy_j_m2");
      x.pull_off_force_n = k.at("pull_off_force_n");
      x.adhesive_exp_n = k.value("adhesive_exp_n", 0.0);
      x.compressive_exp_n = k.value("compressive_exp_n", 0.0);
      x.adhesive_sim_mean_n = k.value("adhesive_sim_mean_n", 0.0);
      x.adhesive_sim_sd_n = k.value("adhesive_sim_sd_n", 0.0);
      x.compressive_sim_mean_n = k.value("compressive_sim_mean_n", 0.0);
      x.compressive_sim_sd_n = k.value("compressive_sim_sd_n", 0.0);
      x.seeds = k.value("seeds", std::size_t{0});
      x.rel_error = k.value("fit_error", 0.0);
      x.converged = k.value("converged", false);
      x.evaluations = k.value("evaluations", 0);
      x.failed_runs = k.value("failed_runs", std::size_t{0});  // older records: none recorded
      x.note = k.value("note", "");
      if (k.contains("run_ids")) x.run_ids = k["run_ids"].get<std::vector<long long>>();
      key = "bed_shear_modulus_pa";
      if (k.contains("bed_shear_modulus_pa") && !k["bed_shear_modulus_pa"].is_null())
        x.bed_shear_modulus_pa = k["bed_shear_modulus_pa"].get<double>();
      key = "bed_pull_off_force_n";
      if (k.contains("bed_pull_off_force_n") && !k["bed_pull_off_force_n"].is_null())
        x.bed_pull_off_force_n = k["bed_pull_off_force_n"].get<double>();
      x.compressive_rel_error = k.value("compressive_fit_error", 0.0);
      x.compressive_converged = k.value("compressive_converged", false);
      // Records of the earlier cohesion fit name these cohesion_*.
      x.compression_evaluations = k.value("compression_evaluations", k.value("cohesion_evaluations", 0));
      x.compression_note = k.value("compression_note", k.value("cohesion_note", std::string()));
      key = "rate";  // older records: none
      if (k.contains("rate") && !k["rate"].is_null()) x.rate = rate_from(k["rate"]);
      key = "conditions";
      c.conditions.push_back(std::move(x));
    }
    key = "mapping";
    finish(c);  // the mapping is derived from the conditions; stored too for other readers
    if (j.contains("mapping"))
      for (auto& m : c.mapping) {
        if (!j["mapping"].contains(m.texture)) continue;
        const auto& jm = j["mapping"][m.texture];
        if (jm.contains("surface_energy_quadratic")) m.surface_energy_quadratic = quad_from(jm["surface_energy_quadratic"]);
        if (jm.contains("pull_off_quadratic")) m.pull_off_quadratic = quad_from(jm["pull_off_quadratic"]);
      }
    key = "evaluations";
    c.evaluations = j.value("evaluations", std::size_t{0});
    c.simulations = j.value("simulations", std::size_t{0});
    c.beds_settled = j.value("beds_settled", std::size_t{0});
    c.failed_runs = j.value("failed_runs", std::size_t{0});
    c.objective = j.value("eq6_objective", 0.0);
    c.wall_s = j.value("wall_s", 0.0);
    c.build_id = j.value("build_id", "");
    c.created_at = j.value("created_at", "");
    key = "notes";
    if (j.contains("notes")) c.notes = j["notes"].get<std::vector<std::string>>();  // older records: none
    key = "adhesion_fit";
    if (j.contains("adhesion_fit")) c.adhesion_fit = fit_from(j["adhesion_fit"]);
    if (j.contains("compression_fit")) c.compression_fit = fit_from(j["compression_fit"]);
    return c;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("calibration payload: bad or missing '" + key + "': " + e.what());
  }
}

}  // namespace rig::calibration
