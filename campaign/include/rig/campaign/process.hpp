#pragma once
// Running the Slurm client commands (sbatch, squeue, scancel) without a shell: argv in,
// exit status and standard output back.
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace rig::campaign {

struct CommandResult {
  int exit_code = -1;   // -1: could not be started (not installed)
  std::string out;      // standard output
  std::string err;      // standard error
};
CommandResult run_command(const std::vector<std::string>& argv);

// The array elements ("JOB_INDEX") of these jobs that squeue lists (pending, running,
// completing). nullopt when squeue fails for another reason than a job the controller has
// forgotten (it is busy or down): ask again later.
std::optional<std::set<std::string>> squeue_live(const std::set<std::string>& job_ids);

}  // namespace rig::campaign
