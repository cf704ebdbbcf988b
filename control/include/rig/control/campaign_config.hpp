#pragma once
// [campaign] of rigd's configuration: the defaults of `rig calibrate | validate | replay`'s
// executor flags and of `rig campaign` (campaign/README.md "On a real cluster"). rigd reads
// and checks the section but does not use it. Unset keys stay empty: the flag's own default.
#include <optional>
#include <string>
#include <vector>

namespace rig::control {

struct CampaignConfig {
  std::optional<std::string> executor;       // "local" | "slurm"
  std::optional<std::string> campaign_root;  // shared folder every node sees
  std::optional<std::string> partition, account;
  std::optional<int> time_limit_min;         // sbatch --time of one run
  std::optional<int> max_array_size;         // elements per sbatch at most
  std::optional<std::vector<std::string>> sbatch_options;  // passed as given, e.g. "--qos=short"
  std::optional<int> retries;                // resubmissions of a run that ended without a result
  std::optional<std::string> rig_binary;     // the rig executable on the compute nodes
};

}  // namespace rig::control
