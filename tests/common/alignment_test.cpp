#include <gtest/gtest.h>

#include "rig/common/alignment.hpp"

using namespace rig::common;

TEST(Alignment, InterpolatesTravelAtForceTimes) {
  RawTrialData raw;
  // Stand moving down at 1 mm per 100 ms, polled every 100 ms; contact at travel -2 mm.
  for (int i = 0; i <= 10; ++i) raw.position.push_back({i * 100'000'000LL, 0, -0.0 - i * 1.0});
  for (int i = 0; i < 40; ++i) raw.force.push_back({i * 25'000'000LL + 5'000'000LL, 0, double(i), true});
  raw.phases = {{0, Phase::approach}, {200'000'000LL, Phase::penetration}};
  raw.contact_travel_mm = -2.0;
  raw.t0_mono_ns = 200'000'000LL;
  auto c = align(raw);
  ASSERT_EQ(c.size(), 40u);
  for (const auto& s : c) {
    // travel(t) = -t/100ms exactly, so displacement = t/100ms - 2 mm.
    double t_ms = s.t_s * 1e3 + 200.0;
    EXPECT_NEAR(s.displacement_mm, t_ms / 100.0 - 2.0, 1e-9);
    EXPECT_EQ(s.phase, t_ms < 200.0 ? Phase::approach : Phase::penetration);
  }
}

TEST(Alignment, HoldsEndsAndDropsSamplesBeforeFirstPhase) {
  RawTrialData raw;
  raw.position = {{100, 0, -1.0}, {200, 0, -3.0}};
  raw.force = {{50, 0, 1.0}, {150, 0, 2.0}, {300, 0, 3.0}};
  raw.phases = {{100, Phase::penetration}};
  auto c = align(raw);
  ASSERT_EQ(c.size(), 2u);  // the sample at 50 ns precedes every phase
  EXPECT_NEAR(c[0].displacement_mm, 2.0, 1e-12);  // travel -2 at 150 ns
  EXPECT_NEAR(c[1].displacement_mm, 3.0, 1e-12);  // held at the last reading
  EXPECT_DOUBLE_EQ(travel_at({}, 5), 0.0);
}
