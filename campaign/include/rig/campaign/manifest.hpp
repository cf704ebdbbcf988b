#pragma once
// A campaign's folder on the shared path and its manifest.json: the command that started it
// (what `rig campaign resume` runs again), the Slurm jobs it submitted, its state. Tasks and
// results are files named by task hash (tasks/H.json, results/H.json), so a resumed
// campaign finds what finished and submits only what is missing.
#include <string>
#include <vector>

namespace rig::campaign {

struct JobRecord {
  std::string id;              // Slurm job id of one sbatch --array
  std::string list_file;       // its round file: line N = task hash of array element N
  std::size_t tasks = 0;
  double submitted_unix_s = 0;
};

struct Manifest {
  std::string id;
  std::string state = "running";      // running, done, failed, cancelled
  std::vector<std::string> command;   // argv of the rig command (argv[0] dropped)
  std::string cwd;
  double created_unix_s = 0, updated_unix_s = 0;
  std::vector<JobRecord> jobs;
};

std::string manifest_path(const std::string& folder);
Manifest read_manifest(const std::string& folder);    // throws std::runtime_error naming the file
void write_manifest(const std::string& folder, Manifest m);  // atomically; sets updated_unix_s

// The campaigns under a root folder (sub-folders with a manifest), oldest first.
std::vector<std::string> campaign_ids(const std::string& root);

struct CampaignStatus {
  std::size_t tasks = 0, done = 0, failed_runs = 0, running = 0, pending = 0;
  std::size_t bad_results = 0;  // result files that do not parse (a run reading them stops)
  double wall_s = 0;       // created -> last update (or now while running)
  double cpu_hours = 0;    // sum of the finished tasks' worker wall time (one CPU each)
};
// Counts from the folder's files and, for what is not finished, squeue.
CampaignStatus campaign_status(const std::string& folder);

// scancel of every job the campaign submitted; its state becomes "cancelled".
void cancel_campaign(const std::string& folder);

double unix_now_s();

}  // namespace rig::campaign
