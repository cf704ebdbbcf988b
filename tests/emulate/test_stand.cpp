// ESM303 command parsing, replies and crosshead kinematics (ESM303 PC-control command set).
#include <gtest/gtest.h>

#include "rig/emulate/crosshead.hpp"
#include "rig/emulate/line_timing.hpp"
#include "rig/emulate/stand_protocol.hpp"

namespace re = rig::emulate;
using K = re::StandCommandKind;

TEST(StandParser, LettersAndNumbers) {
  re::StandParser p;
  auto c = p.feed("udsoxzpvwain");
  ASSERT_EQ(c.size(), 12u);
  EXPECT_EQ(c[0].kind, K::up);
  EXPECT_EQ(c[1].kind, K::down);
  EXPECT_EQ(c[11].kind, K::travel_and_force);
  c = p.feed("e0500.0g-007.52h010.70");
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].kind, K::set_speed);
  EXPECT_DOUBLE_EQ(c[0].value, 500.0);
  EXPECT_EQ(c[1].kind, K::set_lower_limit);
  EXPECT_DOUBLE_EQ(c[1].value, -7.52);
  EXPECT_EQ(c[2].kind, K::set_upper_limit);
  EXPECT_DOUBLE_EQ(c[2].value, 10.70);
}

TEST(StandParser, SplitBytesTerminatorsAndJunk) {
  re::StandParser p;
  EXPECT_TRUE(p.feed("e05").empty());
  auto c = p.feed("00.");
  EXPECT_TRUE(c.empty());
  c = p.feed("0d");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_DOUBLE_EQ(c[0].value, 500.0);
  EXPECT_EQ(c[1].kind, K::down);
  c = p.feed("e50\r\nx");  // a short number ends at the terminator
  ASSERT_EQ(c.size(), 2u);
  EXPECT_DOUBLE_EQ(c[0].value, 50.0);
  EXPECT_EQ(c[1].kind, K::travel);
  c = p.feed("Q#e-5s");  // unknown bytes and a signed speed are ignored
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].kind, K::stop);
  EXPECT_GE(p.ignored_bytes(), 3u);
}

TEST(StandReplies, Formats) {
  EXPECT_EQ(re::format_travel_reply(-12.344), "-12.34 mm\r\n");
  EXPECT_EQ(re::format_travel_reply(-0.001), "0.00 mm\r\n");  // no "-0.00"
  EXPECT_EQ(re::format_status_reply('D', 'C'), "DC\r\n");
  EXPECT_EQ(re::format_limit_reply(-7.52), "-007.52\r\n");
  EXPECT_EQ(re::format_limit_reply(10.7), "010.70\r\n");
  EXPECT_EQ(re::format_speed_reply(500.0), "0500.0\r\n");
  EXPECT_EQ(re::format_travel_force_reply(-12.34, 5.671), "-12.34 mm,5.67 N\r\n");
}

TEST(Crosshead, IntegratesTheSpeed) {
  re::Crosshead c(re::CrossheadSettings{});
  c.advance(10.0);
  c.set_speed_mm_min(600.0, 10.0);
  c.move(re::Direction::down, 10.0);
  EXPECT_DOUBLE_EQ(c.displayed_travel_mm(11.0), -10.0);
  c.move(re::Direction::up, 11.0);
  c.set_speed_mm_min(5.0, 11.0);
  EXPECT_NEAR(c.displayed_travel_mm(23.0), -9.0, 1e-12);
  c.zero_travel(23.0);
  EXPECT_DOUBLE_EQ(c.displayed_travel_mm(23.0), 0.0);
  EXPECT_NEAR(c.absolute_travel_mm(), -9.0, 1e-12);
  c.set_speed_mm_min(5000.0, 23.0);
  EXPECT_EQ(c.speed_mm_min(), 1100.0);  // ESM303 maximum
}

TEST(Crosshead, StopsItselfAtTheSoftLimits) {
  re::CrossheadSettings s;
  s.lower_limit_mm = -2.0;
  s.upper_limit_mm = 1.0;
  re::Crosshead c(s);
  c.advance(0.0);
  c.set_speed_mm_min(600.0, 0.0);
  c.move(re::Direction::down, 0.0);
  EXPECT_DOUBLE_EQ(c.displayed_travel_mm(1.0), -2.0);
  EXPECT_EQ(c.direction(), re::Direction::stopped);
  EXPECT_TRUE(c.stopped_at_limit());
  c.move(re::Direction::down, 1.0);  // still at the limit: stays
  EXPECT_DOUBLE_EQ(c.displayed_travel_mm(2.0), -2.0);
  c.move(re::Direction::up, 2.0);
  EXPECT_FALSE(c.stopped_at_limit());
  EXPECT_DOUBLE_EQ(c.displayed_travel_mm(3.0), 1.0);
  EXPECT_TRUE(c.stopped_at_limit());
}

TEST(LineTiming, FramePeriod) {
  const re::Framing f81 = re::parse_framing("8N1");
  EXPECT_EQ(f81.bits_per_char(), 10);
  EXPECT_EQ(re::parse_framing("7O2").bits_per_char(), 11);
  EXPECT_DOUBLE_EQ(re::frame_period_s(0, 100, 9600, f81, 22), 22.0 * 10 / 9600);  // the line limits
  EXPECT_DOUBLE_EQ(re::frame_period_s(0, 200, 115200, f81, 22), 0.005);           // the A/D limits
  EXPECT_DOUBLE_EQ(re::frame_period_s(50, 200, 115200, f81, 22), 0.5);            // factory interval
  EXPECT_THROW(re::parse_framing("9N1"), std::invalid_argument);
  EXPECT_THROW(re::validate_baud(300), std::invalid_argument);
  EXPECT_THROW(re::validate_adc_rate(50), std::invalid_argument);
}
