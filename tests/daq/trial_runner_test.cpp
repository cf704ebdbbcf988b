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

// The soil still pulls at -0.4 N for the first 1 mm above the contact point, with one
// reading in four 0.3 N higher (inside the 0.2 N band): the extraction must not end on such
// a reading, only once the force has settled (the median of 0.5 s within the band).
TEST(TrialRunner, ExtractionEndsOnASettledBaselineNotOneNoisySample) {
  TrialRunner r(fast_config());
  Plant p;
  int reading = 0;
  p.extra_force = [&reading](double depth) {
    const double noise = (++reading % 4 == 0) ? 0.3 : 0.0;
    return depth > -1.25 ? -0.4 + noise : 0.02 * ((reading % 3) - 1);  // then 0 +- 0.02 N
  };
  double above_contact_at_end_mm = -1.0;
  run(r, p, 120, [&](std::int64_t) {
    if (r.phase() == Phase::return_home && above_contact_at_end_mm < 0)
      above_contact_at_end_mm = p.travel_mm - r.contact_travel_mm();
  });
  ASSERT_EQ(r.outcome(), daq::Outcome::completed) << r.abort_reason();
  // The pull ends 1.25 mm above the surface, 1.5 mm above contact (0.25 mm below it); the
  // median settles once half the 0.5 s window (0.25 s at 120 mm/min: 0.5 mm) is at zero.
  // The first noisy reading, at the surface, would have ended it 0.25 mm above contact.
  EXPECT_GT(above_contact_at_end_mm, 1.5);
  EXPECT_LT(above_contact_at_end_mm, 2.0 + 0.1);
  EXPECT_LT(above_contact_at_end_mm, fast_config().method.extraction_overtravel_mm) << "ended on the overtravel";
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
  EXPECT_TRUE(r.retreat_wanted()) << "a force-limit abort retreats";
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
  EXPECT_TRUE(r.retreat_wanted()) << "a soft-limit abort retreats (up, back inside the limits)";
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
  EXPECT_FALSE(r.retreat_wanted()) << "a stand that ignores stops is not driven again";
}

// After an abort in the soil the cone retreats above the contact (rigd, stand_motion.hpp)
// unless the abort was an instrument fault: then motion is only stopped.
// (A force-limit and a soft-limit abort: ForceLimitAborts, SoftLimitAborts.)
enum class AbortCause { operator_abort, port_fault, overload, indicator_silent, stand_silent };
class RetreatAfterAbort : public ::testing::TestWithParam<std::pair<AbortCause, bool>> {};

TEST_P(RetreatAfterAbort, OnlyWhenTheInstrumentsCanBeTrusted) {
  // Not a structured binding: clang 14 cannot capture one in the lambda below.
  const AbortCause cause = GetParam().first;
  const bool retreats = GetParam().second;
  auto cfg = fast_config();
  TrialRunner r(cfg);
  Plant p;
  std::int64_t in_soil_at = -1;
  run(r, p, 60, [&](std::int64_t t) {
    if (r.phase() != Phase::penetration) return;
    if (in_soil_at < 0) in_soil_at = t;
    if (t - in_soil_at < 200 * kMs) return;  // 1.7 mm into the soil at 500 mm/min
    switch (cause) {
      case AbortCause::operator_abort: r.abort("rig abort", t); break;
      case AbortCause::port_fault: r.on_fault("stand: port vanished", t); break;
      case AbortCause::overload: p.overload_now = true; break;
      case AbortCause::indicator_silent: p.indicator_silent = true; break;
      case AbortCause::stand_silent: p.stand_silent = true; break;
    }
    p.apply(r.take_actions());
  });
  ASSERT_EQ(r.outcome(), daq::Outcome::aborted);
  ASSERT_TRUE(r.contact_found());
  EXPECT_EQ(r.retreat_wanted(), retreats) << r.abort_reason();
  EXPECT_EQ(p.dir, 0) << "stopped first either way";
}

