#include "rig/emulate/soil_specimen.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "rig/common/reference.hpp"

namespace rig::emulate {

namespace {

const std::vector<common::ForceRow>& table10() {
  static const std::vector<common::ForceRow> rows =
      common::parse_force_table(common::reference_csv("forces_500mm_min.csv"), "forces_500mm_min.csv (Table 10)");
  return rows;
}

// Table 11 (50 mm/min): the same conditions as Table 10.
const std::vector<common::ForceRow>& table11() {
  static const std::vector<common::ForceRow> rows =
      common::parse_force_table(common::reference_csv("forces_50mm_min.csv"), "forces_50mm_min.csv (Table 11)");
  return rows;
}

// Table 11's row of Table 10's condition `r`; the shipped tables share their conditions
// (tests/common/reference_test.cpp), so a miss is a broken build, not bad input.
const common::ForceRow& table11_row(const common::ForceRow& r) {
  for (const auto& q : table11())
    if (q.texture == r.texture && q.water_content_pct == r.water_content_pct) return q;
  throw std::logic_error("forces_50mm_min.csv (Table 11) has no row for " + r.texture + " at " +
                         std::to_string(r.water_content_pct) + " % (Table 10 has)");
}

// Rows of one texture, by increasing water content.
std::vector<common::ForceRow> rows_of(const std::string& texture) {
  std::vector<common::ForceRow> out;
  for (const auto& r : table10())
    if (r.texture == texture) out.push_back(r);
  std::sort(out.begin(), out.end(),
            [](const auto& a, const auto& b) { return a.water_content_pct < b.water_content_pct; });
  return out;
}

std::string pct(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::string table10_textures() {
  std::vector<std::string> seen;
  for (const auto& r : table10())
    if (std::find(seen.begin(), seen.end(), r.texture) == seen.end()) seen.push_back(r.texture);
  std::string out;
  for (const auto& t : seen) out += (out.empty() ? "" : ", ") + t;
  return out;
}

std::string table10_texture(std::string_view texture) {
  const std::string t = common::normalize_texture(texture);
  for (const auto& r : table10())
    if (r.texture == t) return t;
  throw std::invalid_argument("unknown texture '" + std::string(texture) + "' (Table 10 has: " + table10_textures() + ")");
}

SoilSpecimen table10_specimen(std::string_view texture, double water_pct) {
  const std::string t = table10_texture(texture);
  const auto rows = rows_of(t);
  const double lo = rows.front().water_content_pct, hi = rows.back().water_content_pct;
  if (!std::isfinite(water_pct) || water_pct < lo || water_pct > hi) {
    std::string listed;
    for (const auto& r : rows) listed += (listed.empty() ? "" : ", ") + pct(r.water_content_pct);
    throw std::invalid_argument("water content " + pct(water_pct) + " % is outside " + pct(lo) + "-" + pct(hi) +
                                " % (Table 10 rows for " + t + ": " + listed + " %)");
  }
  SoilSpecimen s{t, water_pct, 0.0, 0.0, 0.0, 0.0, true};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].water_content_pct == water_pct) {
      const auto& slow = table11_row(rows[i]);
      s.compressive_n = rows[i].compressive_n;
      s.adhesive_n = rows[i].adhesive_n;
      s.compressive_50_n = slow.compressive_n;
      s.adhesive_50_n = slow.adhesive_n;
      s.interpolated = false;
      return s;
    }
    if (i + 1 < rows.size() && water_pct < rows[i + 1].water_content_pct) {
      const auto& a = rows[i];
      const auto& b = rows[i + 1];
      const auto& a50 = table11_row(a);
      const auto& b50 = table11_row(b);
      const double f = (water_pct - a.water_content_pct) / (b.water_content_pct - a.water_content_pct);
      auto lerp = [f](double lo, double hi) { return lo + f * (hi - lo); };
      s.compressive_n = lerp(a.compressive_n, b.compressive_n);
      s.adhesive_n = lerp(a.adhesive_n, b.adhesive_n);
      s.compressive_50_n = lerp(a50.compressive_n, b50.compressive_n);
      s.adhesive_50_n = lerp(a50.adhesive_n, b50.adhesive_n);
      return s;
    }
  }
  return s;  // not reached: water_pct is within [lo, hi]
}

double specimen_rate_exponent(const SoilSpecimen& s) {
  if (s.compressive_n <= 0.0 || s.compressive_50_n <= 0.0) return 0.0;
  return std::log(s.compressive_n / s.compressive_50_n) / std::log(10.0);
}

double specimen_adhesion_rate_per_decade(const SoilSpecimen& s) {
  if (s.adhesive_n <= 0.0) return 0.0;
  return (s.adhesive_n - s.adhesive_50_n) / s.adhesive_n;
}

}  // namespace rig::emulate
