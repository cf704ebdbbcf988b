#pragma once
// The text and CSV the commands print and write, from the structs the use cases return
// (workflows.hpp): the computing is in calibrate.cpp, validate.cpp, replay.cpp, the
// rendering here (render_text.cpp, render_csv.cpp).
#include <ostream>
#include <string>

#include "rig/calibration/workflows.hpp"

namespace rig::calibration {

// ---- text ----
// validate: one held-out series as it finishes ("  loam 20 % @ 250 mm/min: adhesion ...").
void print_validation_row(const ValidationRow& r, double wall_s, std::ostream& out);
// validate: the agreement figures, t-tests, quadratics, ANOVA tables and notes.
void print_validation_summary(const ValidationReport& rep, std::ostream& out);
// calibrate: what it calibrates, how, and when the search stops.
void print_calibrate_header(const std::string& name, std::size_t conditions, const CalibrateOptions& o,
                            const common::TestMethod& method, std::ostream& out);
// calibrate: one evaluation of the search as it finishes.
void print_evaluation(std::size_t index, const ConditionFit& f, const Evaluation& e, double total_wall_s,
                      std::ostream& out);
// calibrate: one evaluation of the compression (bed stiffness) search as it finishes.
void print_compression_evaluation(std::size_t index, const CompressionFit& f, const CompressionEvaluation& e,
                               double total_wall_s, std::ostream& out);
// calibrate: the per-condition table and the fit figures.
void print_calibration_summary(const Calibration& c, double settle_wall_s, std::ostream& out);
// Per condition the speeds, the measured and the twin's compression at each, G and β with its
// interval, and the pooled β per texture (calibrations at two or more speeds; else nothing).
void print_rate_summary(const Calibration& c, std::ostream& out);
// One line on the rate law a replay at speed_mm_min gets from the calibration: its speeds, β
// and the factor on G in this penetration, or that one speed identifies no β.
std::string describe_rate(const Calibration& c, const ToolParameters& tool, double speed_mm_min,
                          double cone_diameter_mm);
// replay: measured against simulated peaks, the curve RMSE per seed and, per phase, against
// the seed mean.
void print_replay_summary(const ReplayReport& rep, std::size_t runs, double wall_s, std::ostream& out);

// ---- CSV ----
// validate --csv: one row per series (to a file, or to a stream for `--csv -`).
void write_validation_csv(const ValidationReport& rep, const std::string& path);
void write_validation_csv(const ValidationReport& rep, std::ostream& os);
// replay: the measured curve, each seed's simulated curve and the seeds' envelope, long
// format: source measured | dem (seed set) | dem-min | dem-max | dem-mean (the envelope on
// its depth grid, t_s and seed empty).
void write_replay_curves_csv(const common::Curve& measured, const std::vector<common::Curve>& curves,
                             const std::vector<std::uint64_t>& seeds, const TwinEnvelope& envelope,
                             const std::string& path);
// replay: one row per phase (penetration, extraction): the curve RMSE between the measured
// curve and the seed-mean twin curve, the points it is over, and the per-seed peaks' summary.
void write_replay_comparison_csv(const ReplayReport& rep, const std::string& path);
void write_replay_comparison_csv(const ReplayReport& rep, std::ostream& os);

}  // namespace rig::calibration
