// rig calibrate: per texture x water content, Δγ and f0 to the adhesion (paper §3.2.2,
// eq. 6) with the search of calibration_search.hpp, over the twin; with
// CalibrateOptions::fit_compression (the default) every evaluation first fits the bed's
// stiffness G to the compressive peak at its Δγ and f0 (compression_search.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <stdexcept>
#include <tuple>

#include "rig/common/build_info.hpp"
#include "rig/common/curve.hpp"
#include "rig/common/descriptive.hpp"
#include "rig/common/reference.hpp"
#include "rig/calibration/rate_fit.hpp"
#include "rig/calibration/render.hpp"
#include "rig/calibration/stored_run.hpp"
#include "rig/calibration/workflows.hpp"
#include "rig/sim/twin.hpp"

namespace rig::calibration {
namespace {

std::string utc_stamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &tm);
  return buf;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The measured series to calibrate against: at the speed, of the textures asked for, with a
// specimen the twin can build (the others are named and left out).
std::vector<MeasuredCondition> calibration_series(db::Store& store, const CalibrateOptions& o, std::ostream& out) {
  auto measured = measured_conditions(store, o.speed_mm_min, o.source);
  if (!o.textures.empty()) {
    std::vector<MeasuredCondition> keep;
    for (auto& m : measured)
      for (const auto& t : o.textures)
        if (common::normalize_texture(t) == m.texture) keep.push_back(m);
    measured = std::move(keep);
  }
  // Two methods' series at one condition: which one the twin is fitted to, said here and
  // stored with the calibration (calibration_record).
  for (const auto& m : measured)
    if (!m.selection_note.empty()) out << "calibrate: " << m.selection_note << "\n";
  std::erase_if(measured, [&](const MeasuredCondition& m) {
    if (m.specimen_error.empty()) return false;
    out << "calibrate: left out (no specimen for the twin): " << m.specimen_error << "\n";
    return true;
  });
  if (measured.empty()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", o.speed_mm_min);
    throw std::runtime_error(std::string("no measured series at ") + buf +
                             " mm/min to calibrate against: run `rig import-reference` (the paper's Table 10) or "
                             "record trials at that speed");
  }
  return measured;
}

// The search's Evaluate over the twin: one settled bed per seed per condition, reused by
// every evaluation of that condition (common random numbers; the bed does not depend on the
// tool parameters); every run kept for the store unless told not to. The runs are stored with
// the calibration, in one transaction, when the search ends (an Evaluation's run_ids are
// indices into `runs` until then): a calibration killed part-way stores nothing, so its
// campaign's resume stores each run once.
struct TwinEvaluator;
CompressionEvaluation evaluate_compression(TwinEvaluator& twin, const CalibrationTarget& t, double shear_modulus_pa,
                                           double surface_energy_j_m2, double pull_off_force_n);

struct TwinEvaluator {
  const CalibrateOptions& o;
  const common::TestMethod& method;
  db::Id method_id;
  std::vector<std::uint64_t> seeds;
  std::ostream& out;
  std::map<std::pair<std::string, double>, const MeasuredCondition*> by_key;
  // The condition's series at the further speeds (calibrations at two or more speeds).
  std::map<std::pair<std::string, double>, std::vector<const MeasuredCondition*>> other_series;
  std::map<std::pair<std::string, double>, std::vector<sim::Bed>> beds;
  // The last fitted bed stiffness G per condition, and of any condition (where the next
  // compression fit starts; empty when compression is not fitted).
  std::map<std::pair<std::string, double>, double> bed_shear_modulus;
  double last_shear_modulus_pa = 0;
  std::function<void(const CompressionFit&, const CompressionEvaluation&)> on_compression;
  std::size_t beds_settled = 0;
  double settle_wall_s = 0;
  // Runs whose adhesion peak lies in the last millimetre of the extraction window: the
  // window may be cutting those peaks short (sim/README.md "Extraction window and speed-up").
  std::size_t late_peaks = 0, windowed_runs = 0;
  std::vector<db::SimulationRun> runs{};

