// daq::StandMotion (manual moves, the retreat after an abort) against a simulated stand
// that integrates the commanded speed; below_contact_problem and motion_problem. No ports.
#include <gtest/gtest.h>

#include <cmath>

#include "rig/daq/stand_motion.hpp"

using namespace rig;
using daq::ActionKind;
using daq::MotionEnd;
using daq::MotionOrder;
using daq::MotionWatch;
using daq::StandMotion;

namespace {
constexpr std::int64_t kMs = 1'000'000;

struct Stand {
  double travel_mm = 0.0, speed_mm_min = 0.0;
  int dir = 0;
  int stops = 0, ignore_stops = 0;
  void apply(const std::vector<daq::Action>& acts) {
    for (auto a : acts) {
      if (a.kind == ActionKind::stop) {
        ++stops;
        if (ignore_stops > 0) --ignore_stops;
        else dir = 0;
      }
      if (a.kind == ActionKind::set_speed) speed_mm_min = a.speed_mm_min;
      if (a.kind == ActionKind::move_up) dir = +1;
      if (a.kind == ActionKind::move_down) dir = -1;
    }
  }
};

struct Sim {
  Stand stand;
  std::function<double(double)> force = [](double) { return 0.0; };  // of travel
  bool indicator_silent = false, stand_silent = false, overload = false;
  std::int64_t t = 0;

  // 5 ms force frames, 20 ms travel polls, 10 ms ticks, until done or max_s.
  void run(StandMotion& m, double max_s, const std::function<void()>& hook = {}) {
    m.start(t);
    stand.apply(m.take_actions());
    const std::int64_t end = t + static_cast<std::int64_t>(max_s * 1e9);
    for (; t < end && !m.done(); t += 5 * kMs) {
      stand.travel_mm += stand.dir * stand.speed_mm_min / 60.0 * 0.005;
      if (hook) hook();
      if (!indicator_silent) m.on_force(force(stand.travel_mm), overload, t);
      if (t % (20 * kMs) == 0 && !stand_silent) m.on_position(stand.travel_mm, t);
      if (t % (10 * kMs) == 0) m.on_tick(t);
      stand.apply(m.take_actions());
    }
  }
};

MotionWatch watch() {
  MotionWatch w;
  w.soft_lower_mm = -50.0;
  w.soft_upper_mm = 20.0;
  return w;
}
MotionOrder jog(double from_mm, double mm, double speed = 20.0) { return {mm > 0, speed, from_mm + mm}; }
}  // namespace

TEST(StandMotion, JogStopsAtTheTargetAndWaitsForRest) {
  Sim s;
  StandMotion m(watch(), jog(0.0, -2.0), 0.0, 0);
  s.run(m, 30);
  ASSERT_TRUE(m.done());
  EXPECT_EQ(m.end(), MotionEnd::reached) << m.reason();
  // One 20 ms poll at 20 mm/min is 0.007 mm of lag.
  EXPECT_NEAR(s.stand.travel_mm, -2.0, 0.01);
  EXPECT_NEAR(m.moved_mm(), -2.0, 0.01);
  EXPECT_EQ(s.stand.dir, 0);
  EXPECT_EQ(s.stand.speed_mm_min, 20.0);
  EXPECT_EQ(s.stand.stops, 1) << "a stop that took effect is not repeated";
}

TEST(StandMotion, LostStopIsRepeatedUntilRest) {
  Sim s;
  StandMotion m(watch(), jog(0.0, 2.0, 100.0), 0.0, 0);
  s.stand.ignore_stops = 2;
  s.run(m, 30);
  EXPECT_EQ(m.end(), MotionEnd::reached) << m.reason();
  EXPECT_EQ(s.stand.stops, 3);
  EXPECT_EQ(s.stand.dir, 0);
  // Two lost stops at 100 mm/min, repeated every 50 ms (plus a poll to see each): < 0.3 mm.
  EXPECT_LT(s.stand.travel_mm - 2.0, 0.3);
}

TEST(StandMotion, StandThatNeverStopsEndsAsAFaultAfter2s) {
  Sim s;
  StandMotion m(watch(), jog(0.0, 1.0, 100.0), 0.0, 0);
  s.stand.ignore_stops = 1'000'000;
  s.run(m, 30);
  EXPECT_EQ(m.end(), MotionEnd::fault);
  EXPECT_NE(m.reason().find("did not stop"), std::string::npos) << m.reason();
}

TEST(StandMotion, DownStopsOnCompressionBeyondTheLimit) {
  Sim s;
  s.force = [](double travel) { return travel < -3.0 ? 4.0 * (-3.0 - travel) : 0.0; };  // 4 N/mm below -3 mm
  MotionOrder down{false, 20.0, std::nullopt};
  StandMotion m(watch(), down, 0.0, 0);
  s.run(m, 60);
  EXPECT_EQ(m.end(), MotionEnd::fault);
  EXPECT_NE(m.reason().find("zero_preload_limit_n"), std::string::npos) << m.reason();
  // 19.62 N = 4.9 mm into this soil.
  EXPECT_NEAR(s.stand.travel_mm, -3.0 - 19.62 / 4.0, 0.02);
}

TEST(StandMotion, UpIgnoresCompressionButStopsOnTension) {
  Sim s;
  s.stand.travel_mm = -10.0;
  // Compression above the down limit at the start (a cone left in the soil), falling as it
  // rises; then a specimen stuck to the cone pulls beyond the tension limit at -6 mm.
  s.force = [](double travel) { return travel < -8.0 ? 50.0 : travel < -6.0 ? 0.0 : -900.0; };
  StandMotion m(watch(), jog(-10.0, 10.0, 100.0), -10.0, 0);
  s.run(m, 60);
  EXPECT_EQ(m.end(), MotionEnd::fault);
  EXPECT_NE(m.reason().find("tension"), std::string::npos) << m.reason();
  EXPECT_NEAR(s.stand.travel_mm, -6.0, 0.02);
}

