#include "rig/campaign/slurm_executor.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <spdlog/spdlog.h>
#include <stdexcept>
#include <thread>

#include "rig/campaign/atomic_file.hpp"
#include "rig/campaign/process.hpp"

namespace rig::campaign {
namespace fs = std::filesystem;


namespace {

std::string default_id() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[48];
  std::strftime(buf, sizeof buf, "c-%Y%m%dT%H%M%SZ", &tm);
  return std::string(buf) + "-" + std::to_string(::getpid());
}

std::string self_executable() {
  std::error_code ec;
  const auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("rig") : p.string();
}

// argv of this process without argv[0], for `rig campaign resume`.
std::vector<std::string> self_command() {
  std::vector<std::string> argv;
  const std::string all = read_file("/proc/self/cmdline");
  for (std::size_t pos = 0; pos < all.size();) {
    const auto end = all.find('\0', pos);
    argv.push_back(all.substr(pos, end - pos));
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  if (!argv.empty()) argv.erase(argv.begin());
  return argv;
}

// Refuses a folder it cannot write before anything is submitted (a worker writing its
// result would fail the same way, after queueing).
void check_writable(const std::string& folder) {
  const std::string probe = (fs::path(folder) / ".write-probe").string();
  try {
    write_file_atomic(probe, "ok\n");
  } catch (const std::exception& e) {
    throw std::runtime_error("campaign folder '" + folder + "' is not writable (" + e.what() +
                             "): nothing was submitted");
  }
  fs::remove(probe);
}

// The worker script every array element runs: line N+1 of the round file is its task hash.
std::string job_script(const std::string& rig, const std::string& folder) {
  return "#!/bin/sh\n"
         "# rig campaign worker (written by rig): array element N runs the task on line N+1 of $1.\n"
         "set -eu\n"
         "hash=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" \"$1\")\n"
         "exec '" + rig + "' sim task '" + folder + "/tasks/'\"$hash\".json '" + folder + "/results/'\"$hash\".json\n";
}

std::string random_token() {
  std::random_device rd;
  std::uniform_int_distribution<unsigned> hex(0, 15);
  std::string token;
  for (int i = 0; i < 16; ++i) token += "0123456789abcdef"[hex(rd)];
  return token;
}

std::string element_name(const std::string& job, int index) { return job + "_" + std::to_string(index); }

}  // namespace

SlurmExecutor::SlurmExecutor(SlurmConfig config) : config_(std::move(config)) {
  if (config_.campaign_root.empty()) throw std::runtime_error("the slurm executor needs a campaign folder (--campaign-root)");
  if (config_.poll_interval_s < 1.0) config_.poll_interval_s = 1.0;  // do not hammer slurmctld
  if (config_.max_array_size < 1) config_.max_array_size = 1;
  if (config_.rig_binary.empty()) config_.rig_binary = self_executable();
  if (config_.campaign_id.empty()) config_.campaign_id = default_id();
  folder_ = (fs::path(config_.campaign_root) / config_.campaign_id).string();
  std::error_code ec;
  for (const char* sub : {"", "tasks", "results", "rounds", "logs"}) fs::create_directories(fs::path(folder_) / sub, ec);
  check_writable(folder_);
  if (fs::exists(manifest_path(folder_))) {
    manifest_ = read_manifest(folder_);
    rounds_ = manifest_.jobs.size();
    spdlog::info("campaign {}: resuming ({} jobs submitted before)", manifest_.id, manifest_.jobs.size());
  } else {
    manifest_.id = config_.campaign_id;
    manifest_.command = config_.command.empty() ? self_command() : config_.command;
    manifest_.cwd = fs::current_path().string();
    manifest_.created_unix_s = unix_now_s();
  }
  manifest_.state = "running";
  write_manifest(folder_, manifest_);
  write_file_atomic(folder_ + "/job.sh", job_script(config_.rig_binary, folder_));
  fs::permissions(folder_ + "/job.sh", fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                           fs::perms::others_read | fs::perms::others_exec);
}

std::string SlurmExecutor::result_path(const std::string& hash) const { return folder_ + "/results/" + hash + ".json"; }

std::vector<std::string> SlurmExecutor::placement_options() const {
  std::vector<std::string> argv;
  if (!config_.partition.empty()) argv.push_back("--partition=" + config_.partition);
  if (!config_.account.empty()) argv.push_back("--account=" + config_.account);
  argv.insert(argv.end(), config_.sbatch_options.begin(), config_.sbatch_options.end());
  return argv;
}

// Refuses a folder the compute nodes do not see before any task is submitted: a folder on
// the head node's local disk is writable here (check_writable) but every worker would fail
// to read its task, after queueing. One job with the campaign's own partition, account and
// options (so it lands where the tasks would) tests for a file only the head node has just
// written, under a random name so a stale copy cannot pass.
void SlurmExecutor::check_shared() {
  const std::string probe = folder_ + "/.share-probe-" + random_token();
  write_file_atomic(probe, "ok\n");
  std::vector<std::string> argv = {"sbatch", "--wait", "--parsable", "--output=/dev/null",
                                   "--job-name=rig-probe-" + manifest_.id, "--time=1", "--ntasks=1",
                                   "--cpus-per-task=1"};
  const auto placement = placement_options();
  argv.insert(argv.end(), placement.begin(), placement.end());
  argv.push_back("--wrap=test -f '" + probe + "'");
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_command(argv);
  std::error_code ec;
  fs::remove(probe, ec);
  const std::string job = r.out.substr(0, r.out.find_first_of(";\n"));
  spdlog::debug("campaign {}: probe job {} took {:.2f} s (exit {})", manifest_.id, job,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), r.exit_code);
  // Ctrl-C reaches sbatch --wait too (it exits non-zero, the job stays queued): that is not
  // an unshared folder.
  if (config_.interrupted && config_.interrupted()) {
    if (!job.empty()) run_command({"scancel", job});
    throw std::runtime_error("interrupted: campaign " + manifest_.id + " stopped during its probe job (scancel)");
  }
  if (r.exit_code == 0) return;
  if (job.empty())  // sbatch refused the job itself: nothing ran
    throw std::runtime_error("sbatch failed (exit " + std::to_string(r.exit_code) + "): " + r.err + r.out);
  throw std::runtime_error("campaign folder '" + folder_ + "' is not visible from the compute nodes (the probe job " +
                           job + " could not read " + probe +
                           "): put --campaign-root on a file system every node mounts; nothing was submitted");
}

