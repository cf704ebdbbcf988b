#include "rig/calibration/twin_envelope.hpp"

#include <algorithm>
#include <cmath>

namespace rig::calibration {

PhaseRmse rmse_against(const common::Curve& measured, common::Phase phase, const std::vector<double>& depth_mm,
                       const std::vector<double>& force_n) {
  PhaseRmse r;
  if (depth_mm.size() < 2 || depth_mm.size() != force_n.size()) return r;
  double ss = 0;
  for (const auto& s : measured) {
    if (s.phase != phase || !std::isfinite(s.force_n)) continue;
    const double d = s.displacement_mm;
    if (!(d >= depth_mm.front() && d <= depth_mm.back())) continue;
    const auto hi = std::lower_bound(depth_mm.begin(), depth_mm.end(), d);
    const auto k = static_cast<std::size_t>(hi - depth_mm.begin());
    double f = force_n[k];
    if (k > 0 && depth_mm[k] > d) {
      const double w = (d - depth_mm[k - 1]) / (depth_mm[k] - depth_mm[k - 1]);
      f = force_n[k - 1] + w * (force_n[k] - force_n[k - 1]);
    }
    ss += (f - s.force_n) * (f - s.force_n);
    ++r.points;
  }
  r.rmse_n = r.points ? std::sqrt(ss / static_cast<double>(r.points)) : 0.0;
  return r;
}

TwinEnvelope twin_envelope(const common::Curve& measured, const std::vector<common::Curve>& seeds, double step_mm) {
  TwinEnvelope e;
  e.penetration = report::envelope_on_grid(seeds, common::Phase::penetration, step_mm);
  e.extraction = report::envelope_on_grid(seeds, common::Phase::extraction, step_mm);
  e.penetration_rmse = rmse_against(measured, common::Phase::penetration, e.penetration.depth_mm, e.penetration.mean_n);
  e.extraction_rmse = rmse_against(measured, common::Phase::extraction, e.extraction.depth_mm, e.extraction.mean_n);
  return e;
}

}  // namespace rig::calibration