TEST(StandMotion, ContinuousMoveEndsAtTheSoftLimit) {
  Sim s;
  s.stand.travel_mm = 18.0;
  StandMotion m(watch(), MotionOrder{true, 100.0, std::nullopt}, 18.0, 0);
  s.run(m, 60);
  EXPECT_EQ(m.end(), MotionEnd::reached);
  EXPECT_NE(m.reason().find("soft upper limit"), std::string::npos) << m.reason();
  EXPECT_NEAR(s.stand.travel_mm, 20.0, 0.05);
}

TEST(StandMotion, ContinuousMoveEndsAfterItsTimeBound) {
  Sim s;
  StandMotion m(watch(), MotionOrder{false, 10.0, std::nullopt}, 0.0, 0);  // 10 mm in 60 s
  s.run(m, 120);
  EXPECT_EQ(m.end(), MotionEnd::reached);
  EXPECT_NE(m.reason().find("60 s"), std::string::npos) << m.reason();
  EXPECT_NEAR(s.stand.travel_mm, -10.0, 0.05);
}

TEST(StandMotion, StopFromOutside) {
  Sim s;
  StandMotion m(watch(), MotionOrder{true, 100.0, std::nullopt}, 0.0, 0);
  s.run(m, 10, [&] {
    if (s.t == 1000 * kMs) m.stop("rig stand stop", s.t);
  });
  EXPECT_EQ(m.end(), MotionEnd::stopped);
  EXPECT_EQ(m.reason(), "rig stand stop");
  EXPECT_NEAR(s.stand.travel_mm, 100.0 / 60.0, 0.02);
}

TEST(StandMotion, SilentInstrumentsAndOverloadStop) {
  {
    Sim s;
    StandMotion m(watch(), jog(0.0, 5.0), 0.0, 0);
    s.run(m, 30, [&] { s.indicator_silent = s.t > 1000 * kMs; });
    EXPECT_EQ(m.end(), MotionEnd::fault);
    EXPECT_NE(m.reason().find("no frame from the indicator"), std::string::npos) << m.reason();
    EXPECT_EQ(s.stand.dir, 0);
  }
  {
    Sim s;
    StandMotion m(watch(), jog(0.0, 5.0), 0.0, 0);
    s.run(m, 30, [&] { s.stand_silent = s.t > 1000 * kMs; });
    EXPECT_EQ(m.end(), MotionEnd::fault);
    EXPECT_NE(m.reason().find("no answer from the stand"), std::string::npos) << m.reason();
    EXPECT_GE(s.stand.stops, 1);
  }
  {
    Sim s;
    StandMotion m(watch(), jog(0.0, 5.0), 0.0, 0);
    s.run(m, 30, [&] { s.overload = s.t > 1000 * kMs; });
    EXPECT_EQ(m.end(), MotionEnd::fault);
    EXPECT_NE(m.reason().find("overload"), std::string::npos) << m.reason();
  }
}

TEST(StandMotion, LostMoveCommandEndsOnTheTimeBound) {
  Sim s;
  StandMotion m(watch(), jog(0.0, 1.0), 0.0, 0);  // 1 mm at 20 mm/min: 1.5 x 3 s + 2 s
  m.start(0);
  m.take_actions();  // the move is lost: the stand never moves
  std::int64_t t = 0;
  for (; t < 20'000 * kMs && !m.done(); t += 10 * kMs) {
    m.on_force(0.0, false, t);
    if (t % (20 * kMs) == 0) m.on_position(0.0, t);
    m.on_tick(t);
    m.take_actions();
  }
  EXPECT_EQ(m.end(), MotionEnd::fault);
  EXPECT_NE(m.reason().find("did not reach"), std::string::npos) << m.reason();
  EXPECT_NEAR(t * 1e-9, 6.5, 0.1);
}

TEST(MotionProblem, RefusesMovesPastTheSoftLimitsAndBadSpeeds) {
  const auto w = watch();
  EXPECT_FALSE(daq::motion_problem(w, jog(0.0, -2.0), 0.0));
  EXPECT_TRUE(daq::motion_problem(w, jog(0.0, -60.0), 0.0));           // target below -50
  EXPECT_TRUE(daq::motion_problem(w, MotionOrder{true, 20.0, {}}, 20.0));  // at the upper limit, up
  EXPECT_FALSE(daq::motion_problem(w, MotionOrder{true, 20.0, {}}, -60.0));  // below the lower, up: back inside
  EXPECT_TRUE(daq::motion_problem(w, jog(0.0, 1.0, 0.1), 0.0));
  EXPECT_TRUE(daq::motion_problem(w, jog(0.0, 1.0, 1000.0), 0.0));
}

TEST(BelowContact, RefusesAStartBelowTheLastContactBeyondTheTolerance) {
  EXPECT_FALSE(daq::below_contact_problem(-40.0, std::nullopt));  // no contact known
  EXPECT_FALSE(daq::below_contact_problem(-3.0, -3.125));         // above it
  EXPECT_FALSE(daq::below_contact_problem(-3.6, -3.125));         // within 0.5 mm
  auto why = daq::below_contact_problem(-43.0, -3.0);              // the technician's 40 mm
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("-43.00 mm"), std::string::npos) << *why;
  EXPECT_NE(why->find("-3.00 mm"), std::string::npos) << *why;
  EXPECT_NE(why->find("rig stand return"), std::string::npos) << *why;
}
