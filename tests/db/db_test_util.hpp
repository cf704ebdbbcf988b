#pragma once
// Shared fixtures for the rig::db tests: a fresh temporary directory per test, a valid
// specimen (paper Table 1 + Table 8, sandy loam at 10 %) and a synthetic trial whose
// peaks are known by construction.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "rig/common/method.hpp"
#include "rig/common/samples.hpp"
#include "rig/common/specimen.hpp"
#include "rig/db/records.hpp"

namespace rig::db::test {

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = std::filesystem::temp_directory_path() /
           ("rig-db-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

inline TrialStart start(Id specimen, Id method, std::string settings_json = "{}") {
  TrialStart t;
  t.specimen_id = specimen;
  t.method_id = method;
  t.instrument_settings_json = std::move(settings_json);
  return t;
}

inline common::Specimen sandy_loam_10() {
  common::Specimen s;
  s.label = "SL-10-a";
  s.texture = "sandy loam";
  s.sand_pct = 73.8;
  s.silt_pct = 11.8;
  s.clay_pct = 14.4;
  s.plastic_limit_pct = 9.282;
  s.liquid_limit_pct = 25.723;
  s.water_content_pct = 10;
  s.dry_mass_g = 314.37;
  s.water_mass_g = 31.44;
  s.height_mm = 43.4;
  return s;
}

// Penetration 0..30 mm with F = k * depth (peak 30 k at 30 mm), then extraction back to
// the contact point with F = -a sin(pi * (30 - depth) / 30) (most tensile -a at 15 mm).
struct SyntheticTrial {
  common::RawTrialData raw;
  double peak_compressive_n;
  double peak_adhesive_n;
};

inline SyntheticTrial synthetic_trial(double k_n_per_mm = 2.0, double a_n = 1.5, int n_per_phase = 301) {
  SyntheticTrial t;
  auto& r = t.raw;
  const std::int64_t t0 = 1'000'000'000;
  const std::int64_t dt = 10'000'000;  // 10 ms
  const double contact = -12.5;
  r.contact_travel_mm = contact;
  r.t0_mono_ns = t0;
  r.phases.push_back({t0 - 50 * dt, common::Phase::approach});
  r.phases.push_back({t0, common::Phase::penetration});
  std::int64_t now = t0;
  for (int i = 0; i < n_per_phase; ++i, now += dt) {
    const double depth = 30.0 * i / (n_per_phase - 1);
    r.position.push_back({now, now + 7, contact - depth});
    r.force.push_back({now, now + 7, k_n_per_mm * depth, true, false, false});
  }
  r.phases.push_back({now, common::Phase::extraction});
  for (int i = 0; i < n_per_phase; ++i, now += dt) {
    const double depth = 30.0 - 30.0 * i / (n_per_phase - 1);
    r.position.push_back({now, now + 7, contact - depth});
    r.force.push_back({now, now + 7, -a_n * std::sin(3.141592653589793 * (30.0 - depth) / 30.0), i % 2 == 0, false, true});
  }
  r.phases.push_back({now, common::Phase::return_home});
  t.peak_compressive_n = k_n_per_mm * 30.0;
  t.peak_adhesive_n = a_n;
  return t;
}

inline void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  os << bytes;
}

inline std::string read_file(const std::string& path) {
  std::ifstream is(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(is), {});
}

}  // namespace rig::db::test
