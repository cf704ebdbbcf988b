#include "rig/common/reference.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include "rig/common/csv.hpp"

namespace rig::common {
namespace detail {
const std::vector<std::pair<std::string_view, std::string_view>>& embedded_reference();
}

namespace {

using Table = std::vector<std::vector<std::string>>;

// Header-indexed access to a parsed CSV, with errors that name file, line and column.
// Numbers are strict: the whole field (surrounding spaces aside) must be one number for
// std::from_chars, finite, and inside the column's range; "3N", "12,5" and 1e400 are errors.
class Rows {
 public:
  Rows(std::string_view text, std::string_view where) : where_(where) {
    std::vector<std::size_t> lines;
    Table all;
    try {
      all = common::parse_csv(text, lines);
    } catch (const std::runtime_error& e) {  // an unterminated quote: name the file too
      throw std::runtime_error(std::string(where_) + ": " + e.what());
    }
    // Drop blank records (a trailing newline gives one); keep each record's file line.
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (all[i].empty() || (all[i].size() == 1 && all[i][0].empty())) continue;
      table_.push_back(all[i]);
      lines_.push_back(lines[i]);
    }
    if (table_.empty()) throw std::runtime_error(std::string(where_) + ": empty table");
    for (std::size_t i = 0; i < table_[0].size(); ++i) cols_[table_[0][i]] = i;
    for (std::size_t r = 1; r < table_.size(); ++r)
      if (table_[r].size() > table_[0].size())
        throw std::runtime_error(at(r - 1) + ": " + std::to_string(table_[r].size()) + " fields, the header has " +
                                 std::to_string(table_[0].size()) + " (a decimal comma? write 12.5)");
  }
  std::size_t size() const { return table_.size() - 1; }
  bool has(const std::string& col) const { return cols_.count(col) > 0; }
  const std::string& text(std::size_t row, const std::string& col) const {
    auto it = cols_.find(col);
    if (it == cols_.end()) throw std::runtime_error(std::string(where_) + ": no column '" + col + "'");
    const auto& r = table_[row + 1];
    if (it->second >= r.size()) throw std::runtime_error(at(row) + ": missing '" + col + "'");
    return r[it->second];
  }
  // A finite number in [lo, hi] (lo itself excluded if lo_open).
  double number(std::size_t row, const std::string& col, double lo = -HUGE_VAL, double hi = HUGE_VAL,
                bool lo_open = false) const {
    const std::string& s = text(row, col);
    const char* b = s.data();
    const char* e = s.data() + s.size();
    while (b < e && *b == ' ') ++b;
    while (e > b && e[-1] == ' ') --e;
    double v = 0;
    auto [p, ec] = std::from_chars(b, e, v);
    if (ec != std::errc() || p != e || b == e || !std::isfinite(v))
      throw std::runtime_error(at(row) + ", column '" + col + "': not a number: '" + s + "'");
    if (v < lo || v > hi || (lo_open && v == lo)) {
      char range[96];
      std::snprintf(range, sizeof range, "%s%g, %g]", lo_open ? "(" : "[", lo, hi);
      throw std::runtime_error(at(row) + ", column '" + col + "': " + s + " is outside " + range);
    }
    return v;
  }
  // "FILE line N" of data row `row` (0-based, after the header).
  std::string at(std::size_t row) const { return std::string(where_) + " line " + std::to_string(lines_[row + 1]); }

 private:
  std::string where_;
  Table table_;
  std::vector<std::size_t> lines_;
  std::map<std::string, std::size_t> cols_;
};

}  // namespace

