// The soft travel limits stop the stand: with no soil in reach the approach would run the
// cone into the container's bottom; rigd's soft lower limit (3 mm above the bottom,
// reliability.hpp) aborts the trial and stops the stand before its own limit switch.
#include <thread>

#include "reliability.hpp"

using namespace rig;
using namespace rig::test;
using namespace rig::reliability;
using nlohmann::json;
using namespace std::chrono_literals;

class SoftLimit : public RigTest {};

TEST_F(SoftLimit, StopsTheStandAboveTheContainerBottom) {
  start_emulator(kEmulator);
  start_daemon(kDaemon);
  wait_connected();
  const auto spec = add_specimen();
  add_method(short_method());
  // An empty container: no surface above the stand's lower switch.
  ASSERT_EQ(emu("set surface-mm -100"), "ok");
  json fin = start_and_follow(spec, "rel-short", {}, 30s);
  EXPECT_EQ(fin.value("status", ""), "aborted") << fin.dump();
  EXPECT_NE(fin.value("reason", "").find("outside the soft limits"), std::string::npos) << fin.dump();
  json st;
  for (int i = 0; i < 30 && (st = emu_status()).value("direction", "") != "stopped"; ++i)
    std::this_thread::sleep_for(100ms);
  EXPECT_EQ(st.value("direction", ""), "stopped") << st.dump();
  EXPECT_FALSE(st.value("at_limit", true)) << "the stand ran to its own limit switch: " << st.dump();
  // Past the soft limit by the stop's latency only: one 20 ms position poll and the
  // stop command at 300 mm/min (5 mm/s) are ~0.2 mm; 1 mm leaves room for a loaded host.
  const double travel = st.value("absolute_travel_mm", 0.0);
  EXPECT_LT(travel, kSoftLowerMm + 0.05) << st.dump();
  EXPECT_GT(travel, kSoftLowerMm - 1.0) << st.dump();
  EXPECT_GT(travel, kStandLowerLimitMm) << st.dump();
  std::printf("soft limit: approach into an empty container stopped at %.2f mm (soft limit %.1f mm, stand switch %.1f mm)\n",
              travel, kSoftLowerMm, kStandLowerLimitMm);
}
