// The trial runner against a simulated plant: a stand that integrates the commanded
// speed and a soil that pushes back below its surface. No ports here: the protocol and
// every safety rule are checked as pure logic (the end-to-end tests do the same over
// pseudo-terminals with the emulators).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "rig/daq/trial_runner.hpp"

using namespace rig;
using common::Phase;
using daq::ActionKind;
using daq::TrialRunner;

namespace {

constexpr std::int64_t kMs = 1'000'000;

struct Plant {
  double travel_mm = 0.0, speed_mm_min = 0.0;
  int dir = 0;               // -1 down, +1 up
  double surface_mm = -5.0;  // soil surface (stand travel)
  double max_depth = 0.0;
  std::vector<daq::Action> log;
  std::function<double(double)> extra_force = [](double) { return 0.0; };
  bool overload_now = false;
  bool indicator_silent = false;
  bool stand_silent = false;

  double force() const {
    double depth = surface_mm - travel_mm;
    if (depth <= 0) return extra_force(depth);
    if (depth >= max_depth - 1e-9) return 2.0 * depth;  // loading: 2 N/mm
    return std::max(-1.0, 2.0 * depth - 2.0 * (max_depth - depth) * 10);  // unloading into tension
  }
  void apply(const std::vector<daq::Action>& acts) {
    for (auto a : acts) {
      log.push_back(a);
      if (a.kind == ActionKind::stop) dir = 0;
      if (a.kind == ActionKind::set_speed) speed_mm_min = a.speed_mm_min;
      if (a.kind == ActionKind::move_down) dir = -1;
      if (a.kind == ActionKind::move_up) dir = +1;
    }
  }
  void step(double dt_s) {
    travel_mm += dir * speed_mm_min / 60.0 * dt_s;
    max_depth = std::max(max_depth, surface_mm - travel_mm);
  }
};

// Runs the runner against the plant with 5 ms force frames and 10 ms position polls.
void run(TrialRunner& r, Plant& p, double max_s, const std::function<void(std::int64_t)>& hook = {}) {
  std::int64_t t = 0;
  r.start(t);
  p.apply(r.take_actions());
  for (; t < static_cast<std::int64_t>(max_s * 1e9) && !r.finished(); t += 5 * kMs) {
    p.step(0.005);
    if (hook) hook(t);
    if (!p.indicator_silent) {
      common::ForceSample f;
      f.mono_ns = t;
      f.force_n = p.force() + 0.3;  // +0.3 N load-cell offset that zeroing must remove
      f.overload = p.overload_now;
      r.on_force(f);
      p.apply(r.take_actions());
    }
    if (t % (10 * kMs) == 0 && !p.stand_silent) {
      r.on_position({t, 0, p.travel_mm});
      p.apply(r.take_actions());
    }
    r.on_tick(t);
    p.apply(r.take_actions());
  }
}

daq::RunnerConfig fast_config() {
  daq::RunnerConfig c;
  c.method = *common::find_builtin_method("paper-500");
  c.method.penetration_depth_mm = 10.0;
  c.method.extraction_speed_mm_min = 120.0;  // the logic, not the real 5 mm/min, is under test
  c.method.approach_speed_mm_min = 60.0;
  return c;
}

std::vector<Phase> phases_of(std::vector<common::PhaseEvent> ev) {
  std::vector<Phase> v;
  for (auto& e : ev) v.push_back(e.phase);
  return v;
}

}  // namespace