std::string normalize_texture(std::string_view t) {
  std::string s;
  bool space = false;
  for (char c : t) {
    if (std::isspace(static_cast<unsigned char>(c)) || c == '_' || c == '-') {
      space = !s.empty();
      continue;
    }
    if (space) s += ' ';
    space = false;
    s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return s;
}

std::string_view reference_csv(std::string_view file_name) {
  for (const auto& [name, text] : detail::embedded_reference())
    if (name == file_name) return text;
  std::string known;
  for (const auto& f : reference_files()) known += (known.empty() ? "" : ", ") + f;
  throw std::invalid_argument("no reference file '" + std::string(file_name) + "' (shipped: " + known + ")");
}

std::vector<std::string> reference_files() {
  std::vector<std::string> out;
  for (const auto& kv : detail::embedded_reference()) out.emplace_back(kv.first);
  return out;
}

std::vector<ForceRow> parse_force_table(std::string_view csv_text, std::string_view where) {
  Rows rows(csv_text, where);
  std::vector<ForceRow> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ForceRow r;
    r.texture = normalize_texture(rows.text(i, "texture"));
    // Ranges: water content 0-200 % (dry basis; Table 8 goes to 25 %), speeds > 0, peak
    // forces and their SDs >= 0, the adhesive force read as a magnitude (analysis.hpp).
    constexpr double kMaxForceN = HUGE_VAL, kMaxSpeed = HUGE_VAL;  // finite is checked
    r.water_content_pct = rows.number(i, "water_content_pct", 0, 200);
    r.penetration_speed_mm_min = rows.number(i, "penetration_speed_mm_min", 0, kMaxSpeed, true);
    r.extraction_speed_mm_min = rows.number(i, "extraction_speed_mm_min", 0, kMaxSpeed, true);
    r.compressive_n = rows.number(i, "compressive_force_N", 0, kMaxForceN);
    r.adhesive_n = std::abs(rows.number(i, "adhesive_force_N", -kMaxForceN, kMaxForceN));
    auto opt = [&](const char* col, double hi) {
      return rows.has(col) && !rows.text(i, col).empty() ? rows.number(i, col, 0, hi) : -1.0;
    };
    r.compressive_sd_n = opt("compressive_sd_N", kMaxForceN);
    r.adhesive_sd_n = opt("adhesive_sd_N", kMaxForceN);
    const double n = opt("n", 1e6);  // replicates: a whole number, so the cast to int is defined
    if (n >= 0 && n != std::floor(n))
      throw std::runtime_error(rows.at(i) + ", column 'n': " + rows.text(i, "n") + " is not a whole number");
    r.n = n > 0 ? static_cast<int>(n) : 0;
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<common::Specimen> reference_specimens() {
  Rows soils(reference_csv("soils.csv"), "soils.csv (Table 1)");
  Rows spec(reference_csv("specimens.csv"), "specimens.csv (Table 8)");
  std::vector<common::Specimen> out;
  for (std::size_t i = 0; i < spec.size(); ++i) {
    common::Specimen s;
    s.texture = normalize_texture(spec.text(i, "texture"));
    s.water_content_pct = spec.number(i, "water_content_pct");
    s.dry_mass_g = spec.number(i, "dry_soil_mass_g");
    s.water_mass_g = spec.number(i, "water_mass_g");
    s.height_mm = 10.0 * spec.number(i, "soil_height_cm");
    for (std::size_t k = 0; k < soils.size(); ++k) {
      if (normalize_texture(soils.text(k, "texture")) != s.texture) continue;
      s.sand_pct = soils.number(k, "sand_pct");
      s.silt_pct = soils.number(k, "silt_pct");
      s.clay_pct = soils.number(k, "clay_pct");
      s.plastic_limit_pct = soils.number(k, "plastic_limit_pct");
      s.liquid_limit_pct = soils.number(k, "liquid_limit_pct");
    }
    char w[16];
    std::snprintf(w, sizeof w, "%g", s.water_content_pct);
    s.label = "paper Table 8 " + s.texture + " " + w + " %";
    s.notes = "reference specimen from the paper (Tables 1 and 8); container 88 x 40 mm";
    out.push_back(std::move(s));
  }
  return out;
}

common::Specimen reference_specimen(std::string_view texture, double water_content_pct) {
  const std::string t = normalize_texture(texture);
  for (auto& s : reference_specimens())
    if (s.texture == t && std::abs(s.water_content_pct - water_content_pct) < 1e-6) return s;
  std::string have;
  for (auto& s : reference_specimens())
    if (s.texture == t) {
      char w[32];
      std::snprintf(w, sizeof w, "%s%g", have.empty() ? "" : ", ", s.water_content_pct);
      have += w;
    }
  char buf[256];
  std::snprintf(buf, sizeof buf, "no reference specimen (Table 8) for '%.60s' at %g %% water content (Table 8 has %s %%)",
                std::string(texture).c_str(), water_content_pct, have.empty() ? "none for this texture" : have.c_str());
  throw std::invalid_argument(buf);
}

common::Specimen reference_specimen_at(std::string_view texture, double water_content_pct) {
  const std::string t = normalize_texture(texture);
  std::vector<common::Specimen> rows;
  for (auto& s : reference_specimens())
    if (s.texture == t) rows.push_back(std::move(s));
  if (rows.empty() || !std::isfinite(water_content_pct))
    return reference_specimen(texture, water_content_pct);  // throws, naming the condition
  std::sort(rows.begin(), rows.end(),
            [](const auto& a, const auto& b) { return a.water_content_pct < b.water_content_pct; });
  for (const auto& s : rows)
    if (std::abs(s.water_content_pct - water_content_pct) < 1e-6) return s;
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
    const auto& lo = rows[i];
    const auto& hi = rows[i + 1];
    if (water_content_pct < lo.water_content_pct || water_content_pct > hi.water_content_pct) continue;
    // Linear in water content between the two Table 8 rows around it; the water mass
    // follows from the dry mass on a dry basis (Table 8: 31.44 g / 314.37 g = 10 %).
    const double f = (water_content_pct - lo.water_content_pct) / (hi.water_content_pct - lo.water_content_pct);
    common::Specimen s = lo;
    s.water_content_pct = water_content_pct;
    s.dry_mass_g = lo.dry_mass_g + f * (hi.dry_mass_g - lo.dry_mass_g);
    s.water_mass_g = s.dry_mass_g * water_content_pct / 100.0;
    s.height_mm = lo.height_mm + f * (hi.height_mm - lo.height_mm);
    char buf[160];
    std::snprintf(buf, sizeof buf, "paper Table 8 %s %g %% (interpolated between %g and %g %%)", t.c_str(),
                  water_content_pct, lo.water_content_pct, hi.water_content_pct);
    s.label = buf;
    s.notes = "interpolated in water content from two reference specimens (Tables 1 and 8); container 88 x 40 mm";
    return s;
  }
  char buf[200];
  std::snprintf(buf, sizeof buf, "no reference specimen (Table 8) for '%s' at %g %% water content: Table 8 covers %g-%g %%",
                t.c_str(), water_content_pct, rows.front().water_content_pct, rows.back().water_content_pct);
  throw std::invalid_argument(buf);
}

std::vector<PaperCalibrationRow> paper_calibration() {
  Rows rows(reference_csv("edem_calibration.csv"), "edem_calibration.csv (Tables 12, 13)");
  std::vector<PaperCalibrationRow> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    PaperCalibrationRow r;
    r.texture = normalize_texture(rows.text(i, "texture"));
    r.water_content_pct = rows.number(i, "water_content_pct");
    r.surface_energy_as_printed = rows.number(i, "surface_energy_as_printed");
    r.compressive_exp_n = rows.number(i, "compressive_exp_N");
    r.compressive_dem_n = rows.number(i, "compressive_dem_N");
    r.pull_off_force_n = rows.number(i, "pull_off_force_f0_N");
    r.adhesive_exp_n = rows.number(i, "adhesive_exp_N");
    r.adhesive_dem_n = rows.number(i, "adhesive_dem_N");
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace rig::common
