// rig calibrate: Δγ and f0 per texture x water content (paper eq. 6), stored as a named,
// immutable calibration that becomes the active one.
#include <algorithm>
#include <map>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "command_registry.hpp"
#include "rig/db/store.hpp"
#include "rig/calibration/workflows.hpp"
#include "executor_cli_options.hpp"
#include "twin_cli_options.hpp"

namespace {

// A flat list of option registrations and the callback (~75 lines): one place to read every
// flag of `rig calibrate`.
void add_calibrate_commands(CLI::App& app, rig::cli::GlobalOptions& global) {
  auto* cmd = app.add_subcommand("calibrate",
                                 "Calibrate the twin against the measured peaks: the bed's stiffness (the soil's shear "
                                 "modulus) to the compressive peak, then the surface energy and pull-off force to the "
                                 "adhesion (paper eq. 6)");
  auto o = std::make_shared<rig::calibration::CalibrateOptions>();
  auto no_activate = std::make_shared<bool>(false);
  auto& b = o->search.bounds;
  auto speeds = std::make_shared<std::vector<double>>(1, o->speed_mm_min);
  cmd->add_option("--speed", *speeds,
                  "calibration penetration speed, mm/min (paper: 500); repeated (--speed 50 --speed 500), the fastest is "
                  "the reference at which G is fitted and the others fit the rate law's exponent beta per condition "
                  "(sim/README.md \"Rate law\")")
      ->capture_default_str()->check(CLI::Range(1.0, 1000.0));
  cmd->add_option("--adhesion-target", o->adhesion_target,
                  "with two or more speeds, what dgamma and f0 fit: reference (the fastest speed's adhesion, the "
                  "default) or mean (every speed's)")
      ->transform(CLI::CheckedTransformer(rig::calibration::CalibrateOptions::adhesion_target_names(), CLI::ignore_case));
  cmd->add_option("--seeds", o->seeds, "beds (seeds) per condition, settled once and reused (paper: 10)")->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--first-seed", o->first_seed, "first seed")->capture_default_str();
  cmd->add_option("--name", o->name, "calibration name (default cal-<UTC time>)");
  cmd->add_option("--source", o->source, "measured series: auto (trials, else reference), trials, reference")->capture_default_str()
      ->check(CLI::IsMember({"auto", "trials", "reference"}));
  cmd->add_option("--texture", o->textures, "only these textures (repeatable)");
  cmd->add_option("--dgamma-min", b.surface_energy_min_j_m2, "lower bound of the surface energy, J/m^2 (paper §3.2.2)")->capture_default_str();
  cmd->add_option("--dgamma-max", b.surface_energy_max_j_m2, "upper bound of the surface energy, J/m^2")->capture_default_str();
  cmd->add_option("--f0-min", b.pull_off_min_n, "most tensile pull-off force, N (< 0; paper: -0.15 for EDEM; this twin's default: see workflows.hpp)")->capture_default_str();
  cmd->add_option("--f0-max", b.pull_off_max_n, "least tensile pull-off force, N (< 0; paper: -0.01)")->capture_default_str();
  cmd->add_option("--tolerance", o->search.rel_tol, "stop at this relative error of the seed-mean adhesion")->capture_default_str();
  cmd->add_option("--abs-tolerance", o->search.abs_tol_n, "... or at this absolute error, N")->capture_default_str();
  cmd->add_option("--noise-stop", o->search.noise_stop,
                  "... or when the error is below this many standard errors of the seed mean (with at least "
                  "--noise-stop-min-seeds seeds)")->capture_default_str();
  cmd->add_option("--noise-stop-min-seeds", o->search.noise_stop_min_seeds,
                  "fewest seeds whose standard error the noise stop trusts")->capture_default_str();
  cmd->add_option("--max-evals", o->search.max_evaluations_per_condition,
                  "evaluations (each = all seeds) per condition at most")->capture_default_str()
      ->check(CLI::Range(1, 100));
  auto& k = o->compression;
  cmd->add_flag("--fit-compression,!--no-fit-compression", o->fit_compression,
                "fit the compressive peak by the bed's stiffness before the adhesion (default; --no-fit-compression: "
                "adhesion only, the stiffness stays at the twin's)");
  cmd->add_option("--bed-g-min", k.shear_modulus_min_pa,
                  "lowest soil shear modulus of the compression fit, Pa (calibration/README.md)")->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--bed-g-max", k.shear_modulus_max_pa, "highest soil shear modulus of the compression fit, Pa")
      ->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--compression-tolerance", k.rel_tol, "stop the compression fit at this relative error of the "
                  "seed-mean compressive peak")->capture_default_str();
  cmd->add_option("--max-compression-evals", k.max_evaluations_per_condition,
                  "compression-fit evaluations (each = all seeds, penetration only) per condition at most")
      ->capture_default_str()->check(CLI::Range(1, 100));
  cmd->add_flag("--no-activate", *no_activate, "store the calibration without making it the active one");
  cmd->add_flag("!--no-store-runs", o->store_runs, "do not store every simulation run (only the calibration)");
  rig::cli::add_twin_options(cmd, o->twin, true);
  auto exec = std::make_shared<rig::cli::ExecutorFlags>();
  exec->add(cmd, global);
  cmd->add_option_function<std::string>(
         "--apply-to", [o](const std::string& s) { o->twin.apply_to = rig::calibration::parse_apply_to(s); },
         "contacts that get the calibrated surface energy and f0: soil (particle-particle and particle-tool; "
         "default, see calibration/README.md) or tool (particle-tool only)")
      ->default_str(std::string(rig::calibration::to_string(o->twin.apply_to)))
      ->check(CLI::Validator(
          [](std::string& s) {
            try {
              rig::calibration::parse_apply_to(s);
              return std::string();
            } catch (const std::invalid_argument& e) {
              return std::string(e.what());
            }
          },
          "soil|tool"));
  cmd->callback([o, no_activate, speeds, &global, exec] {
    o->set_speeds(*speeds);
    o->twin.executor = exec->make();
    o->activate = !*no_activate;
    auto store = rig::db::Store::open(rig::cli::resolve_db_path(global));
    rig::calibration::run_calibration(store, *o, std::cout);
    exec->finish();
  });
}

const bool registered = rig::cli::register_group("calibrate", &add_calibrate_commands);

}  // namespace
