#include "rig/common/alignment.hpp"

#include <algorithm>

namespace rig::common {

double travel_at(const std::vector<PositionSample>& pos, std::int64_t t) {
  if (pos.empty()) return 0.0;
  auto it = std::lower_bound(pos.begin(), pos.end(), t,
                             [](const PositionSample& p, std::int64_t v) { return p.mono_ns < v; });
  if (it == pos.begin()) return pos.front().travel_mm;
  if (it == pos.end()) return pos.back().travel_mm;
  const auto& b = *it;
  const auto& a = *(it - 1);
  if (b.mono_ns == a.mono_ns) return b.travel_mm;
  const double f = static_cast<double>(t - a.mono_ns) / static_cast<double>(b.mono_ns - a.mono_ns);
  return a.travel_mm + f * (b.travel_mm - a.travel_mm);
}

Curve align(const RawTrialData& raw) {
  Curve c;
  c.reserve(raw.force.size());
  std::size_t ev = 0;
  bool have_phase = false;
  Phase phase = Phase::idle;
  for (const auto& f : raw.force) {
    while (ev < raw.phases.size() && raw.phases[ev].mono_ns <= f.mono_ns) {
      phase = raw.phases[ev].phase;
      have_phase = true;
      ++ev;
    }
    if (!have_phase) continue;
    CurveSample s;
    s.t_s = static_cast<double>(f.mono_ns - raw.t0_mono_ns) * 1e-9;
    s.displacement_mm = raw.contact_travel_mm - travel_at(raw.position, f.mono_ns);
    s.force_n = f.force_n;
    s.phase = phase;
    c.push_back(s);
  }
  return c;
}

}  // namespace rig::common