  std::vector<sim::Bed>& beds_for(const CalibrationTarget& t, const MeasuredCondition& m) {
    auto& b = beds[{t.texture, t.water_content_pct}];
    if (!b.empty()) return b;
    const auto t0 = std::chrono::steady_clock::now();
    b = sim::settle_beds(twin_params_for(t.texture, o.twin), m.specimen, seeds, o.twin.threads);
    beds_settled += b.size();
    settle_wall_s += seconds_since(t0);
    double dens_err = 0;
    for (const auto& bed : b) dens_err = std::max(dens_err, std::abs(bed.bulk_density_error_pct));
    out << "  settled " << b.size() << " beds for " << t.texture << " " << t.water_content_pct << " % ("
        << b.front().particle_count << " particles, bulk density within " << dens_err << " % of "
        << b.front().target_bulk_density_g_cm3 << " g/cm^3) in " << seconds_since(t0) << " s\n";
    return b;
  }

  void count_late_peak(const sim::TwinRun& r) {
    const double window_mm = o.twin.extraction_window_mm;
    if (!(window_mm > 0 && window_mm < method.penetration_depth_mm)) return;
    ++windowed_runs;
    if (method.penetration_depth_mm - r.peaks.adhesive_at_mm > window_mm - 1.0) ++late_peaks;
  }

  // The compression fit at (Δγ, f0): G such that the penetration replays' seed-mean
  // compressive peak matches, from this condition's last G (else the last of any, else the
  // options' start). With --apply-to soil Δγ and f0 are the soil's own adhesion too and raise
  // its resistance (sandy loam 15 %, 2 seeds: 75.8 N with the set's Δγ 0.1 J/m², f0 −0.01 N;
  // 95–100 N with 0.75 J/m², −0.5 N), and the adhesion moves with G, so G is fitted at every
  // point the adhesion search evaluates rather than once before it.
  StiffnessAtEvaluation fit_stiffness(const CalibrationTarget& t, double dg, double f0) {
    const auto key = std::make_pair(t.texture, t.water_content_pct);
    CompressionOptions c = o.compression;
    if (auto it = bed_shear_modulus.find(key); it != bed_shear_modulus.end()) c.first_shear_modulus_pa = it->second;
    else if (last_shear_modulus_pa > 0) c.first_shear_modulus_pa = last_shear_modulus_pa;
    const CompressionFit f = compression_search(
        {t}, c, [&](const CalibrationTarget& ct, double g) { return evaluate_compression(*this, ct, g, dg, f0); },
        on_compression).front();
    bed_shear_modulus[key] = last_shear_modulus_pa = f.best.shear_modulus_pa;
    return {f.best.shear_modulus_pa, f.rel_error, f.converged, static_cast<int>(f.history.size()),
            f.note, f.best.compressive_n};
  }

