// rig trial exclude|include: take a trial out of the statistics (rig series, calibration,
// validation) and put it back. Admin actions: each is an appended row of the database's
// trial_exclusions table and an audit entry with the caller, so they run as rigd's user
// (README "Who may write the database"); the trial, its samples and results stay stored.
#include <iostream>
#include <memory>

#include "command_registry.hpp"
#include "field_text.hpp"
#include "input_checks.hpp"
#include "rig/db/store.hpp"

namespace {

struct ExclusionArgs {
  rig::db::Id id = 0;
  std::string reason;
  std::string operator_name;
};

void print(const rig::db::ExclusionRecord& x) {
  std::cout << "trial " << x.trial_id << (x.excluded ? " excluded: " : " included again")
            << rig::cli::shown(x.excluded ? x.reason : (x.reason.empty() ? "" : ": " + x.reason)) << ", by "
            << rig::cli::shown(x.caller.user) << ", "
            << x.at << "\n"
            << (x.excluded ? "  stays stored and listed; left out of rig series, rig calibrate and rig validate\n"
                           : "  counts again in rig series, rig calibrate and rig validate\n");
}

CLI::App* add_command(CLI::App* trial, const char* name, const char* what, bool reason_required,
                      const std::shared_ptr<ExclusionArgs>& args) {
  auto* cmd = trial->add_subcommand(name, what);
  cmd->add_option("id", args->id, "trial id")->required();
  auto* reason = cmd->add_option("--reason", args->reason,
                                 "why (stored with the decision and in the audit log; one line, at most " +
                                     std::to_string(rig::common::kMaxReasonChars) + " characters)");
  reason->check(rig::cli::single_line_text(rig::common::kMaxReasonChars));
  if (reason_required) {
    reason->required();
    // A reason of blanks says nothing: refused as a usage error, like a missing one.
    reason->check([](const std::string& v) {
      return v.find_first_not_of(" \t\r\n") == std::string::npos ? std::string("must not be blank") : std::string();
    });
  }
  cmd->add_option("--operator", args->operator_name, "who decided (audit log; default: the OS user)")
      ->check(rig::cli::single_line_text(rig::common::kMaxNameChars));
  return cmd;
}

void add_trial_commands(CLI::App& app, rig::cli::GlobalOptions& global) {
  auto* trial = app.add_subcommand("trial", "Correct a trial's record: exclude it from the statistics, include it again");
  trial->require_subcommand(1);
  auto ex = std::make_shared<ExclusionArgs>();
  add_command(trial, "exclude", "Leave a trial out of rig series, calibration and validation (it stays stored)", true,
              ex)
      ->callback([ex, &global] {
        auto store = rig::db::Store::open(rig::cli::resolve_db_path(global));
        store.set_operator(ex->operator_name);
        print(store.exclude_trial(ex->id, ex->reason));
      });
  auto in = std::make_shared<ExclusionArgs>();
  add_command(trial, "include", "Count an excluded trial again", false, in)->callback([in, &global] {
    auto store = rig::db::Store::open(rig::cli::resolve_db_path(global));
    store.set_operator(in->operator_name);
    print(store.include_trial(in->id, in->reason));
  });
}

const bool registered = rig::cli::register_group("trial", &add_trial_commands);

}  // namespace
