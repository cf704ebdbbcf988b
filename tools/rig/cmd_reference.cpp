// rig import-reference: the paper's measured values (shipped, common/reference/) as
// reference series in the database, so calibrate/validate/report work on a fresh install.
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "command_registry.hpp"
#include "rig/common/reference.hpp"
#include "rig/db/store.hpp"
#include "rig/calibration/workflows.hpp"

namespace {

void add_reference_commands(CLI::App& app, rig::cli::GlobalOptions& global) {
  auto* cmd = app.add_subcommand("import-reference",
                                 "Load the paper's Tables 10 (500 mm/min) and 11 (50 mm/min), shipped, and optional "
                                 "further force tables as reference series (peak values, no curves)");
  auto files = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--forces", *files,
                  "more CSV tables shaped like forces_500mm_min.csv (texture,water_content_pct,"
                  "penetration_speed_mm_min,extraction_speed_mm_min,compressive_force_N,adhesive_force_N"
                  "[,compressive_sd_N,adhesive_sd_N,n]), e.g. measurements at another speed")
      ->check(CLI::ExistingFile);
  cmd->callback([files, &global] {
    // All rows or none: every file is parsed and checked before the store is opened, so a
    // bad row anywhere (the error names file, line and column) stores nothing, not even
    // the shipped Tables 10 and 11. import_reference parses them again when it stores them.
    for (const auto& path : *files) {
      std::ifstream in(path);
      if (!in) throw std::runtime_error("import-reference: cannot open '" + path + "'");
      std::stringstream text;
      text << in.rdbuf();
      rig::common::parse_force_table(text.str(), path);
    }
    auto store = rig::db::Store::open(rig::cli::resolve_db_path(global));
    const auto n = rig::calibration::import_reference(store, *files, std::cout);
    std::cout << "import-reference: " << store.list_reference_series().size() << " reference series in "
              << rig::cli::resolve_db_path(global) << " (" << n << " from these files)\n";
  });
}

const bool registered = rig::cli::register_group("import-reference", &add_reference_commands);

}  // namespace
