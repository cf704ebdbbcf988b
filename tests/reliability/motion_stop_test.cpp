// "Motion stops first": the stand is stopped, or stops itself, whatever is lost on the way.
//   - a stop at depth lost on the line (emulator ignore-stops) is repeated by rigd: the
//     cone goes < 1 mm past the target depth at 500 mm/min;
//   - a stand port error mid-motion (the emulator replugs the stand: the old pty reads
//     EIO) still gets a stop out at once, not at the next reconnect;
//   - rigd programs the stand's own travel limits before motion, and a stand that no
//     longer listens stops itself there;
//   - a start is refused with a preload on the cone (it sits in the soil) and with a
//     method faster than the stand poll interval can watch.
#include <SQLiteCpp/SQLiteCpp.h>

#include <thread>

#include "reliability.hpp"

using namespace rig;
using namespace rig::test;
using namespace rig::reliability;
using nlohmann::json;
using namespace std::chrono_literals;

class MotionStop : public RigTest {
 protected:
  void bring_up(const std::string& daemon_extra = "") {
    start_emulator(kEmulator);
    start_daemon(std::string(kDaemon) + daemon_extra);
    wait_connected();
    spec_ = add_specimen();
    add_method(short_method());
  }
  // The soil surface `mm` below the crosshead (negative: the cone is in the soil).
  void surface_below(double mm) {
    ASSERT_EQ(emu("set surface-mm " + std::to_string(emu_status().value("absolute_travel_mm", 0.0) - mm)), "ok");
  }
  db::Id spec_ = 0;
};

TEST_F(MotionStop, LostStopAtDepthIsRepeatedWithinAMillimetre) {
  bring_up();
  surface_below(3.0);
  json fin = start_and_follow(spec_, "rel-short", [&](const json& ev) {
    // The next stop the stand receives is the one at depth: it is lost.
    if (ev.value("event", "") == "phase" && ev.value("phase", "") == "penetration") emu("ignore-stops 1");
  }, 60s);
  ASSERT_EQ(fin.value("status", ""), "completed") << fin.dump();
  EXPECT_EQ(emu_status()["faults"].value("ignore_stops_pending", -1), 0) << "the stop at depth was not dropped";
  SQLite::Database db(db_path_, SQLite::OPEN_READONLY);
  SQLite::Statement q(db, "SELECT t.contact_travel_mm, min(p.travel_mm) FROM trials t JOIN position_samples p "
                          "ON p.trial_id = t.id WHERE t.id = ?");
  q.bind(1, fin.value("trial_id", 0L));
  ASSERT_TRUE(q.executeStep());
  const double target_mm = q.getColumn(0).getDouble() - short_method().penetration_depth_mm;
  const double overtravel_mm = target_mm - q.getColumn(1).getDouble();
  std::printf("lost stop at depth, 500 mm/min: overtravel past the target %.2f mm\n", overtravel_mm);
  EXPECT_LT(overtravel_mm, 1.0);
}

TEST_F(MotionStop, StandPortErrorMidMotionStillGetsAStopOut) {
  // A long reconnect interval: the stop must not wait for it.
  bring_up("[daemon]\nreconnect_interval_ms = 3000\n");
  surface_below(30.0);  // 6 s of approach at 300 mm/min
  json before, after;
  json fin = start_and_follow(spec_, "rel-short", [&](const json& ev) {
    if (ev.value("event", "") != "phase" || ev.value("phase", "") != "approach") return;
    std::this_thread::sleep_for(500ms);
    EXPECT_EQ(emu("replug stand"), "ok");  // the old pty is closed under rigd: read EIO
    before = emu_status();
  }, 60s);
  std::this_thread::sleep_for(1500ms);
  after = emu_status();
  EXPECT_EQ(fin.value("status", ""), "aborted") << fin.dump();
  EXPECT_NE(fin.value("reason", "").find("stand"), std::string::npos) << fin.dump();
  EXPECT_EQ(after.value("direction", ""), "stopped");
  // 0.5 mm at 300 mm/min = 100 ms after the port error (the reconnect would take up to 3 s).
  const double moved_mm = before.value("travel_mm", 0.0) - after.value("travel_mm", 0.0);
  std::printf("stand port error during the approach (300 mm/min): %.2f mm travelled after it\n", moved_mm);
  EXPECT_LT(moved_mm, 0.5);
}

