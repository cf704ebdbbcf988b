#pragma once
// The rounds of `--precision` (precision.hpp) over twin runs, one loop for rig replay and
// rig sim run: after the seeds asked for, each round runs the further seeds the spread so far
// asks for, until both peaks' seed means reach the goal or the cap of seeds tried.
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "rig/calibration/precision.hpp"
#include "rig/sim/twin.hpp"

namespace rig::calibration {

// The compressive and adhesive peaks' summaries over the runs.
std::pair<common::Summary, common::Summary> peak_summaries(const std::vector<sim::TwinRun>& runs);

// `seeds`: every seed tried so far (runs that failed among them), in order; grows by the seeds
// each round tries, numbered on from the last. `run` runs the given seeds and returns the runs
// that succeeded; `on_round` hears the precision line and the count before each round. With
// the goal off, the runs as they are.
std::vector<sim::TwinRun> add_seeds_to_precision(
    std::vector<sim::TwinRun> runs, std::vector<std::uint64_t>& seeds, const PrecisionGoal& goal,
    const std::function<std::vector<sim::TwinRun>(const std::vector<std::uint64_t>&)>& run,
    const std::function<void(const std::string& precision_line, std::size_t more)>& on_round);

}  // namespace rig::calibration
