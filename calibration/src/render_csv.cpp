// The CSV files the commands write, from the structs their use cases return.
#include <fstream>
#include <utility>
#include <stdexcept>

#include "rig/common/csv.hpp"
#include "rig/calibration/render.hpp"

namespace rig::calibration {

void write_validation_csv(const ValidationReport& rep, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  write_validation_csv(rep, f);
}

void write_validation_csv(const ValidationReport& rep, std::ostream& os) {
  common::CsvWriter w(os);
  w.row({"texture", "water_content_pct", "penetration_speed_mm_min", "source", "surface_energy_j_m2",
         "pull_off_force_n", "adhesive_exp_n", "adhesive_sim_mean_n", "adhesive_sim_sd_n", "compressive_exp_n",
         "compressive_sim_mean_n", "compressive_sim_sd_n", "in_sample"});
  for (const auto& r : rep.rows)
    w.row({r.measured.texture, common::csv_number(r.measured.water_content_pct),
           common::csv_number(r.measured.penetration_speed_mm_min), r.measured.source,
           common::csv_number(r.tool.surface_energy_j_m2), common::csv_number(r.tool.pull_off_force_n),
           common::csv_number(r.measured.adhesive_n.mean), common::csv_number(r.adhesive_sim.mean),
           common::csv_number(r.adhesive_sim.sd), common::csv_number(r.measured.compressive_n.mean),
           common::csv_number(r.compressive_sim.mean), common::csv_number(r.compressive_sim.sd),
           rep.in_sample ? "yes" : "no"});
}

void write_replay_curves_csv(const common::Curve& measured, const std::vector<common::Curve>& curves,
                             const std::vector<std::uint64_t>& seeds, const TwinEnvelope& envelope,
                             const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  common::CsvWriter w(f);
  w.row({"source", "seed", "t_s", "displacement_mm", "force_n", "phase"});
  for (const auto& s : measured)
    w.row({"measured", "", common::csv_number(s.t_s), common::csv_number(s.displacement_mm),
           common::csv_number(s.force_n), std::string(common::to_string(s.phase))});
  for (std::size_t k = 0; k < curves.size(); ++k)
    for (const auto& s : curves[k])
      w.row({"dem", std::to_string(seeds[k]), common::csv_number(s.t_s), common::csv_number(s.displacement_mm),
             common::csv_number(s.force_n), std::string(common::to_string(s.phase))});
  const std::pair<common::Phase, const report::DepthEnvelope*> branches[] = {
      {common::Phase::penetration, &envelope.penetration}, {common::Phase::extraction, &envelope.extraction}};
  for (const auto& [phase, e] : branches)
    for (const auto& [source, forces] : {std::pair{"dem-min", &e->min_n}, std::pair{"dem-max", &e->max_n},
                                         std::pair{"dem-mean", &e->mean_n}})
      for (std::size_t i = 0; i < e->depth_mm.size(); ++i)
        w.row({source, "", "", common::csv_number(e->depth_mm[i]), common::csv_number((*forces)[i]),
               std::string(common::to_string(phase))});
}

void write_replay_comparison_csv(const ReplayReport& rep, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  write_replay_comparison_csv(rep, f);
}

void write_replay_comparison_csv(const ReplayReport& rep, std::ostream& os) {
  common::CsvWriter w(os);
  w.row({"trial_id", "phase", "seeds", "grid_step_mm", "grid_from_mm", "grid_to_mm", "measured_points",
         "rmse_vs_seed_mean_n", "measured_peak_n", "simulated_peak_mean_n", "simulated_peak_sd_n"});
  const auto& env = rep.envelope;
  struct Row {
    const char* phase;
    const report::DepthEnvelope& e;
    const PhaseRmse& rmse;
    double measured_peak, sim_mean, sim_sd;
  };
  for (const Row& r : {Row{"penetration", env.penetration, env.penetration_rmse, rep.measured.compressive_n,
                           rep.compressive_sim.mean, rep.compressive_sim.sd},
                       Row{"extraction", env.extraction, env.extraction_rmse, rep.measured.adhesive_n,
                           rep.adhesive_sim.mean, rep.adhesive_sim.sd}}) {
    const bool any = !r.e.depth_mm.empty();
    w.row({std::to_string(rep.trial_id), r.phase, std::to_string(r.e.curves), common::csv_number(kEnvelopeStep_mm),
           any ? common::csv_number(r.e.depth_mm.front()) : "", any ? common::csv_number(r.e.depth_mm.back()) : "",
           std::to_string(r.rmse.points), r.rmse.points ? common::csv_number(r.rmse.rmse_n) : "",
           common::csv_number(r.measured_peak), common::csv_number(r.sim_mean), common::csv_number(r.sim_sd)});
  }
}

}  // namespace rig::calibration