  Evaluation operator()(const CalibrationTarget& t, double dg, double f0) {
    const MeasuredCondition& m = *by_key.at({t.texture, t.water_content_pct});
    auto& b = beds_for(t, m);
    std::optional<StiffnessAtEvaluation> stiffness;
    if (o.fit_compression) stiffness = fit_stiffness(t, dg, f0);
    const auto t1 = std::chrono::steady_clock::now();
    ToolParameters tool{dg, f0, false, std::nullopt, std::nullopt, std::nullopt, 0.0};
    if (stiffness) tool.bed_shear_modulus_pa = stiffness->shear_modulus_pa;
    const auto params = twin_params_for(t.texture, o.twin, tool);
    const auto batch = run_condition(t.texture, m.specimen, method, o.twin, tool, seeds, &b);
    Evaluation e;
    e.seeds = batch.runs.size();
    // Failed runs (a particle left the container) are reported with their evaluation and
    // left out of its seed mean, so one unstable bed does not end the search.
    for (const auto& f : batch.failed) e.failures.push_back(f.error);
    std::vector<double> adh, comp;
    const std::string pj = params.to_json();
    for (const auto& r : batch.runs) {
      count_late_peak(r);
      adh.push_back(r.peaks.adhesive_n);
      comp.push_back(r.peaks.compressive_n);
      if (o.store_runs) {
        e.run_ids.push_back(static_cast<long long>(runs.size()));
        runs.push_back(simulation_run_record({"calibrate", t.texture, t.water_content_pct, method_id, pj,
                                              std::nullopt, std::nullopt, o.twin.stored_curve_points},
                                             r));
      }
    }
    const auto sa = common::summarize(adh), sc = common::summarize(comp);
    e.adhesive_mean_n = sa.mean;
    e.adhesive_sd_n = sa.sd;
    e.compressive_mean_n = sc.mean;
    e.compressive_sd_n = sc.sd;
    e.wall_s = seconds_since(t1);
    e.stiffness = stiffness;
    return e;
  }
};

// The compression search's EvaluateCompression over the twin: the same beds as the adhesion
// search at the evaluation's Δγ and f0, the penetration and hold replayed with only
// compression_extraction_window_mm of the extraction: the same penetration as a whole run's,
// so the same compressive peak. Runs are not stored (only the adhesion search's chosen point
// is the calibration's evidence).
CompressionEvaluation evaluate_compression(TwinEvaluator& twin, const CalibrationTarget& t, double shear_modulus_pa,
                                           double surface_energy_j_m2, double pull_off_force_n) {
  const MeasuredCondition& m = *twin.by_key.at({t.texture, t.water_content_pct});
  auto& beds = twin.beds_for(t, m);
  const auto t1 = std::chrono::steady_clock::now();
  TwinOptions opt = twin.o.twin;
  opt.extraction_window_mm = twin.o.compression_extraction_window_mm;
  const ToolParameters tool{surface_energy_j_m2, pull_off_force_n, false, shear_modulus_pa, std::nullopt, std::nullopt,
                            0.0};
  const auto batch = run_condition(t.texture, m.specimen, twin.method, opt, tool, twin.seeds, &beds);
  CompressionEvaluation e;
  e.seeds = batch.runs.size();
  for (const auto& f : batch.failed) e.failures.push_back(f.error);
  for (const auto& r : batch.runs) e.compressive_n.push_back(r.peaks.compressive_n);
  const auto sc = common::summarize(e.compressive_n);
  e.compressive_mean_n = sc.mean;
  e.compressive_sd_n = sc.sd;
  e.wall_s = seconds_since(t1);
  return e;
}

// The condition's rate law on the compressive resistance (rate_fit.hpp): the factor each
// further speed's measured compression asks of the chosen point's seed mean at the reference.
// No further replays: the twin at G is the reference speed's at every speed.
std::optional<CalibratedCondition::Rate> rate_of(const ConditionFit& f, double reference_speed_mm_min,
                                                 const std::vector<const MeasuredCondition*>& others,
                                                 const MeasuredCondition& reference) {
  if (!f.best.stiffness || others.empty() || f.best.stiffness->compressive_n.empty()) return std::nullopt;
  const StiffnessAtEvaluation& s = *f.best.stiffness;
  std::vector<MeasuredCompression> at;
  for (const MeasuredCondition* m : others) at.push_back({m->penetration_speed_mm_min, m->compressive_n.mean});
  const RateFit r = fit_rate_exponent(reference_speed_mm_min, s.compressive_n, at);
  CalibratedCondition::Rate out{r.exponent, r.se, r.ci_low, r.ci_high, r.raw_exponent, r.note, {}, {}, {}, {}, {}, {}, {}};
  const auto twin = common::summarize(s.compressive_n);
  auto add = [&](double speed, double measured_n, const MeasuredCondition& m) {
    const double factor = std::pow(speed / reference_speed_mm_min, r.exponent);
    out.speeds_mm_min.push_back(speed);
    out.shear_modulus_pa.push_back(s.shear_modulus_pa);
    out.compressive_exp_n.push_back(measured_n);
    out.compressive_sim_mean_n.push_back(factor * twin.mean);
    out.compressive_sim_se_n.push_back(factor * common::standard_error(twin));
    out.adhesive_exp_n.push_back(m.adhesive_n.mean);
    out.sources.push_back(m.source);
  };
  add(reference_speed_mm_min, f.target.compressive_n, reference);
  for (const MeasuredCondition* m : others) add(m->penetration_speed_mm_min, m->compressive_n.mean, *m);
  return out;
}

CalibratedCondition calibrated_condition(const ConditionFit& f, const std::string& source) {
  CalibratedCondition k;
  k.texture = f.target.texture;
  k.water_content_pct = f.target.water_content_pct;
  k.source = source;
  k.surface_energy_j_m2 = f.best.surface_energy_j_m2;
  k.pull_off_force_n = f.best.pull_off_force_n;
  k.adhesive_exp_n = f.target.adhesive_n;
  k.compressive_exp_n = f.target.compressive_n;
  k.adhesive_sim_mean_n = f.best.adhesive_mean_n;
  k.adhesive_sim_sd_n = f.best.adhesive_sd_n;
  k.compressive_sim_mean_n = f.best.compressive_mean_n;
  k.compressive_sim_sd_n = f.best.compressive_sd_n;
  k.seeds = f.best.seeds;
  k.rel_error = f.rel_error;
  k.converged = f.converged;
  k.evaluations = static_cast<int>(f.history.size());
  for (const auto& e : f.history) k.failed_runs += e.failures.size();
  k.note = f.note;
  k.run_ids = f.best.run_ids;
  return k;
}

// The chosen point's stiffness; the count is every penetration replay of the condition's
// compression fits (its failed runs are listed in the progress lines, not stored).
void add_compression_fit(CalibratedCondition& k, const ConditionFit& f) {
  if (!f.best.stiffness) return;
  k.bed_shear_modulus_pa = f.best.stiffness->shear_modulus_pa;
  k.compressive_rel_error = f.best.stiffness->rel_error;
  k.compressive_converged = f.best.stiffness->converged;
  k.compression_note = f.best.stiffness->note;
  k.compression_evaluations = 0;
  for (const auto& e : f.history)
    if (e.stiffness) k.compression_evaluations += e.stiffness->evaluations;
}

// The stored record of a finished search (how it was made, per condition, the fits).
Calibration calibration_record(const std::string& name, const CalibrateOptions& o, const common::TestMethod& method,
                               const SearchResult& sr, const std::vector<MeasuredCondition>& measured,
                               const TwinEvaluator& twin, double cone_diameter_mm) {
  Calibration c;
  c.name = name;
  c.penetration_speed_mm_min = o.speed_mm_min;
  c.speeds_mm_min.push_back(o.speed_mm_min);
  c.speeds_mm_min.insert(c.speeds_mm_min.end(), o.other_speeds_mm_min.begin(), o.other_speeds_mm_min.end());
  std::sort(c.speeds_mm_min.begin(), c.speeds_mm_min.end());
  c.rate_reference_strain_rate_per_s = o.speed_mm_min / 60.0 / cone_diameter_mm;
  c.method_name = method.name;
  c.seeds = o.seeds;
  c.extraction_speedup = o.twin.extraction_speedup;
  c.params_overlay_json = overlay_json(o.twin);
  c.applies_to = o.twin.apply_to;
  c.surface_energy_min_j_m2 = o.search.bounds.surface_energy_min_j_m2;
  c.surface_energy_max_j_m2 = o.search.bounds.surface_energy_max_j_m2;
  c.pull_off_min_n = o.search.bounds.pull_off_min_n;
  c.pull_off_max_n = o.search.bounds.pull_off_max_n;
  c.rel_tol = o.search.rel_tol;
  c.fits_compression = o.fit_compression;
  if (o.fit_compression) {
    c.bed_shear_modulus_min_pa = o.compression.shear_modulus_min_pa;
    c.bed_shear_modulus_max_pa = o.compression.shear_modulus_max_pa;
  }
  for (std::size_t i = 0; i < sr.fits.size(); ++i) {
    c.conditions.push_back(calibrated_condition(sr.fits[i], measured[i].source));
    add_compression_fit(c.conditions.back(), sr.fits[i]);
    const auto key = std::make_pair(measured[i].texture, measured[i].water_content_pct);
    const auto others = twin.other_series.count(key) ? twin.other_series.at(key) : std::vector<const MeasuredCondition*>{};
    c.conditions.back().rate =
        rate_of(sr.fits[i], o.speed_mm_min, others, measured[i]);
    if (!measured[i].selection_note.empty()) c.notes.push_back(measured[i].selection_note);
  }
  finish(c);
  c.evaluations = sr.evaluations;
  c.simulations = sr.simulations;
  for (const auto& k : c.conditions) c.failed_runs += k.failed_runs;
  c.objective = sr.objective;
  c.build_id = std::string(common::build_id());
  return c;
}

}  // namespace