// One sbatch --array per max_array_size elements; each gets its job id and index. The first
// call checks that the compute nodes see the folder.
std::vector<SlurmExecutor::Element> SlurmExecutor::submit(std::vector<Element> elements) {
  if (!elements.empty() && !shared_checked_) {
    check_shared();
    shared_checked_ = true;
  }
  for (std::size_t first = 0; first < elements.size(); first += config_.max_array_size) {
    const std::size_t n = std::min(config_.max_array_size, elements.size() - first);
    const std::string list = folder_ + "/rounds/round-" + std::to_string(++rounds_) + ".txt";
    std::string lines;
    for (std::size_t i = 0; i < n; ++i) lines += elements[first + i].hash + "\n";
    write_file_atomic(list, lines);
    std::vector<std::string> argv = {"sbatch", "--parsable", "--array=0-" + std::to_string(n - 1),
                                     "--job-name=rig-" + manifest_.id, "--output=" + folder_ + "/logs/%A_%a.out",
                                     "--time=" + std::to_string(config_.time_limit_min), "--ntasks=1",
                                     "--cpus-per-task=1"};
    const auto placement = placement_options();
    argv.insert(argv.end(), placement.begin(), placement.end());
    argv.push_back(folder_ + "/job.sh");
    argv.push_back(list);
    const auto r = run_command(argv);
    if (r.exit_code != 0)
      throw std::runtime_error("sbatch failed (exit " + std::to_string(r.exit_code) + "): " + r.err + r.out);
    const std::string job = r.out.substr(0, r.out.find_first_of(";\n"));
    const double now = unix_now_s();
    for (std::size_t i = 0; i < n; ++i) {
      auto& e = elements[first + i];
      e.job = job;
      e.array_index = static_cast<int>(i);
      e.submitted_unix_s = now;
      ++e.attempts;
    }
    manifest_.jobs.push_back({job, list, n, now});
    write_manifest(folder_, manifest_);
    spdlog::info("campaign {}: job {} submitted ({} tasks)", manifest_.id, job, n);
  }
  return elements;
}

// A resumed campaign: elements of earlier jobs that are still queued or running are
// followed, not submitted again.
std::vector<SlurmExecutor::Element> SlurmExecutor::adopt_running(const std::vector<std::string>& hashes) {
  std::vector<Element> adopted;
  if (manifest_.jobs.empty()) return adopted;
  std::set<std::string> jobs;
  for (const auto& j : manifest_.jobs) jobs.insert(j.id);
  const auto live = squeue_live(jobs);
  if (!live) return adopted;
  std::map<std::string, std::size_t> wanted;
  for (std::size_t k = 0; k < hashes.size(); ++k) wanted.emplace(hashes[k], k);
  for (const auto& j : manifest_.jobs) {
    std::error_code ec;
    if (!fs::exists(j.list_file, ec)) continue;
    const std::string lines = read_file(j.list_file);
    int index = 0;
    for (std::size_t pos = 0; pos < lines.size(); ++index) {
      const auto end = lines.find('\n', pos);
      const std::string hash = lines.substr(pos, end - pos);
      pos = end == std::string::npos ? lines.size() : end + 1;
      const auto it = wanted.find(hash);
      if (it == wanted.end() || !live->count(element_name(j.id, index))) continue;
      adopted.push_back({it->second, hash, j.id, index, 1, j.submitted_unix_s});
      wanted.erase(it);
    }
  }
  return adopted;
}

// Sleeps up to one poll interval, less when `ready` (a result file appeared: merging it
// does not wait for the next squeue); false (after scancel) when the user interrupted.
bool SlurmExecutor::wait_interval(const std::function<bool()>& ready) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(config_.poll_interval_s);
  while (std::chrono::steady_clock::now() < until) {
    if (config_.interrupted && config_.interrupted()) {
      cancel();
      return false;
    }
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return true;
}

void SlurmExecutor::cancel() {
  cancel_campaign(folder_);
  manifest_.state = "cancelled";
}

// The scheduler's share (bench-campaign.sh reads this line): submit -> worker start and
// worker end -> merged here, against the run itself.
void SlurmExecutor::finish(const std::string& state) {
  manifest_.state = state;
  write_manifest(folder_, manifest_);
  if (timings_.empty()) return;
  double queue = 0, run = 0, merge = 0, queue_max = 0, merge_max = 0;
  for (const auto& t : timings_) {
    queue += t.queue_s;
    run += t.run_s;
    merge += t.merge_s;
    queue_max = std::max(queue_max, t.queue_s);
    merge_max = std::max(merge_max, t.merge_s);
  }
  const double n = static_cast<double>(timings_.size());
  spdlog::info("campaign {}: {} tasks; per task: run {:.2f} s, submit->start {:.2f} s (max {:.2f}), "
               "end->merge {:.2f} s (max {:.2f})",
               manifest_.id, timings_.size(), run / n, queue / n, queue_max, merge / n, merge_max);
}

}  // namespace rig::campaign
