// rig replay TRIAL: the stored trial replayed in the twin with the active calibration.
#include <iostream>
#include <memory>

#include "command_registry.hpp"
#include "rig/db/store.hpp"
#include "rig/calibration/workflows.hpp"
#include "executor_cli_options.hpp"
#include "twin_cli_options.hpp"

namespace {

void add_replay_commands(CLI::App& app, rig::cli::GlobalOptions& global) {
  auto* cmd = app.add_subcommand("replay", "Replay a stored trial in the DEM twin and compare (peaks, curve RMSE, overlay SVG)");
  struct Args {
    long long trial = 0;
    rig::calibration::ReplayOptions o;
    double speedup = 0;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("trial", a->trial, "trial id (see `rig trials`)")->required();
  cmd->add_option("--seeds", a->o.seeds, "number of beds (seeds), run in parallel")->check(CLI::Range(1, 1000));
  cmd->add_option("--first-seed", a->o.first_seed, "first seed (then +1, +2, ...)");
  cmd->add_option("--calibration", a->o.calibration, "calibration name (default: the active one)");
  cmd->add_option("--out", a->o.out_dir, "directory for the overlay SVG and curves CSV (default $RIG_HOME/exports/replay-ID)");
  rig::cli::add_twin_options(cmd, a->o.twin, false);
  rig::cli::add_precision_options(cmd, a->o.precision);
  auto exec = std::make_shared<rig::cli::ExecutorFlags>();
  exec->add(cmd, global);
  cmd->add_option("--extraction-speedup", a->speedup,
                  "quasi-static extraction speed-up (default: the one the calibration used)")
      ->check(CLI::Range(1.0, 1000.0));
  cmd->callback([a, &global, exec] {
    a->o.twin.executor = exec->make();
    if (a->speedup > 0) {
      a->o.twin.extraction_speedup = a->speedup;
      a->o.speedup_from_calibration = false;
    }
    auto store = rig::db::Store::open(rig::cli::resolve_db_path(global));
    rig::calibration::replay_trial(store, a->trial, a->o, std::cout);
    exec->finish();
  });
}

const bool registered = rig::cli::register_group("replay", &add_replay_commands);

}  // namespace
