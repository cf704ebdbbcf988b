// rig campaign list|show|cancel|resume: campaigns of the Slurm executor in their shared
// folder (campaign/README.md), and `rig sim task IN OUT`, the worker every array element runs.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "command_registry.hpp"
#include "rig/campaign/manifest.hpp"
#include "rig/campaign/task.hpp"

namespace {

std::string campaign_folder(const std::string& root, const std::string& id) {
  if (root.empty()) throw std::invalid_argument("no campaign folder: --campaign-root DIR or $RIG_CAMPAIGN_ROOT");
  const std::string folder = root + "/" + id;
  if (!std::filesystem::exists(rig::campaign::manifest_path(folder)))
    throw std::invalid_argument("no campaign '" + id + "' in " + root);
  return folder;
}

void print_status(const std::string& id, const std::string& folder) {
  const auto m = rig::campaign::read_manifest(folder);
  const auto s = rig::campaign::campaign_status(folder);
  std::printf("%-32s %-9s tasks %zu  done %zu (failed runs %zu)  running %zu  pending %zu  wall %.0f s  cpu %.3f h%s\n",
              id.c_str(), m.state.c_str(), s.tasks, s.done, s.failed_runs, s.running, s.pending, s.wall_s, s.cpu_hours,
              s.bad_results ? ("  BAD result files " + std::to_string(s.bad_results)).c_str() : "");
}

void show(const std::string& folder) {
  const auto m = rig::campaign::read_manifest(folder);
  print_status(m.id, folder);
  std::cout << "folder  " << folder << "\ncommand";
  for (const auto& a : m.command) std::cout << " " << a;
  std::cout << "\njobs   ";
  for (const auto& j : m.jobs) std::cout << " " << j.id << "(" << j.tasks << ")";
  std::cout << "\n";
}

// The recorded command again, in its folder, with --campaign ID: finished tasks are read
// from their result files, queued ones followed, only the missing ones submitted.
[[noreturn]] void resume(const std::string& root, const std::string& id) {
  const auto m = rig::campaign::read_manifest(campaign_folder(root, id));
  std::vector<std::string> argv = {"/proc/self/exe"};
  argv.insert(argv.end(), m.command.begin(), m.command.end());
  auto given = [&](const std::string& flag) {
    for (const auto& a : m.command)
      if (a == flag || a.rfind(flag + "=", 0) == 0) return true;
    return false;
  };
  if (!given("--campaign")) argv.insert(argv.end(), {"--campaign", id});
  if (!given("--campaign-root")) argv.insert(argv.end(), {"--campaign-root", root});
  if (!m.cwd.empty() && ::chdir(m.cwd.c_str()) != 0) throw std::runtime_error("cannot enter " + m.cwd);
  std::vector<char*> c;
  for (auto& a : argv) c.push_back(a.data());
  c.push_back(nullptr);
  ::execv(c[0], c.data());
  throw std::runtime_error("cannot run the campaign's command again");
}

void add_campaign_commands(CLI::App& app, rig::cli::GlobalOptions& global) {
  auto* cmd = app.add_subcommand("campaign", "Slurm campaigns: list, show ID, resume ID, cancel ID");
  cmd->require_subcommand(1);
  auto root = std::make_shared<std::string>();
  if (const char* r = std::getenv("RIG_CAMPAIGN_ROOT")) *root = r;
  cmd->add_option("--campaign-root", *root,
                  "shared folder of the campaigns (default: the rigd config's [campaign] campaign_root, "
                  "else $RIG_CAMPAIGN_ROOT)");
  // Read when a subcommand runs (the config is read by then): --campaign-root, else the config's.
  auto root_dir = [cmd, root, &global]() -> std::string {
    if (cmd->count("--campaign-root") == 0 && global.campaign.campaign_root) return *global.campaign.campaign_root;
    return *root;
  };
  auto id = std::make_shared<std::string>();
  cmd->add_subcommand("list", "every campaign: state, tasks done/running/failed, wall time, CPU hours")->callback([root_dir] {
    const std::string dir = root_dir();
    for (const auto& c : rig::campaign::campaign_ids(dir)) print_status(c, dir + "/" + c);
  });
  auto* s = cmd->add_subcommand("show", "one campaign: its counts, command and Slurm jobs");
  s->add_option("id", *id, "campaign id")->required();
  s->callback([root_dir, id] { show(campaign_folder(root_dir(), *id)); });
  auto* c = cmd->add_subcommand("cancel", "scancel every job the campaign submitted");
  c->add_option("id", *id, "campaign id")->required();
  c->callback([root_dir, id] {
    rig::campaign::cancel_campaign(campaign_folder(root_dir(), *id));
    std::cout << "campaign " << *id << " cancelled\n";
  });
  auto* r = cmd->add_subcommand("resume", "run the campaign's command again: what finished is collected, the rest submitted");
  r->add_option("id", *id, "campaign id")->required();
  r->callback([root_dir, id] { resume(root_dir(), *id); });
}

const bool registered = rig::cli::register_group("campaign", &add_campaign_commands);

}  // namespace