TEST_F(MotionStop, StandStopsItselfAtTheLimitsRigdProgrammed) {
  bring_up();
  auto m = short_method();
  m.name = "rel-limits";
  m.max_approach_mm = 10.0;  // the lower limit 18 mm below the start: 3.6 s at 300 mm/min
  add_method(m);
  surface_below(200.0);  // no contact
  const double start_mm = emu_status().value("travel_mm", 0.0);
  const double expect_lower = start_mm - (m.max_approach_mm + m.penetration_depth_mm + 2.0);
  const double expect_upper = start_mm + std::max(m.return_height_mm, m.extraction_overtravel_mm) + 2.0;
  json fin = start_and_follow(spec_, "rel-limits", [&](const json& ev) {
    // The stand stops listening during the approach: rigd cannot stop it any more. Muted
    // once it moves: the limits (g, h) go out before the move, and a mute that came first
    // (a slow, sanitized emulator) would leave the stand parked, not testing its limits.
    if (ev.value("event", "") != "phase" || ev.value("phase", "") != "approach") return;
    for (int i = 0; i < 100 && emu_status().value("direction", "") == "stopped"; ++i)
      std::this_thread::sleep_for(20ms);
    emu("stand-mute on");
  }, 60s);
  EXPECT_EQ(fin.value("status", ""), "aborted") << fin.dump();
  json s;
  for (int i = 0; i < 150 && !(s = emu_status()).value("at_limit", false); ++i) std::this_thread::sleep_for(100ms);
  EXPECT_NEAR(s.value("lower_limit_mm", 0.0), expect_lower, 0.011) << s.dump();
  EXPECT_NEAR(s.value("upper_limit_mm", 0.0), expect_upper, 0.011) << s.dump();
  EXPECT_TRUE(s.value("at_limit", false)) << "the stand did not stop itself: " << s.dump();
  EXPECT_EQ(s.value("direction", ""), "stopped") << s.dump();
  EXPECT_NEAR(s.value("travel_mm", 0.0), expect_lower, 0.011) << s.dump();
  EXPECT_EQ(emu("stand-mute off"), "ok");
}

// Once the cone touches the soil rigd moves the stand's lower limit up to the contact point
// less the method's depth and the 2 mm margin: a stand that stops listening in the
// penetration stops itself 2 mm past the depth, not at the approach's far end (here the
// soft limit 27 mm further down).
TEST_F(MotionStop, StandsLowerLimitTightensToTheDepthAtContact) {
  bring_up();
  const auto m = short_method();
  surface_below(kSurfaceBelowStartMm);
  const double start_mm = emu_status().value("travel_mm", 0.0);
  const double approach_lower = std::max(kSoftLowerMm, start_mm - (m.max_approach_mm + m.penetration_depth_mm)) - 2.0;
  json fin = start_and_follow(spec_, "rel-short", [&](const json& ev) {
    if (ev.value("event", "") != "phase" || ev.value("phase", "") != "penetration") return;
    // Muted once the stand has the tightened limit (it follows the penetration's speed).
    for (int i = 0; i < 100 && emu_status().value("lower_limit_mm", approach_lower) <= approach_lower + 0.5; ++i)
      std::this_thread::sleep_for(5ms);
    emu("stand-mute on");
  }, 60s);
  EXPECT_EQ(fin.value("status", ""), "aborted") << fin.dump();
  const auto t = open_store()->trial(fin.value("trial_id", 0L));
  ASSERT_TRUE(t && t->contact_travel_mm);
  const double expect_lower = *t->contact_travel_mm - m.penetration_depth_mm - 2.0;
  json s;
  for (int i = 0; i < 150 && !(s = emu_status()).value("at_limit", false); ++i) std::this_thread::sleep_for(100ms);
  EXPECT_NEAR(s.value("lower_limit_mm", 0.0), expect_lower, 0.011) << s.dump();
  EXPECT_TRUE(s.value("at_limit", false)) << "the stand did not stop itself: " << s.dump();
  EXPECT_NEAR(s.value("travel_mm", 0.0), expect_lower, 0.011) << s.dump();
  std::printf("backstop: contact at %.2f mm, depth %.1f mm: the mute stand stopped itself at %.2f mm "
              "(before the contact: %.2f mm)\n",
              *t->contact_travel_mm, m.penetration_depth_mm, s.value("travel_mm", 0.0), approach_lower);
  EXPECT_EQ(emu("stand-mute off"), "ok");
}

TEST_F(MotionStop, StartIsRefusedWithAPreloadOnTheCone) {
  bring_up();
  surface_below(-8.0);  // the cone 8 mm deep in 4 N/mm soil: 32 N
  std::this_thread::sleep_for(300ms);
  const json r = start(spec_, "rel-short");
  EXPECT_FALSE(r.value("ok", true)) << r.dump();
  const std::string why = r.value("error", "");
  EXPECT_NE(why.find("zero refused"), std::string::npos) << why;
  EXPECT_NE(why.find("reads 3"), std::string::npos) << "names the force (32 N): " << why;
  EXPECT_NE(why.find("rig abort"), std::string::npos) << why;
  EXPECT_EQ(emu_status().value("direction", ""), "stopped");
  // Clear of the soil, the same start is accepted.
  surface_below(3.0);
  std::this_thread::sleep_for(300ms);
  json fin = start_and_follow(spec_, "rel-short", {}, 60s);
  EXPECT_EQ(fin.value("status", ""), "completed") << fin.dump();
}

TEST_F(MotionStop, MethodFasterThanThePollIntervalIsRefused) {
  bring_up("[stand]\npoll_interval_ms = 100\n");  // 500 mm/min: 0.83 mm between readings
  const json r = start(spec_, "rel-short");
  EXPECT_FALSE(r.value("ok", true)) << r.dump();
  EXPECT_NE(r.value("error", "").find("poll_interval_ms to 50"), std::string::npos) << r.dump();
}