INSTANTIATE_TEST_SUITE_P(
    Causes, RetreatAfterAbort,
    ::testing::Values(std::pair{AbortCause::operator_abort, true}, std::pair{AbortCause::port_fault, false},
                      std::pair{AbortCause::overload, false}, std::pair{AbortCause::indicator_silent, false},
                      std::pair{AbortCause::stand_silent, false}));

TEST(RetreatAfterAbort, NotWithoutAContact) {
  TrialRunner r(fast_config());
  Plant p;
  run(r, p, 60, [&](std::int64_t t) {
    if (t == 1500 * kMs) r.abort("rig abort", t);  // approaching, 5 mm above the soil
  });
  ASSERT_EQ(r.outcome(), daq::Outcome::aborted);
  EXPECT_FALSE(r.contact_found());
  EXPECT_FALSE(r.retreat_wanted());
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

namespace {
// Like run(), but the plant loses the actions `lost(action, phase, t)` says it loses (a
// byte lost on the line). Force frames every 5 ms, travel readings every 10 ms.
void run_losing(TrialRunner& r, Plant& p, double max_s,
                const std::function<bool(const daq::Action&, Phase, std::int64_t)>& lost) {
  std::int64_t t = 0;
  auto apply = [&] {
    for (const auto& a : r.take_actions())
      if (!lost(a, r.phase(), t)) p.apply({a});
  };
  r.start(t);
  apply();
  for (; t < static_cast<std::int64_t>(max_s * 1e9) && !r.finished(); t += 5 * kMs) {
    p.step(0.005);
    common::ForceSample f;
    f.mono_ns = t;
    f.force_n = p.force();
    r.on_force(f);
    apply();
    if (t % (10 * kMs) == 0) {
      r.on_position({t, 0, p.travel_mm});
      apply();
    }
    r.on_tick(t);
    apply();
  }
}

// The time of the abort (the done event), or -1.
std::int64_t abort_time(TrialRunner& r) {
  for (const auto& e : r.take_phase_events())
    if (e.phase == Phase::done && r.outcome() == daq::Outcome::aborted) return e.mono_ns;
  return -1;
}
}  // namespace

// A stop at depth that the stand never got is sent again within kStopRepeatNs (<= 100 ms),
// not only at the hold's 2 s abort: at 500 mm/min the overtravel stays under 1 mm.
TEST(TrialRunner, LostStopAtDepthIsRepeatedWithin100ms) {
  TrialRunner r(fast_config());
  Plant p;
  std::vector<std::int64_t> stops_in_hold;
  run_losing(r, p, 120, [&](const daq::Action& a, Phase ph, std::int64_t t) {
    if (a.kind != ActionKind::stop || ph != Phase::hold) return false;
    stops_in_hold.push_back(t);
    return stops_in_hold.size() == 1;  // the first stop at depth is lost
  });
  ASSERT_EQ(r.outcome(), daq::Outcome::completed) << r.abort_reason();
  ASSERT_GE(stops_in_hold.size(), 2u);
  EXPECT_LE(stops_in_hold[1] - stops_in_hold[0], 100 * kMs);
  const double overtravel_mm = r.max_depth_mm() - r.config().method.penetration_depth_mm;
  EXPECT_LT(overtravel_mm, 1.0) << "overtravel past the target depth at 500 mm/min";
}

// A stop that does take effect is not repeated: the next reading shows the crosshead at rest.
TEST(TrialRunner, StopThatTakesEffectIsNotRepeated) {
  TrialRunner r(fast_config());
  Plant p;
  int stops_in_hold = 0;
  run_losing(r, p, 120, [&](const daq::Action& a, Phase ph, std::int64_t) {
    if (a.kind == ActionKind::stop && ph == Phase::hold) ++stops_in_hold;
    return false;
  });
  ASSERT_EQ(r.outcome(), daq::Outcome::completed) << r.abort_reason();
  EXPECT_EQ(stops_in_hold, 1);
}

// Every moving phase aborts, naming itself, when its move command is lost: within
// 1.5 x distance / speed + 2 s, not never.
struct LostMove {
  Phase phase;
  const char* name;
  double bound_s;  // from the phase start, for fast_config()
};
class PhaseTimeout : public ::testing::TestWithParam<LostMove> {};

TEST_P(PhaseTimeout, LostMoveCommandAbortsNamingThePhase) {
  const LostMove lm = GetParam();
  TrialRunner r(fast_config());
  Plant p;
  std::int64_t phase_start = -1;
  std::vector<common::PhaseEvent> events;
  run_losing(r, p, 2000, [&](const daq::Action& a, Phase ph, std::int64_t t) {
    if (ph != lm.phase) return false;
    if (phase_start < 0) phase_start = t;
    // The move (and its speed) never reach the stand.
    return a.kind == ActionKind::move_down || a.kind == ActionKind::move_up || a.kind == ActionKind::set_speed;
  });
  ASSERT_EQ(r.outcome(), daq::Outcome::aborted) << "the phase waited for ever";
  EXPECT_NE(r.abort_reason().find(std::string(lm.name) + " did not end within"), std::string::npos) << r.abort_reason();
  const std::int64_t at = abort_time(r);
  ASSERT_GE(phase_start, 0);
  // Extraction: from the depth actually reached (the stop's overtravel included).
  const double bound_s = lm.phase == Phase::extraction ? 1.5 * (r.max_depth_mm() + 5.0) / 2.0 + 2.0 : lm.bound_s;
  EXPECT_NEAR((at - phase_start) * 1e-9, bound_s, 0.02) << r.abort_reason();
}

// fast_config: approach 60 mm at 60 mm/min; penetration 10 mm at 500 mm/min; extraction
// the depth reached (10 mm + the stop's overtravel) + 5 mm overtravel at 120 mm/min;
// return 10 mm at 100 mm/min.
INSTANTIATE_TEST_SUITE_P(TrialRunner, PhaseTimeout,
                         ::testing::Values(LostMove{Phase::approach, "approach", 1.5 * 60.0 + 2.0},
                                           LostMove{Phase::penetration, "penetration", 1.5 * 1.2 + 2.0},
                                           LostMove{Phase::extraction, "extraction", 1.5 * 7.5 + 2.0},
                                           LostMove{Phase::return_home, "return", 1.5 * 6.0 + 2.0}),
                         [](const auto& info) { return std::string(info.param.name); });

// A cone left in the soil: the software zero refuses the preload, naming the force and
// how to clear it, before any motion.
TEST(TrialRunner, ZeroRefusesAPreload) {
  TrialRunner r(fast_config());
  Plant p;
  p.surface_mm = 10.0;  // the cone is 10 mm deep: 20 N
  bool moved = false;
  run_losing(r, p, 10, [&](const daq::Action& a, Phase, std::int64_t) {
    moved |= a.kind == ActionKind::move_down || a.kind == ActionKind::move_up;
    return false;
  });
  ASSERT_EQ(r.outcome(), daq::Outcome::aborted);
  EXPECT_FALSE(moved);
  EXPECT_NE(r.abort_reason().find("zero refused"), std::string::npos) << r.abort_reason();
  EXPECT_NE(r.abort_reason().find("20.0 N"), std::string::npos) << r.abort_reason();
  EXPECT_NE(r.abort_reason().find("rig abort"), std::string::npos) << r.abort_reason();
  EXPECT_EQ(r.zero_offset_n(), 0.0);
}

TEST(ZeroPreload, BoundIsTheConfiguredLimit) {
  EXPECT_FALSE(daq::zero_preload_problem(19.6, 19.62));
  EXPECT_FALSE(daq::zero_preload_problem(-19.6, 19.62));
  auto msg = daq::zero_preload_problem(-25.0, 19.62);
  ASSERT_TRUE(msg);
  EXPECT_NE(msg->find("-25.0 N"), std::string::npos) << *msg;
  EXPECT_NE(msg->find("19.6 N"), std::string::npos) << *msg;
}

TEST(StandPoll, RefusesASpeedThePollIntervalCannotWatch) {
  auto m = *common::find_builtin_method("paper-500");  // fastest speed 500 mm/min
  EXPECT_FALSE(daq::stand_poll_problem(20.0, m));      // 0.17 mm per reading
  EXPECT_FALSE(daq::stand_poll_problem(60.0, m));      // 0.50 mm
  auto msg = daq::stand_poll_problem(100.0, m);        // 0.83 mm
  ASSERT_TRUE(msg);
  EXPECT_NE(msg->find("0.83 mm"), std::string::npos) << *msg;
  EXPECT_NE(msg->find("poll_interval_ms to 60"), std::string::npos) << *msg;
}

// Slow phases are polled once per display digit (0.01 mm), never slower than 100 ms apart,
// never faster than configured; travel between readings stays within one digit or the
// configured interval's travel, so stand_poll_problem's bound still holds.
TEST(StandPoll, SlowPhasesArePolledOncePerDisplayDigit) {
  using std::chrono::milliseconds;
  EXPECT_EQ(daq::travel_poll_interval(milliseconds(20), 500.0), milliseconds(20));  // 0.17 mm a reading
  EXPECT_EQ(daq::travel_poll_interval(milliseconds(20), 50.0), milliseconds(20));   // a digit takes 12 ms
  EXPECT_EQ(daq::travel_poll_interval(milliseconds(20), 20.0), milliseconds(30));   // a digit takes 30 ms
  EXPECT_EQ(daq::travel_poll_interval(milliseconds(20), 5.0), milliseconds(100));   // 120 ms, capped: 8.3 um
  EXPECT_EQ(daq::travel_poll_interval(milliseconds(20), 0.0), milliseconds(20));    // not moving: as configured
  EXPECT_EQ(daq::travel_poll_interval(milliseconds(150), 5.0), milliseconds(150));  // never faster than configured
  for (double v : {0.5, 5.0, 20.0, 50.0, 100.0, 500.0, 1100.0}) {
    const double per_poll_mm = v / 60'000.0 * daq::travel_poll_interval(milliseconds(20), v).count();
    EXPECT_LE(per_poll_mm, std::max(daq::kTravelDigitMm, v / 60'000.0 * 20) + 1e-12) << v << " mm/min";
  }
}

// The approach's fast part (TestMethod::fast_approach_mm): from the start down
// fast_approach_mm at fast_approach_speed_mm_min, then at approach_speed_mm_min to the
// contact. The plant's surface is 5 mm below the start.
namespace {
daq::RunnerConfig fast_approach_config(double fast_mm) {
  auto c = fast_config();
  c.method.fast_approach_mm = fast_mm;
  c.method.fast_approach_speed_mm_min = 300.0;  // 5 mm/s, 0.05 mm per 10 ms reading
  return c;
}
// The time of the first event of `phase`, or -1.
std::int64_t time_of(const std::vector<common::PhaseEvent>& events, Phase phase) {
  for (const auto& e : events)
    if (e.phase == phase) return e.mono_ns;
  return -1;
}
}  // namespace

TEST(FastApproach, CoversItsDistanceFastThenFindsTheContactAtTheApproachSpeed) {
  TrialRunner r(fast_approach_config(3.0));
  Plant p;
  double slowed_at_mm = 1.0;  // the plant's travel when the approach speed went out
  std::vector<common::PhaseEvent> events;
  run_losing(r, p, 120, [&](const daq::Action& a, Phase ph, std::int64_t) {
    if (ph == Phase::approach && a.kind == ActionKind::set_speed && a.speed_mm_min == 60.0) slowed_at_mm = p.travel_mm;
    for (auto& e : r.take_phase_events()) events.push_back(e);
    return false;
  });
  ASSERT_EQ(r.outcome(), daq::Outcome::completed) << r.abort_reason();
  std::vector<double> speeds;
  for (auto a : p.log)
    if (a.kind == ActionKind::set_speed) speeds.push_back(a.speed_mm_min);
  EXPECT_EQ(speeds, (std::vector<double>{300.0, 60.0, 500.0, 120.0, 100.0}));
  // Slowed once 3 mm were covered since the approach's first reading, at most one reading
  // (0.05 mm at 300 mm/min) late; that first reading itself is up to one reading in.
  EXPECT_LE(slowed_at_mm, -3.0);
  EXPECT_GE(slowed_at_mm, -3.0 - 2 * 0.05 - 1e-9);
  // The contact is found at the approach speed, as precisely as without the fast part.
  EXPECT_NEAR(r.contact_travel_mm(), -5.25, 0.006);
  // 3 mm at 5 mm/s and 2.25 mm at 1 mm/s: 2.85 s instead of 5.25 s. Up to two readings
  // (0.1 mm) of fast travel more: the one before the approach's first reading, the one
  // that crosses 3 mm.
  const double approach_s = (time_of(events, Phase::penetration) - time_of(events, Phase::approach)) * 1e-9;
  EXPECT_GE(approach_s, 0.6 + 2.25 - 0.1 * (1.0 - 1.0 / 5.0) - 0.005);
  EXPECT_LE(approach_s, 0.6 + 2.25 + 0.005);
}

TEST(FastApproach, AContactDuringTheFastPartIsTheContact) {
  TrialRunner r(fast_approach_config(8.0));  // the surface is 5 mm down: met while fast
  Plant p;
  run(r, p, 120);
  ASSERT_EQ(r.outcome(), daq::Outcome::completed) << r.abort_reason();
  ASSERT_TRUE(r.contact_found());
  // 0.5 N at 2 N/mm is 0.25 mm into the soil; at 300 mm/min one 5 ms frame is 0.025 mm.
  EXPECT_NEAR(r.contact_travel_mm(), -5.25, 0.026);
  for (auto a : p.log) EXPECT_NE(a.speed_mm_min, 60.0) << "slowed down after the contact";
}

TEST(FastApproach, TheForceLimitIsWatchedDuringTheFastPart) {
  TrialRunner r(fast_approach_config(8.0));
  Plant p;
  // Something hard 2 mm below the start: the first frame on it reads far over the limit.
  p.extra_force = [](double depth) { return depth > -3.0 ? 1000.0 : 0.0; };
  run(r, p, 30);
  ASSERT_EQ(r.outcome(), daq::Outcome::aborted);
  EXPECT_NE(r.abort_reason().find("beyond the limit"), std::string::npos) << r.abort_reason();
  EXPECT_EQ(p.dir, 0);
  EXPECT_GT(p.travel_mm, -2.0 - 0.03) << "stopped on the first frame";
}

// Off (0, the default) the approach is today's, action for action, whatever the fast speed.
TEST(FastApproach, OffByDefaultTheApproachIsUnchanged) {
  auto cfg = fast_config();
  ASSERT_EQ(cfg.method.fast_approach_mm, 0.0);
  TrialRunner plain(cfg);
  Plant a;
  run(plain, a, 120);
  cfg.method.fast_approach_speed_mm_min = 900.0;
  TrialRunner with_speed(cfg);
  Plant b;
  run(with_speed, b, 120);
  ASSERT_EQ(a.log.size(), b.log.size());
  for (std::size_t i = 0; i < a.log.size(); ++i) {
    EXPECT_EQ(a.log[i].kind, b.log[i].kind) << i;
    EXPECT_EQ(a.log[i].speed_mm_min, b.log[i].speed_mm_min) << i;
  }
  EXPECT_EQ(plain.contact_travel_mm(), with_speed.contact_travel_mm());
}

// Each part has its deadline: a move lost in the fast part aborts after 1.5 x its distance
// at its speed + 2 s; one lost in the slow part after 1.5 x the rest of max_approach_mm at
// the approach speed + 2 s from the switch.
TEST(FastApproach, EachPartHasItsOwnDeadline) {
  {
    TrialRunner r(fast_approach_config(3.0));
    Plant p;
    std::int64_t approach_at = -1;
    run_losing(r, p, 200, [&](const daq::Action& a, Phase ph, std::int64_t t) {
      if (ph != Phase::approach) return false;
      if (approach_at < 0) approach_at = t;
      return a.kind == ActionKind::move_down || a.kind == ActionKind::set_speed;
    });
    ASSERT_EQ(r.outcome(), daq::Outcome::aborted);
    EXPECT_NE(r.abort_reason().find("approach did not end within 2.9 s (1.5 x 3.00 mm at 300.0 mm/min"),
              std::string::npos)
        << r.abort_reason();
    EXPECT_NEAR((abort_time(r) - approach_at) * 1e-9, 1.5 * 3.0 / 5.0 + 2.0, 0.02);
  }
  {
    auto cfg = fast_approach_config(3.0);
    cfg.method.max_approach_mm = 20.0;
    TrialRunner r(cfg);
    Plant p;
    std::int64_t slowed_at = -1;
    double travelled_mm = 0;
    run_losing(r, p, 200, [&](const daq::Action& a, Phase ph, std::int64_t t) {
      if (ph != Phase::approach || a.kind == ActionKind::stop || slowed_at >= 0) return slowed_at >= 0;
      if (a.kind == ActionKind::set_speed && a.speed_mm_min == 60.0) {
        slowed_at = t;
        travelled_mm = r.approach_travel_mm();  // from the approach's first reading
        p.dir = 0;  // the stand stalls as it slows down, its commands from here on lost
        return true;
      }
      return false;
    });
    ASSERT_EQ(r.outcome(), daq::Outcome::aborted);
    ASSERT_GE(slowed_at, 0);
    EXPECT_FALSE(r.contact_found());
    EXPECT_NE(r.abort_reason().find("at 60.0 mm/min + 2 s"), std::string::npos) << r.abort_reason();
    EXPECT_GE(travelled_mm, 3.0);
    EXPECT_NEAR((abort_time(r) - slowed_at) * 1e-9, 1.5 * (20.0 - travelled_mm) + 2.0, 0.006);  // one tick
  }
}

// The live display's peaks follow the stored results' rules (common::analyse).
TEST(RunningPeaks, CompressiveInPenetrationAndHoldAdhesiveInExtraction) {
  daq::RunningPeaks peaks;
  peaks.add(Phase::approach, 0.4);
  EXPECT_FALSE(peaks.compressive_n);
  peaks.add(Phase::penetration, 12.0);
  peaks.add(Phase::hold, 15.5);
  peaks.add(Phase::hold, 14.0);
  EXPECT_EQ(peaks.compressive_n, std::optional<double>(15.5));
  EXPECT_FALSE(peaks.adhesive_n);
  peaks.add(Phase::extraction, 3.0);  // still compressed: no adhesion yet, but the phase is reached
  EXPECT_EQ(peaks.adhesive_n, std::optional<double>(0.0));
  peaks.add(Phase::extraction, -0.8);
  peaks.add(Phase::extraction, -0.3);
  peaks.add(Phase::return_home, -2.0);  // clear of the soil: not adhesion
  EXPECT_EQ(peaks.adhesive_n, std::optional<double>(0.8));
  EXPECT_EQ(peaks.compressive_n, std::optional<double>(15.5));
}

// The fast part's speed counts for the poll check only when the fast part is on.
TEST(StandPoll, TheFastApproachSpeedCountsWhenItIsUsed) {
  auto m = *common::find_builtin_method("paper-500");
  m.fast_approach_speed_mm_min = 1100.0;
  EXPECT_FALSE(daq::stand_poll_problem(40.0, m));  // off: 500 mm/min x 40 ms = 0.33 mm
  m.fast_approach_mm = 20.0;
  auto msg = daq::stand_poll_problem(40.0, m);     // 1100 mm/min x 40 ms = 0.73 mm
  ASSERT_TRUE(msg);
  EXPECT_NE(msg->find("up to 1100 mm/min"), std::string::npos) << *msg;
}
