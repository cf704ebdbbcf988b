// The real rig-emulate's stand port: motion in real time, limits, queries, and the soil
// law's peaks as the indicator's bytes show them over a full down/up cycle.
#include <gtest/gtest.h>

#include <atomic>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "emulator_process.hpp"
#include "rig/emulate/soil_law.hpp"

using namespace emu_test;

namespace {
double travel_of(const std::string& reply) {
  std::smatch m;
  const std::regex re(R"((-?\d+\.\d\d) mm\r\n)");
  if (!std::regex_match(reply, m, re)) throw std::runtime_error("bad travel reply '" + reply + "'");
  return std::stod(m[1]);
}
}  // namespace

TEST(EmulatorStand, MovesDownTenMillimetresInOneSecondAt600) {
  EmulatorProcess emu({});
  Serial stand(emu.stand_link);
  EXPECT_EQ(stand.ask("x"), "0.00 mm\r\n");
  stand.write("e0600.0");
  EXPECT_EQ(stand.ask("a"), "0600.0\r\n");
  stand.write("d");
  const auto t_down = Clock::now();
  EXPECT_EQ(stand.ask("p"), "DC\r\n");
  std::this_thread::sleep_until(t_down + 1000ms);
  stand.write("s");
  // The emulator integrates between the bytes it receives; on a loaded machine the test
  // may write `s` late, so the expectation uses the time the test actually let pass.
  const double moved_s = seconds_since(t_down);
  ASSERT_LT(moved_s, 1.2);
  EXPECT_NEAR(travel_of(stand.ask("x")), -10.0 * moved_s, 0.5);
  EXPECT_EQ(stand.ask("p"), "SC\r\n");
  const std::string n = stand.ask("n");
  EXPECT_TRUE(std::regex_match(n, std::regex(R"(-\d+\.\d\d mm,-?\d+\.\d\d N\r\n)"))) << n;
  stand.write("z");
  EXPECT_EQ(stand.ask("x"), "0.00 mm\r\n");
  stand.write("i");  // millimetres: accepted, no reply
  EXPECT_EQ(stand.read_for(0.1), "");
}

TEST(EmulatorStand, StopsItselfAtTheSoftLimits) {
  EmulatorProcess emu({});
  Serial stand(emu.stand_link);
  stand.write("g-002.00h001.50");
  EXPECT_EQ(stand.ask("v"), "-002.00\r\n");
  EXPECT_EQ(stand.ask("w"), "001.50\r\n");
  stand.write("e0600.0d");
  std::this_thread::sleep_for(400ms);  // 4 mm worth of motion, 2 mm allowed
  EXPECT_EQ(stand.ask("x"), "-2.00 mm\r\n");
  EXPECT_EQ(stand.ask("p"), "SL\r\n");
  stand.write("u");
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(stand.ask("x"), "1.50 mm\r\n");
}

TEST(EmulatorStand, SoilLawPeaksThroughTheBytes) {
  // Surface 1 mm below zero, lower limit at -6 mm: a 5 mm penetration at 1000 mm/min (no
  // specimen: no rate term, so the speed does not change the force),
  // a short hold, then extraction at 300 mm/min back above the surface.
  EmulatorProcess emu({"--surface-mm", "-1", "--lower-limit-mm", "-6", "--adc-rate", "200", "--baud", "115200"});
  Serial ind(emu.indicator_link), stand(emu.stand_link);
  std::atomic<bool> done{false};
  std::string bytes;
  std::thread reader([&] {
    while (!done) bytes += ind.read_for(0.05);
  });
  stand.write("e1000.0d");
  const auto t0 = Clock::now();
  while (stand.ask("p") != "SL\r\n" && seconds_since(t0) < 3.0) std::this_thread::sleep_for(20ms);
  std::this_thread::sleep_for(200ms);
  stand.write("e0300.0u");
  while (travel_of(stand.ask("x")) < 0.5 && seconds_since(t0) < 6.0) std::this_thread::sleep_for(20ms);
  stand.write("s");
  std::this_thread::sleep_for(100ms);
  done = true;
  reader.join();

  const auto frames = cas22_frames(bytes);
  ASSERT_GT(frames.size(), 200u);
  double max_n = -1e9, min_n = 1e9;
  for (const auto& f : frames) {
    const double n = weight_of(f.substr(9, 8)) * 9.80665;
    max_n = std::max(max_n, n);
    min_n = std::min(min_n, n);
  }
  rig::emulate::SoilLawParams law;
  law.surface_mm = -1.0;
  const double resolution_n = 0.02 * 9.80665, noise_sd_n = 0.5 * resolution_n;
  const double tol = resolution_n + 4 * noise_sd_n;
  EXPECT_NEAR(max_n, rig::emulate::loading_force_n(law, 5.0, 1000.0), tol);  // 6.99 N at 5 mm
  EXPECT_NEAR(min_n, -law.adhesive_n, tol);

  const auto status = nlohmann::json::parse(control_request(emu.control, "status"));
  EXPECT_NEAR(status["cycle"]["max_depth_mm"].get<double>(), 5.0, 1e-9);
  EXPECT_NEAR(status["cycle"]["law_compressive_peak_n"].get<double>(), rig::emulate::loading_force_n(law, 5.0, 1000.0), 1e-9);
  EXPECT_DOUBLE_EQ(status["cycle"]["law_adhesive_peak_n"].get<double>(), -1.5);
}
