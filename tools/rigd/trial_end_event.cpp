#include "trial_end_event.hpp"

#include <spdlog/spdlog.h>

#include <exception>
#include <nlohmann/json.hpp>

#include "json_line.hpp"
#include "rig/control/records_json.hpp"

namespace rig::rigd {

std::string finished_event(db::Store& store, const TrialEnd& e) {
  nlohmann::json ev{{"event", "finished"}, {"trial_id", e.id}, {"status", e.status}, {"reason", e.reason},
                    {"compressive_n", nullable(e.compressive_n)}, {"adhesive_n", nullable(e.adhesive_n)},
                    {"force_samples", e.force_samples}, {"position_samples", e.position_samples}};
  if (e.committed) {
    try {
      if (const auto t = store.trial(e.id)) ev["trial"] = nlohmann::json(control::trial_json(store, *t));
    } catch (const std::exception& ex) {
      spdlog::error("trial {}: its record is left out of the finished event: {}", e.id, ex.what());
    }
  }
  return json_line(ev);
}

}  // namespace rig::rigd