std::string rate_identifiability_note(const CalibrateOptions& o, const sim::TwinParams& p,
                                      const std::vector<std::size_t>& other_series) {
  char kt[320];
  std::snprintf(kt, sizeof kt,
                "soil contacts' overstress_ratio %g%s, overstress_relaxation_s %g s; pore.storage_modulus_pa %g%s, "
                "pore.consolidation_m2_s %g",
                p.particle_particle.overstress_ratio,
                p.particle_particle.overstress_ratio == 0 ? ": rate-independent" : "",
                p.particle_particle.overstress_relaxation_s, p.pore.storage_modulus_pa,
                !p.pore.enabled() ? ": no pore field" : "", p.pore.consolidation_m2_s);
  std::string s = "  rate: ";
  if (o.other_speeds_mm_min.empty())
    return s + "one speed: the rate law's exponent beta cannot be identified from it and stays 0 (the twin predicts "
               "the same compression at every speed); the physical rate parameters keep the twin's values (" + kt +
           ")\n";
  char ref[160];
  if (o.fit_compression)
    std::snprintf(ref, sizeof ref, "beta fitted per condition from the compression at %g mm/min (the reference) and ",
                  o.speed_mm_min);
  else
    std::snprintf(ref, sizeof ref,
                  "--no-fit-compression: beta needs the compression fit and stays 0; adhesion at %g mm/min (the "
                  "reference) and ",
                  o.speed_mm_min);
  s += ref;
  for (std::size_t i = 0; i < o.other_speeds_mm_min.size(); ++i) {
    char b[96];
    const std::size_t n = i < other_series.size() ? other_series[i] : 0;
    std::snprintf(b, sizeof b, "%s%g mm/min (%zu series)", i ? ", " : "", o.other_speeds_mm_min[i], n);
    s += b;
  }
  s += "; the law multiplies the twin's compressive force by (v/v_ref)^beta and leaves its pull, so the twin at G "
       "replays the reference speed only";
  s += o.adhesion_target == CalibrateOptions::AdhesionTarget::mean_of_speeds
           ? "; the adhesion target is the mean of the speeds' measured adhesion"
           : "; the adhesion target is the reference speed's measured adhesion (--adhesion-target mean: all speeds')";
  return s + ". The physical rate parameters are "
             "not fitted: none gives the measured rate effect in this twin, and two speeds do not identify the pore "
             "field's c_v (sim/README.md \"Rate behaviour\"); they keep the twin's values (" + kt + ")\n";
}

