#include "rig/calibration/trial_figures.hpp"

#include <cctype>
#include <cstdio>
#include <stdexcept>

#include "rig/common/alignment.hpp"
#include "rig/common/analysis.hpp"

namespace rig::calibration {
namespace {

std::string g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

}  // namespace

report::Figure stored_trial_figure(db::Store& store, db::Id trial) {
  const auto t = store.trial(trial);
  if (!t) throw std::runtime_error("no trial " + std::to_string(trial) + " (see `rig trials`)");
  const common::Curve c = common::align(store.load_raw(trial));
  const std::string status = t->status == db::TrialStatus::completed ? "" : std::string(", ") + std::string(db::to_string(t->status));
  const auto method = store.method(t->method_id);
  const std::string depth = method ? " (" + g(method->method.penetration_depth_mm) + " mm deep)" : "";
  const std::string title = "Trial " + std::to_string(trial) + ": " + t->texture + ", " + g(t->water_content_pct) +
                            " % water, " + t->method_name + " v" + std::to_string(t->method_version) + depth + status;
  return report::trial_figure(title, c, common::analyse(c));
}

report::Figure stored_series_figure(db::Store& store, const MeasuredCondition& m) {
  std::vector<report::Replicate> reps;
  for (auto id : m.trial_ids) reps.push_back({"trial " + std::to_string(id), common::align(store.load_raw(id))});
  return report::series_figure("Replicates: " + condition_title(m), reps);
}

std::string condition_title(const MeasuredCondition& m) {
  std::string t = m.texture + ", " + g(m.water_content_pct) + " % water, " + g(m.penetration_speed_mm_min) + " mm/min";
  if (m.from_trials)
    t += ", " + m.method_name + " v" + std::to_string(m.method_version) + " (" + g(m.penetration_depth_mm) + " mm deep)";
  return t;
}

std::string condition_stem(const MeasuredCondition& m) {
  // A file name: method names may hold any character a method file allows.
  auto safe = [](std::string s) {
    for (auto& ch : s)
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '.') ch = '-';
    return s;
  };
  std::string stem = safe(m.texture) + "_" + g(m.water_content_pct) + "pct_" + g(m.penetration_speed_mm_min) + "mm-min";
  if (m.from_trials) stem += "_" + safe(m.method_name) + "-v" + std::to_string(m.method_version);
  return stem;
}

}  // namespace rig::calibration
