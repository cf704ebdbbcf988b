#pragma once
// The "finished" event a trial's end broadcasts to the control socket's subscribers (rig
// run, rig watch) and the browser's live stream: its outcome, peaks and sample counts and,
// once the end is committed, "trial": the trial's record in its one JSON form
// (control::trial_json, as `rig trials --json` and /api/trials show it).
#include <cstdint>
#include <optional>
#include <string>

#include "rig/db/store.hpp"

namespace rig::rigd {

struct TrialEnd {
  db::Id id = 0;
  std::string status, reason;  // "completed" | "aborted"; the abort's reason
  std::optional<double> compressive_n, adhesive_n;  // none: the phase did not happen (null)
  std::int64_t force_samples = 0, position_samples = 0;
  bool committed = false;  // the end is in the database: the event carries the record
};

// One line of the control protocol. The record is read from `store` when committed; a read
// that fails leaves it out (logged), as an uncommitted end does.
std::string finished_event(db::Store& store, const TrialEnd& end);

}  // namespace rig::rigd