void CalibrateOptions::set_speeds(std::vector<double> speeds) {
  if (speeds.empty()) throw std::invalid_argument("calibrate: at least one --speed");
  std::sort(speeds.begin(), speeds.end(), std::greater<>());
  speeds.erase(std::unique(speeds.begin(), speeds.end()), speeds.end());
  speed_mm_min = speeds.front();
  other_speeds_mm_min.assign(speeds.begin() + 1, speeds.end());
}

Calibration run_calibration(db::Store& store, const CalibrateOptions& o_in, std::ostream& out) {
  CalibrateOptions o = o_in;
  if (o.twin.extraction_window_mm < 0) o.twin.extraction_window_mm = kCalibrationExtractionWindowMm;
  const auto t_start = std::chrono::steady_clock::now();
  if (o.seeds < 1) throw std::invalid_argument("--seeds must be >= 1");
  const auto measured = calibration_series(store, o, out);
  const std::string name = o.name.empty() ? "cal-" + utc_stamp() : o.name;
  if (store.calibration(name))
    throw std::runtime_error("a calibration named '" + name + "' exists already (calibrations are immutable): "
                             "choose another --name");
  const common::TestMethod method = common::paper_method_at_speed(o.speed_mm_min);
  // The further speeds' series of the same conditions (a condition measured at the reference
  // speed only keeps β = 0 unless the law is pooled later).
  std::vector<std::vector<MeasuredCondition>> other_measured;
  std::vector<std::size_t> other_series;
  for (double v : o.other_speeds_mm_min) {
    other_measured.push_back(measured_conditions(store, v, o.source));
    std::erase_if(other_measured.back(), [](const MeasuredCondition& m) { return !m.specimen_error.empty(); });
    other_series.push_back(other_measured.back().size());
  }
  TwinEvaluator twin{o, method, store.ensure_method(method), seed_list(o.seeds, o.first_seed), out, {}, {}, {}, {},
                     {}, {}};
  for (const auto& m : measured) twin.by_key[{m.texture, m.water_content_pct}] = &m;
  for (const auto& list : other_measured)
    for (const auto& m : list)
      if (twin.by_key.count({m.texture, m.water_content_pct}))
        twin.other_series[{m.texture, m.water_content_pct}].push_back(&m);
  std::vector<CalibrationTarget> targets;
  for (const auto& m : measured) {
    // With --adhesion-target mean: Δγ and f0 fit the adhesion at every speed together: the
    // twin's extraction is the same after any penetration speed (the law acts in the
    // penetration only), so the target is the mean of the speeds' measured adhesion.
    double adhesion = m.adhesive_n.mean;
    std::size_t speeds = 1;
    if (auto it = twin.other_series.find({m.texture, m.water_content_pct});
        o.adhesion_target == CalibrateOptions::AdhesionTarget::mean_of_speeds && it != twin.other_series.end())
      for (const MeasuredCondition* k : it->second) {
        adhesion += k->adhesive_n.mean;
        ++speeds;
      }
    targets.push_back({m.texture, m.water_content_pct, adhesion / static_cast<double>(speeds), m.compressive_n.mean});
  }
  print_calibrate_header(name, targets.size(), o, method, out);
  out << rate_identifiability_note(o, twin_params_for(targets.front().texture, o.twin), other_series);
  std::size_t done = 0;
  twin.on_compression = [&](const CompressionFit& f, const CompressionEvaluation& e) {
    print_compression_evaluation(++done, f, e, seconds_since(t_start), out);
  };
  SearchResult sr = calibrate_search(
      targets, o.search, [&](const CalibrationTarget& t, double dg, double f0) { return twin(t, dg, f0); },
      [&](const ConditionFit& f, const Evaluation& e) { print_evaluation(++done, f, e, seconds_since(t_start), out); });

  Calibration c = calibration_record(name, o, method, sr, measured, twin,
                                     twin_params_for(targets.front().texture, o.twin).cone.base_diameter_mm);
  c.beds_settled = twin.beds_settled;
  c.wall_s = seconds_since(t_start);
  store.add_calibration(name, twin.runs, [&](const std::vector<db::Id>& ids) {
    for (auto& k : c.conditions)
      for (auto& id : k.run_ids) id = ids.at(static_cast<std::size_t>(id));
    return to_json(c);
  });
  if (o.activate) store.set_active_calibration(name);

  print_calibration_summary(c, twin.settle_wall_s, out);
  if (twin.windowed_runs > 0)
    out << "  adhesion peaks in the last 1 mm of the " << o.twin.extraction_window_mm << " mm extraction window: "
        << twin.late_peaks << " of " << twin.windowed_runs << " runs"
        << (twin.late_peaks * 10 > twin.windowed_runs ? " (many: widen --extraction-window-mm)" : "") << "\n";
  if (c.failed_runs > 0)
    out << "  " << c.failed_runs << " of " << c.simulations + c.failed_runs
        << " runs failed and were left out of their evaluation's seed mean (listed above)\n";
  out << "  stored calibration '" << name << "'" << (o.activate ? " (active)" : "") << "\n";
  return c;
}

}  // namespace rig::calibration