TEST(TrialRunner, CompletesTheProtocolInOrder) {
  TrialRunner r(fast_config());
  Plant p;
  std::vector<common::PhaseEvent> events;
  run(r, p, 120, [&](std::int64_t) {
    auto e = r.take_phase_events();
    events.insert(events.end(), e.begin(), e.end());
  });
  auto e = r.take_phase_events();
  events.insert(events.end(), e.begin(), e.end());
  ASSERT_EQ(r.outcome(), daq::Outcome::completed) << r.abort_reason();
  EXPECT_EQ(phases_of(events), (std::vector<Phase>{Phase::zeroing, Phase::approach, Phase::penetration,
                                                    Phase::hold, Phase::extraction, Phase::return_home, Phase::done}));
  EXPECT_NEAR(r.zero_offset_n(), 0.3, 1e-9);
  // Contact where the soil pushes back 0.5 N (threshold) = 0.25 mm below the surface;
  // the travel is extrapolated to the frame's time, so only one frame of motion is left
  // (60 mm/min x 5 ms = 0.005 mm).
  EXPECT_NEAR(r.contact_travel_mm(), -5.25, 0.006);
  // Stopped at depth, with the overshoot of one poll at 500 mm/min (0.083 mm) at most.
  EXPECT_GE(r.max_depth_mm(), 10.0);
  // The runner saw the deepest point (plant depth is below the surface, the runner's
  // below the contact point).
  EXPECT_NEAR(p.max_depth - (p.surface_mm - r.contact_travel_mm()), r.max_depth_mm(), 1e-9);
  EXPECT_LE(r.max_depth_mm(), 10.0 + 0.09);
  // Parked at the return height above contact, and the last command is a stop.
  EXPECT_GE(p.travel_mm, r.contact_travel_mm() + 10.0);
  EXPECT_EQ(p.log.back().kind, ActionKind::stop);
  EXPECT_EQ(p.dir, 0);
}

TEST(TrialRunner, SpeedsFollowTheMethod) {
  auto cfg = fast_config();
  TrialRunner r(cfg);
  Plant p;
  run(r, p, 120);
  std::vector<double> speeds;
  for (auto a : p.log)
    if (a.kind == ActionKind::set_speed) speeds.push_back(a.speed_mm_min);
  EXPECT_EQ(speeds, (std::vector<double>{cfg.method.approach_speed_mm_min, cfg.method.penetration_speed_mm_min,
                                         cfg.method.extraction_speed_mm_min, cfg.method.return_speed_mm_min}));
}

TEST(TrialRunner, OverloadFrameStopsFirst) {
  TrialRunner r(fast_config());
  Plant p;
  run(r, p, 60, [&](std::int64_t t) { p.overload_now = t > 600 * kMs; });
  EXPECT_EQ(r.outcome(), daq::Outcome::aborted);
  EXPECT_NE(r.abort_reason().find("overload"), std::string::npos);
  EXPECT_EQ(p.dir, 0);
}

TEST(TrialRunner, ForceLimitAborts) {
  auto cfg = fast_config();
  cfg.method.force_limit_n = 10.0;  // 5 mm into a 2 N/mm soil
  TrialRunner r(cfg);
  Plant p;
  run(r, p, 60);
  EXPECT_EQ(r.outcome(), daq::Outcome::aborted);
  EXPECT_NE(r.abort_reason().find("beyond the limit"), std::string::npos) << r.abort_reason();
  EXPECT_EQ(p.dir, 0);
  EXPECT_LT(r.max_depth_mm(), 5.3);
}

TEST(TrialRunner, SilentIndicatorAborts) {
  TrialRunner r(fast_config());
  Plant p;
  run(r, p, 60, [&](std::int64_t t) { p.indicator_silent = t > 2000 * kMs; });
  EXPECT_EQ(r.outcome(), daq::Outcome::aborted);
  EXPECT_NE(r.abort_reason().find("no frame from the indicator"), std::string::npos);
  EXPECT_EQ(p.dir, 0);
}

TEST(TrialRunner, SilentStandAborts) {
  TrialRunner r(fast_config());
  Plant p;
  run(r, p, 60, [&](std::int64_t t) { p.stand_silent = t > 1500 * kMs; });
  EXPECT_EQ(r.outcome(), daq::Outcome::aborted);
  EXPECT_NE(r.abort_reason().find("no answer from the stand"), std::string::npos);
  EXPECT_EQ(p.dir, 0);
}

TEST(TrialRunner, SoftLimitAborts) {
  auto cfg = fast_config();
  cfg.soft_lower_mm = -8.0;  // above the 10 mm target depth
  TrialRunner r(cfg);
  Plant p;
  run(r, p, 60);
  EXPECT_EQ(r.outcome(), daq::Outcome::aborted);
  EXPECT_NE(r.abort_reason().find("soft limits"), std::string::npos);
  EXPECT_GE(p.travel_mm, -8.05);
}

