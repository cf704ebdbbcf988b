// The soil response law (tools/emulate/include/rig/emulate/soil_law.hpp) against its
// closed form: values at the branch points, continuity, and the peaks of a full cycle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rig/emulate/soil_law.hpp"

namespace re = rig::emulate;

namespace {
struct CycleExtremes {
  double max_n = -1e9, min_n = 1e9, max_jump_n = 0.0;
};
// Moves the crosshead from travel 0 down to `bottom_travel_mm` and back up to 0 in steps
// of step_mm at speed_mm_min (500 by default, Table 10's), feeding a SoilContact like the
// emulator does.
CycleExtremes run_cycle(re::SoilContact& c, double bottom_travel_mm, double step_mm, double speed_mm_min = 500.0) {
  CycleExtremes e;
  double prev = c.update(0.0, speed_mm_min);
  auto visit = [&](double travel) {
    const double f = c.update(travel, speed_mm_min);
    e.max_n = std::max(e.max_n, f);
    e.min_n = std::min(e.min_n, f);
    e.max_jump_n = std::max(e.max_jump_n, std::fabs(f - prev));
    prev = f;
  };
  const int n = static_cast<int>(std::lround(-bottom_travel_mm / step_mm));
  for (int k = 0; k <= n; ++k) visit(-k * step_mm);
  for (int k = n; k >= 0; --k) visit(-k * step_mm);
  return e;
}
}  // namespace

TEST(SoilLaw, LoadingLawIsThePowerLaw) {
  const re::SoilLawParams p;
  EXPECT_DOUBLE_EQ(re::loading_force_n(p, 30.0, 500.0), 60.0);
  EXPECT_DOUBLE_EQ(re::loading_force_n(p, 15.0, 500.0), 60.0 * std::pow(0.5, 1.2));
  EXPECT_EQ(re::loading_force_n(p, 0.0, 500.0), 0.0);
  EXPECT_EQ(re::loading_force_n(p, -3.0, 500.0), 0.0);
  EXPECT_DOUBLE_EQ(re::depth_mm(p, -25.0), 15.0);  // surface at -10 mm by default
}

TEST(SoilLaw, BranchValues) {
  const re::SoilLawParams p;  // unload 0.3, rise 1.0, adhesion 1.5
  const double zmax = 20.0;
  const double fmax = re::loading_force_n(p, zmax, 500.0);
  EXPECT_DOUBLE_EQ(re::soil_force_n(p, zmax, zmax, 500.0), fmax);
  EXPECT_NEAR(re::soil_force_n(p, zmax, zmax - 0.15, 500.0), 0.5 * fmax, 1e-12);  // halfway down the elastic line
  EXPECT_NEAR(re::soil_force_n(p, zmax, zmax - 0.3, 500.0), 0.0, 1e-12);
  EXPECT_NEAR(re::soil_force_n(p, zmax, zmax - 0.8, 500.0), -0.75, 1e-12);         // halfway up the rise
  const double zpeak = re::adhesive_peak_depth_mm(p, zmax);
  EXPECT_DOUBLE_EQ(zpeak, 18.7);
  EXPECT_NEAR(re::soil_force_n(p, zmax, zpeak, 500.0), -1.5, 1e-12);
  EXPECT_NEAR(re::soil_force_n(p, zmax, zpeak / 2, 500.0), -0.75, 1e-12);          // linear decay to the surface
  EXPECT_NEAR(re::soil_force_n(p, zmax, 1e-9, 500.0), 0.0, 1e-9);
  EXPECT_EQ(re::soil_force_n(p, zmax, -1.0, 500.0), 0.0);
}

TEST(SoilLaw, FullCyclePeaksAreExactlyTheParameters) {
  re::SoilLawParams p;
  p.surface_mm = -10.0;
  re::SoilContact c(p);
  // 30 mm into the soil: travel -40 mm.
  const CycleExtremes e = run_cycle(c, -40.0, 0.001);
  EXPECT_NEAR(e.max_n, 60.0, 1e-9);   // compressive_n at the reference depth
  EXPECT_NEAR(e.min_n, -1.5, 1e-9);   // adhesive_n
  // Continuous: no step of 1 um changes the force by more than the steepest slope allows
  // (elastic unloading: 60 N over 0.3 mm = 0.2 N/um).
  EXPECT_LT(e.max_jump_n, 0.2 + 1e-9);
  EXPECT_EQ(c.max_depth_mm(), 0.0);   // back above the surface: history reset
}

TEST(SoilLaw, ShallowCycleHasTheDocumentedSmallerPeak) {
  re::SoilLawParams p;
  p.surface_mm = 0.0;
  re::SoilContact c(p);
  const CycleExtremes e = run_cycle(c, -1.0, 0.0001);  // 1 mm < unload + 2 rise
  EXPECT_NEAR(e.min_n, -1.5 * (1.0 - 0.3) / 2.0, 1e-6);
  EXPECT_NEAR(re::adhesive_peak_force_n(p, 1.0, 500.0), -1.5 * 0.7 / 2.0, 1e-12);
  EXPECT_LT(e.max_jump_n, 0.01);
}

TEST(SoilLaw, RepenetrationRetracesThenFollowsTheLoadingLaw) {
  re::SoilLawParams p;
  p.surface_mm = 0.0;
  re::SoilContact c(p);
  EXPECT_DOUBLE_EQ(c.update(-20.0, 500.0), re::loading_force_n(p, 20.0, 500.0));
  EXPECT_NEAR(c.update(-19.5, 500.0), -0.3, 1e-12);  // 0.5 mm up: 0.2 mm into the rise
  EXPECT_DOUBLE_EQ(c.update(-20.0, 500.0), re::loading_force_n(p, 20.0, 500.0));  // back down: elastic reload
  EXPECT_DOUBLE_EQ(c.update(-25.0, 500.0), re::loading_force_n(p, 25.0, 500.0));  // deeper: loading law
  EXPECT_DOUBLE_EQ(c.max_depth_mm(), 25.0);
  EXPECT_EQ(c.update(1.0, 500.0), 0.0);
  EXPECT_DOUBLE_EQ(c.update(-5.0, 500.0), re::loading_force_n(p, 5.0, 500.0));    // new penetration starts fresh
}

TEST(SoilLaw, ValidationNamesTheKey) {
  re::SoilLawParams p;
  p.unload_mm = 0.0;
  try {
    p.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unload-mm"), std::string::npos);
  }
  p = {};
  p.adhesive_n = -1.0;
  EXPECT_THROW(re::SoilContact{p}, std::invalid_argument);
}
