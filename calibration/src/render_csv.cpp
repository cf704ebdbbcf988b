// The CSV files the commands write, from the structs their use cases return.
#include <fstream>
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
                             const std::vector<std::uint64_t>& seeds, const std::string& path) {
  std::ofstream f(path);
  common::CsvWriter w(f);
  w.row({"source", "seed", "t_s", "displacement_mm", "force_n", "phase"});
  for (const auto& s : measured)
    w.row({"measured", "", common::csv_number(s.t_s), common::csv_number(s.displacement_mm),
           common::csv_number(s.force_n), std::string(common::to_string(s.phase))});
  for (std::size_t k = 0; k < curves.size(); ++k)
    for (const auto& s : curves[k])
      w.row({"dem", std::to_string(seeds[k]), common::csv_number(s.t_s), common::csv_number(s.displacement_mm),
             common::csv_number(s.force_n), std::string(common::to_string(s.phase))});
}

}  // namespace rig::calibration