TEST(TrialRunner, NoContactWithinApproachTravel) {
  auto cfg = fast_config();
  cfg.method.max_approach_mm = 3.0;  // the surface is 5 mm down
  TrialRunner r(cfg);
  Plant p;
  run(r, p, 60);
  EXPECT_EQ(r.outcome(), daq::Outcome::aborted);
  EXPECT_NE(r.abort_reason().find("no contact"), std::string::npos);
  EXPECT_FALSE(r.contact_found());
}

TEST(TrialRunner, UserAbortKeepsStateAndStops) {
  TrialRunner r(fast_config());
  Plant p;
  run(r, p, 60, [&](std::int64_t t) {
    if (t == 1500 * kMs) {
      r.abort("rig abort by operator", t);
      p.apply(r.take_actions());
    }
  });
  EXPECT_EQ(r.outcome(), daq::Outcome::aborted);
  EXPECT_EQ(r.abort_reason(), "rig abort by operator");
  EXPECT_EQ(p.log.back().kind, ActionKind::stop);
}

TEST(TrialRunner, HardwareZeroPath) {
  auto cfg = fast_config();
  cfg.software_zero = false;
  TrialRunner r(cfg);
  r.start(0);
  auto acts = r.take_actions();
  ASSERT_EQ(acts.size(), 2u);
  EXPECT_EQ(acts[0].kind, ActionKind::stop);
  EXPECT_EQ(acts[1].kind, ActionKind::zero_indicator);
  r.on_zero_result(false, "'!' (could not execute)", kMs);
  EXPECT_EQ(r.outcome(), daq::Outcome::aborted);
  EXPECT_NE(r.abort_reason().find("zero failed"), std::string::npos);
}

TEST(TrialRunner, HoldWaitsBeforeExtraction) {
  auto cfg = fast_config();
  cfg.method.hold_s = 0.5;
  TrialRunner r(cfg);
  Plant p;
  std::int64_t hold_at = -1, ext_at = -1;
  run(r, p, 120, [&](std::int64_t) {
    for (auto& e : r.take_phase_events()) {
      if (e.phase == Phase::hold) hold_at = e.mono_ns;
      if (e.phase == Phase::extraction) ext_at = e.mono_ns;
    }
  });
  ASSERT_GE(hold_at, 0);
  EXPECT_NEAR((ext_at - hold_at) * 1e-9, 0.5, 0.011);  // the crosshead stops at once here
  EXPECT_EQ(r.outcome(), daq::Outcome::completed);
}

TEST(TrialRunner, StandThatDoesNotStopAtDepthAborts) {
  TrialRunner r(fast_config());
  Plant p;
  bool ignore_stops = false;
  std::int64_t t = 0;
  r.start(t);
  p.apply(r.take_actions());
  for (; t < 60'000 * kMs && !r.finished(); t += 5 * kMs) {
    p.step(0.005);
    common::ForceSample f;
    f.mono_ns = t;
    f.force_n = std::min(p.force(), 100.0);
    r.on_force(f);
    auto acts = r.take_actions();
    if (r.phase() == Phase::hold) ignore_stops = true;
    if (!ignore_stops) p.apply(acts);
    if (t % (10 * kMs) == 0) r.on_position({t, 0, p.travel_mm});
    acts = r.take_actions();
    if (r.phase() == Phase::hold) ignore_stops = true;  // the stand ignores the stop at depth
    if (!ignore_stops) p.apply(acts);
    r.on_tick(t);
    r.take_actions();
  }
  EXPECT_EQ(r.outcome(), daq::Outcome::aborted);
  EXPECT_NE(r.abort_reason().find("did not stop"), std::string::npos) << r.abort_reason();
}

TEST(FrameRate, RefusesTheFactoryDefaultInterval) {
  auto m = *common::find_builtin_method("paper-500");
  auto msg = daq::frame_rate_problem(2.0, m);  // menu 2202 default 50 x 10 ms = 2 frames/s
  ASSERT_TRUE(msg);
  EXPECT_NE(msg->find("2202"), std::string::npos);
  EXPECT_NE(msg->find("41.7"), std::string::npos);
  EXPECT_FALSE(daq::frame_rate_problem(100.0, m));
  EXPECT_FALSE(daq::frame_rate_problem(5.0, *common::find_builtin_method("paper-50")));
}
