#include "rig/calibration/seeds_to_precision.hpp"

#include <algorithm>

namespace rig::calibration {

std::pair<common::Summary, common::Summary> peak_summaries(const std::vector<sim::TwinRun>& runs) {
  std::vector<double> comp, adh;
  for (const auto& r : runs) {
    comp.push_back(r.peaks.compressive_n);
    adh.push_back(r.peaks.adhesive_n);
  }
  return {common::summarize(comp), common::summarize(adh)};
}

std::vector<sim::TwinRun> add_seeds_to_precision(
    std::vector<sim::TwinRun> runs, std::vector<std::uint64_t>& seeds, const PrecisionGoal& goal,
    const std::function<std::vector<sim::TwinRun>(const std::vector<std::uint64_t>&)>& run,
    const std::function<void(const std::string&, std::size_t)>& on_round) {
  for (int round = 0; goal.active() && round < 8 && !seeds.empty() && seeds.size() < goal.max_seeds; ++round) {
    const auto [comp, adh] = peak_summaries(runs);
    const std::size_t want = seeds_wanted(comp, adh, goal);
    if (want <= runs.size()) break;
    std::vector<std::uint64_t> more;
    while (seeds.size() < goal.max_seeds && more.size() < want - runs.size()) {
      more.push_back(seeds.back() + 1);
      seeds.push_back(seeds.back() + 1);
    }
    on_round(describe_precision(comp, adh, goal), more.size());
    for (auto& r : run(more)) runs.push_back(std::move(r));
  }
  return runs;
}

}  // namespace rig::calibration
