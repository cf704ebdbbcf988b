#pragma once
// The one JSON form of each record, for every reader: `rig`'s --json outputs, rigd's control
// socket (the "finished" event's trial) and the browser view's API (/api/trials,
// /api/trials/N, /api/catalogue, /api/calibration). A value that was not measured (the peak
// of a phase that did not happen) is null, never 0. Keys keep the order written here.
//
// A trial (trial_json):
//   {"id", "status" ("running" | "completed" | "aborted"),
//    "specimen_id", "specimen_label", "texture", "water_content_pct" (the specimen's, as used),
//    "method", "method_version",
//    "sample_count", "samples", "force_samples", "position_samples", "phase_events",
//    "compressive_n", "adhesive_n", "compressive_at_mm", "adhesive_at_mm",
//    "penetration_work_j", "extraction_work_j" (null: the phase did not happen),
//    "results_stored" (false: computed now from the raw samples, not stored),
//    "abort_reason" (null unless aborted),
//    "excluded" (bool), "exclusion" (null, or {"reason", "by", "caller_uid", "operator", "at"}),
//    "started_at", "ended_at" (null while running), "operator", "os_user",
//    "caller_uid" (null: unknown), "caller_user", "build_id", "contact_travel_mm"}
#include <functional>
#include <nlohmann/json.hpp>

#include "rig/common/method.hpp"
#include "rig/db/records.hpp"
#include "rig/db/store.hpp"

namespace rig::control {

using Json = nlohmann::ordered_json;

// The trial; its results stored, else computed now from the raw samples (not stored: the
// readers are read-only).
Json trial_json(db::Store& store, const db::TrialRecord& t);
// The exclusion in force, null when the trial counts.
Json exclusion_json(const db::TrialRecord& t);
// Every trial (oldest first) that `keep` accepts (none: all), as an array: `rig trials --json`.
Json trials_json(db::Store& store, const std::function<bool(const db::TrialRecord&)>& keep = {});

// A specimen: its stored values, the derived plasticity index and bulk densities, and the
// corrections chain (supersedes_id, superseded_by_id; null at either end).
Json specimen_json(const db::SpecimenRecord& r);
// A test method: every key of common::to_json, in its order.
Json method_json(const common::TestMethod& m);
// A calibration: name, created_at, active; with_payload adds "payload" (the stored object).
Json calibration_json(const db::CalibrationRecord& c, bool with_payload = false);

}  // namespace rig::control
