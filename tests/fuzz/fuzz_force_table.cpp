// Fuzzes the CSV reader (common/src/csv.cpp, rig::common::parse_csv) and the force-table
// parser on top of it (common/src/reference.cpp, rig::common::parse_force_table), which
// read `rig import-reference --forces FILE`.
// Invariants: parse_csv returns records with one start line each, non-decreasing, or
// throws std::runtime_error "CSV: ..."; parse_force_table returns rows inside the
// documented ranges (finite, forces and SDs >= 0, speeds > 0, water content 0-200 %,
// n >= 0) or throws a std::runtime_error whose message starts with the source name. Any
// other exception, a crash or a sanitizer report (a float->int cast out of range) is a
// finding.
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_check.hpp"
#include "rig/common/csv.hpp"
#include "rig/common/reference.hpp"

using namespace rig::common;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    std::vector<std::size_t> lines;
    const auto records = parse_csv(text, lines);
    FUZZ_CHECK(lines.size() == records.size());
    for (std::size_t i = 0; i < lines.size(); ++i) FUZZ_CHECK(lines[i] >= 1 && (i == 0 || lines[i] > lines[i - 1]));
  } catch (const std::runtime_error& e) {
    FUZZ_CHECK(std::string(e.what()).rfind("CSV:", 0) == 0);
  }
  try {
    for (const ForceRow& r : parse_force_table(text, "fuzz.csv")) {
      FUZZ_CHECK(std::isfinite(r.water_content_pct) && r.water_content_pct >= 0 && r.water_content_pct <= 200);
      FUZZ_CHECK(std::isfinite(r.penetration_speed_mm_min) && r.penetration_speed_mm_min > 0);
      FUZZ_CHECK(std::isfinite(r.extraction_speed_mm_min) && r.extraction_speed_mm_min > 0);
      FUZZ_CHECK(std::isfinite(r.compressive_n) && r.compressive_n >= 0);
      FUZZ_CHECK(std::isfinite(r.adhesive_n) && r.adhesive_n >= 0);
      FUZZ_CHECK(std::isfinite(r.compressive_sd_n) && std::isfinite(r.adhesive_sd_n));
      FUZZ_CHECK(r.n >= 0);
    }
  } catch (const std::runtime_error& e) {
    FUZZ_CHECK(std::string(e.what()).rfind("fuzz.csv", 0) == 0);
  }
  return 0;
}
