// The CI-600A's measuring chain: division, noise, stability, zero/tare, overload.
#include <gtest/gtest.h>

#include <cmath>

#include "rig/emulate/indicator_command.hpp"
#include "rig/emulate/indicator_model.hpp"

namespace re = rig::emulate;

namespace {
re::IndicatorSettings quiet() {
  re::IndicatorSettings s;
  s.noise_steps = 0.0;
  return s;
}
}  // namespace

TEST(IndicatorModel, QuantizesToTheDivision) {
  re::IndicatorModel m(quiet(), 1);
  m.sample(0.0, 10.0);  // 10 N = 1.0197 kg -> 51 divisions of 0.02 kg
  EXPECT_EQ(m.content().counts, 51);
  EXPECT_EQ(m.frame().substr(9, 8), "    1.02");
  EXPECT_NEAR(m.settings().resolution_n(), 0.196133, 1e-6);
}

TEST(IndicatorModel, NoiseHasTheConfiguredSpread) {
  // Quantized Gaussian: var = sd^2 + step^2/12 (Sheppard), sd = 0.5 step -> 0.577 steps.
  re::IndicatorSettings s;
  s.noise_steps = 0.5;
  re::IndicatorModel m(s, 42);
  const int n = 20000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    m.sample(i * 0.01, 5.0);
    const double x = static_cast<double>(m.content().counts) - 5.0 / s.resolution_n();
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sd, std::sqrt(0.25 + 1.0 / 12.0), 0.03);
  EXPECT_NEAR(mean, 0.0, 0.4);  // 5 N is not a whole number of divisions: bias < half a step
}

TEST(IndicatorModel, StabilityOverTheLast100ms) {
  re::IndicatorModel m(quiet(), 1);
  for (int i = 0; i <= 20; ++i) m.sample(i * 0.01, 3.0);
  EXPECT_TRUE(m.stable());
  EXPECT_EQ(m.content().stability, re::Stability::stable);
  // 20 N/s (500 mm/min into the default soil): 2 N per 100 ms, ten divisions.
  for (int i = 21; i <= 40; ++i) m.sample(i * 0.01, 3.0 + 20.0 * (i - 20) * 0.01);
  EXPECT_FALSE(m.stable());
  EXPECT_EQ(m.frame().substr(0, 2), "US");
  EXPECT_FALSE(m.zero());  // "!" when unstable
  EXPECT_FALSE(m.tare());
  // 5 mm/min extraction: 0.0125 N per 100 ms, well inside one division.
  for (int i = 41; i <= 80; ++i) m.sample(i * 0.01, 7.0 + 0.125 * (i - 40) * 0.01);
  EXPECT_TRUE(m.stable());
}

TEST(IndicatorModel, ZeroAndTare) {
  re::IndicatorModel m(quiet(), 1);
  for (int i = 0; i < 20; ++i) m.sample(i * 0.01, 2.0);
  ASSERT_TRUE(m.zero());
  EXPECT_EQ(m.content().counts, 0);
  EXPECT_TRUE(m.content().at_zero);
  EXPECT_EQ(static_cast<unsigned char>(m.frame()[7]) & 0x41, 0x41);  // stable + zero lamps
  for (int i = 20; i < 40; ++i) m.sample(i * 0.01, 4.0);
  EXPECT_EQ(m.content().counts, std::lround(2.0 / m.settings().resolution_n()));
  ASSERT_TRUE(m.tare());
  EXPECT_TRUE(m.net());
  EXPECT_EQ(m.frame().substr(3, 2), "NT");
  EXPECT_EQ(m.content().counts, 0);
  EXPECT_EQ(static_cast<unsigned char>(m.frame()[7]) & 0x02, 0x02);  // tare lamp
  ASSERT_TRUE(m.zero());                                              // zero cancels the tare
  EXPECT_FALSE(m.net());
}

TEST(IndicatorModel, Overload) {
  re::IndicatorModel m(quiet(), 1);
  m.sample(0.0, 151.0 * 9.80665);
  EXPECT_EQ(m.frame().substr(0, 2), "OL");
  m.sample(0.01, 0.0);
  EXPECT_EQ(m.frame().substr(0, 2), "US");  // the 100 ms window still holds the overload
  m.set_forced_overload(true);
  EXPECT_EQ(m.frame().substr(0, 2), "OL");
  EXPECT_FALSE(m.zero());
}

TEST(IndicatorCommand, Type1) {
  using K = re::IndicatorCommandKind;
  EXPECT_EQ(re::parse_indicator_command("07RW", 7).kind, K::read_weight);
  EXPECT_EQ(re::parse_indicator_command("07MZ\r", 7).kind, K::zero);
  EXPECT_EQ(re::parse_indicator_command("07MT", 7).kind, K::tare);
  EXPECT_EQ(re::parse_indicator_command("07XX", 7).kind, K::unknown);
  EXPECT_EQ(re::parse_indicator_command("hello", 7).kind, K::unknown);
  EXPECT_EQ(re::parse_indicator_command("08RW", 7).kind, K::other_device);
  EXPECT_EQ(re::parse_indicator_command("07MZ", 7).text, "07MZ");
  std::vector<std::string> lines;
  re::LineSplitter sp;
  sp.feed("00R", [&](std::string_view l) { lines.emplace_back(l); });
  sp.feed("W\r\n00MZ\r\n", [&](std::string_view l) { lines.emplace_back(l); });
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "00RW");
  EXPECT_EQ(lines[1], "00MZ");
}
