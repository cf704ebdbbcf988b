// rig report: CSV tables (Tables 10, 12, 13 shapes) and SVG figures (Figs. 7, 10, overlays,
// the trials and their replicate series). --measured: the lab's measurements only.
#include <iostream>
#include <memory>

#include "command_registry.hpp"
#include "rig/db/store.hpp"
#include "rig/calibration/workflows.hpp"

namespace {

void add_report_commands(CLI::App& app, rig::cli::GlobalOptions& global) {
  auto* cmd = app.add_subcommand("report", "Write the report: measured and calibrated tables (CSV), figures (SVG), index.html");
  auto o = std::make_shared<rig::calibration::ReportOptions>();
  cmd->add_option("--out", o->out_dir, "output directory (default $RIG_HOME/exports/report)");
  auto* cal = cmd->add_option("--calibration", o->calibration, "calibration name (default: the active one, if any)");
  cmd->add_flag("--measured", o->measured_only,
                "the measured part only (per-condition tables, trial and series figures): no calibration needed")
      ->excludes(cal);
  cmd->callback([o, &global] {
    auto store = rig::db::Store::open(rig::cli::resolve_db_path(global), rig::db::OpenMode::read_only);
    rig::calibration::write_report(store, *o, std::cout);
  });
}

const bool registered = rig::cli::register_group("report", &add_report_commands);

}  // namespace
