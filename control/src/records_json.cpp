// The records' JSON form (records_json.hpp).
#include "rig/control/records_json.hpp"

namespace rig::control {

namespace {

Json nullable(bool present, double v) { return present ? Json(v) : Json(nullptr); }
Json uid_or_null(std::int64_t uid) { return uid >= 0 ? Json(uid) : Json(nullptr); }

// Identity, specimen and method: what the trial was.
void add_identity(Json& j, const db::TrialRecord& t) {
  j["id"] = t.id;
  j["status"] = std::string(db::to_string(t.status));
  j["specimen_id"] = t.specimen_id;
  j["specimen_label"] = t.specimen_label;
  j["texture"] = t.texture;
  j["water_content_pct"] = t.water_content_pct;
  j["method"] = t.method_name;
  j["method_version"] = t.method_version;
}

void add_results(Json& j, const db::TrialRecord& t, const common::TrialResults& r, bool stored) {
  j["sample_count"] = t.n_force;
  j["samples"] = t.n_force;
  j["force_samples"] = t.n_force;
  j["position_samples"] = t.n_position;
  j["phase_events"] = t.n_phase;
  j["compressive_n"] = nullable(r.has_penetration, r.compressive_n);
  j["adhesive_n"] = nullable(r.has_extraction, r.adhesive_n);
  j["compressive_at_mm"] = nullable(r.has_penetration, r.compressive_at_mm);
  j["adhesive_at_mm"] = nullable(r.has_extraction, r.adhesive_at_mm);
  j["penetration_work_j"] = nullable(r.has_penetration, r.penetration_work_j);
  j["extraction_work_j"] = nullable(r.has_extraction, r.extraction_work_j);
  j["results_stored"] = stored;
}

// How it ended and who ran it.
void add_provenance(Json& j, const db::TrialRecord& t) {
  j["abort_reason"] = t.status == db::TrialStatus::aborted ? Json(t.abort_reason) : Json(nullptr);
  j["excluded"] = t.exclusion.has_value();
  j["exclusion"] = exclusion_json(t);
  j["started_at"] = t.started_at;
  j["ended_at"] = t.ended_at.empty() ? Json(nullptr) : Json(t.ended_at);
  j["operator"] = t.operator_name;
  j["os_user"] = t.os_user;
  // Who started it as the kernel said (the control client's uid); operator is what was typed.
  j["caller_uid"] = uid_or_null(t.caller.uid);
  j["caller_user"] = t.caller.user;
  j["build_id"] = t.build_id;
  j["contact_travel_mm"] = t.contact_travel_mm ? Json(*t.contact_travel_mm) : Json(nullptr);
}

}  // namespace

Json exclusion_json(const db::TrialRecord& t) {
  if (!t.exclusion) return nullptr;
  const auto& x = *t.exclusion;
  return {{"reason", x.reason}, {"by", x.caller.user}, {"caller_uid", uid_or_null(x.caller.uid)},
          {"operator", x.operator_name}, {"at", x.at}};
}

Json trial_json(db::Store& store, const db::TrialRecord& t) {
  const auto stored = store.results(t.id);
  const auto r = stored ? stored->results : store.results_or_compute(t.id);
  Json j = Json::object();
  add_identity(j, t);
  add_results(j, t, r, stored.has_value());
  add_provenance(j, t);
  return j;
}

Json trials_json(db::Store& store, const std::function<bool(const db::TrialRecord&)>& keep) {
  Json all = Json::array();
  for (const auto& t : store.list_trials())
    if (!keep || keep(t)) all.push_back(trial_json(store, t));
  return all;
}

Json specimen_json(const db::SpecimenRecord& r) {
  const auto& s = r.specimen;
  return {{"id", r.id},
          {"label", s.label},
          {"texture", s.texture},
          {"sand_pct", s.sand_pct},
          {"silt_pct", s.silt_pct},
          {"clay_pct", s.clay_pct},
          {"plastic_limit_pct", s.plastic_limit_pct},
          {"liquid_limit_pct", s.liquid_limit_pct},
          {"plasticity_index_pct", s.plasticity_index_pct()},
          {"water_content_pct", s.water_content_pct},
          {"dry_mass_g", s.dry_mass_g},
          {"water_mass_g", s.water_mass_g},
          {"container_diameter_mm", s.container.diameter_mm},
          {"container_height_mm", s.container.height_mm},
          {"height_mm", s.height_mm},
          {"dry_bulk_density_g_cm3", r.dry_bulk_density_g_cm3()},
          {"wet_bulk_density_g_cm3", r.wet_bulk_density_g_cm3()},
          {"notes", s.notes},
          {"created_at", r.created_at},
          {"supersedes_id", r.supersedes_id ? Json(*r.supersedes_id) : Json(nullptr)},
          {"superseded_by_id", r.superseded_by_id ? Json(*r.superseded_by_id) : Json(nullptr)}};
}

Json method_json(const common::TestMethod& m) { return Json::parse(common::to_json(m)); }

Json calibration_json(const db::CalibrationRecord& c, bool with_payload) {
  Json j{{"name", c.name}, {"created_at", c.created_at}, {"active", c.active}};
  if (with_payload) j["payload"] = Json::parse(c.payload_json, nullptr, false);
  return j;
}

}  // namespace rig::control
