#pragma once
// --executor local|slurm and the Slurm back end's flags, shared by `rig calibrate`,
// `validate` and `replay` (campaign/README.md). A flag not given takes its value from the
// rigd config's [campaign] section (--config or the system config), else its own default.
// With slurm, Ctrl-C (SignalPipe) cancels what the campaign submitted (scancel) before the
// command ends.
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>

#include "command_registry.hpp"
#include "rig/campaign/slurm_executor.hpp"
#include "signal_pipe.hpp"

namespace rig::cli {

struct ExecutorFlags {
  std::string executor = "local";
  campaign::SlurmConfig slurm;
  std::shared_ptr<campaign::SlurmExecutor> active;
  std::shared_ptr<SignalPipe> signals;

  void add(CLI::App* cmd, const GlobalOptions& global) {
    cmd_ = cmd;
    global_ = &global;
    if (const char* root = std::getenv("RIG_CAMPAIGN_ROOT")) slurm.campaign_root = root;
    cmd->add_option("--executor", executor, "where the twin runs go: local (this machine's threads) or slurm")
        ->check(CLI::IsMember({"local", "slurm"}))->capture_default_str();
    cmd->add_option("--campaign-root", slurm.campaign_root,
                    "slurm: shared folder of the campaigns, seen by every node (default $RIG_CAMPAIGN_ROOT)");
    cmd->add_option("--campaign", slurm.campaign_id, "slurm: campaign id (default c-<UTC time>-<pid>; an existing one resumes)");
    cmd->add_option("--partition", slurm.partition, "slurm: sbatch --partition");
    cmd->add_option("--account", slurm.account, "slurm: sbatch --account");
    cmd->add_option("--time-limit-min", slurm.time_limit_min, "slurm: time limit of one run, minutes")->capture_default_str();
    cmd->add_option("--max-array-size", slurm.max_array_size, "slurm: array elements per sbatch at most")->capture_default_str();
    cmd->add_option("--sbatch-option", slurm.sbatch_options, "slurm: extra sbatch option, e.g. --qos=short (repeatable)");
    cmd->add_option("--retries", slurm.retries, "slurm: resubmissions of a run that ended without a result")->capture_default_str();
    cmd->add_option("--rig-binary", slurm.rig_binary, "slurm: the rig executable on the compute nodes (default: this one)");
  }

  // Null for local (the twin's own threads, as before); the Slurm executor otherwise.
  std::shared_ptr<campaign::Executor> make() {
    take_config_defaults();
    if (executor != "slurm") return nullptr;
    signals = std::make_shared<SignalPipe>();
    auto pipe = signals;
    slurm.interrupted = [pipe] { return pipe->take().has_value(); };
    active = std::make_shared<campaign::SlurmExecutor>(slurm);
    std::cerr << "campaign " << active->id() << ": " << active->folder() << "\n";
    return active;
  }
  void finish() {
    if (active) active->finish("done");
  }

 private:
  CLI::App* cmd_ = nullptr;
  const GlobalOptions* global_ = nullptr;

  // The [campaign] value of every flag not on the command line.
  void take_config_defaults() {
    const control::CampaignConfig& c = global_->campaign;
    auto take = [this](const char* flag, const auto& from, auto& to) {
      if (from && cmd_->count(flag) == 0) to = static_cast<std::remove_reference_t<decltype(to)>>(*from);
    };
    take("--executor", c.executor, executor);
    take("--campaign-root", c.campaign_root, slurm.campaign_root);
    take("--partition", c.partition, slurm.partition);
    take("--account", c.account, slurm.account);
    take("--time-limit-min", c.time_limit_min, slurm.time_limit_min);
    take("--max-array-size", c.max_array_size, slurm.max_array_size);
    take("--sbatch-option", c.sbatch_options, slurm.sbatch_options);
    take("--retries", c.retries, slurm.retries);
    take("--rig-binary", c.rig_binary, slurm.rig_binary);
  }
};

}  // namespace rig::cli
