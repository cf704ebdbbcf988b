// ESM303 PC-control encoders, reply parsers and the line framer (ESM303 PC-control command set).
#include <gtest/gtest.h>

#include <cmath>

#include "rig/common/units.hpp"
#include "rig/daq/errors.hpp"
#include "rig/daq/esm303_protocol.hpp"
#include "rig/daq/line_framer.hpp"

using namespace rig::daq;
using namespace rig::daq::esm303;

TEST(Esm303, SpeedEncoder) {
  EXPECT_EQ(encode_set_speed(500).value(), "e0500.0");
  EXPECT_EQ(encode_set_speed(5).value(), "e0005.0");
  EXPECT_EQ(encode_set_speed(0.5).value(), "e0000.5");
  EXPECT_EQ(encode_set_speed(1100).value(), "e1100.0");
  EXPECT_EQ(encode_set_speed(250.04).value(), "e0250.0");
  EXPECT_EQ(encode_set_speed(0.4).error().code, errc::bad_argument);
  EXPECT_FALSE(encode_set_speed(1100.5).ok());
  EXPECT_FALSE(encode_set_speed(std::nan("")).ok());
}

TEST(Esm303, LimitEncoders) {
  EXPECT_EQ(encode_lower_limit(-7.52).value(), "g-007.52");
  EXPECT_EQ(encode_upper_limit(10.7).value(), "h010.70");
  EXPECT_EQ(encode_lower_limit(-80).value(), "g-080.00");
  EXPECT_EQ(encode_upper_limit(0).value(), "h000.00");
  EXPECT_EQ(encode_upper_limit(999.99).value(), "h999.99");
  EXPECT_FALSE(encode_lower_limit(-1000).ok());
}

TEST(Esm303, SingleLetterCommands) {
  EXPECT_EQ(encode(kUp), "u");
  EXPECT_EQ(encode(kDown), "d");
  EXPECT_EQ(encode(kStop), "s");
  EXPECT_EQ(encode(kRequestTravel), "x");
  EXPECT_EQ(encode(kZeroTravel), "z");
  EXPECT_EQ(encode(kRequestStatus), "p");
  EXPECT_EQ(encode(kUseProgrammedSpeed), "o");
  EXPECT_EQ(encode(kReadLowerLimit), "v");
  EXPECT_EQ(encode(kReadUpperLimit), "w");
  EXPECT_EQ(encode(kRequestSpeed), "a");
  EXPECT_EQ(encode(kMillimetres), "i");
  EXPECT_EQ(encode(kRequestTravelForce), "n");
}

TEST(Esm303, TravelReplies) {
  EXPECT_DOUBLE_EQ(*parse_travel("12.34 mm"), 12.34);
  EXPECT_DOUBLE_EQ(*parse_travel("-7.52 mm"), -7.52);
  EXPECT_DOUBLE_EQ(*parse_travel("  0.00mm "), 0.0);
  EXPECT_DOUBLE_EQ(*parse_travel("+3 mm"), 3.0);
  EXPECT_DOUBLE_EQ(*parse_travel("1.00 in"), 25.4);
  EXPECT_FALSE(parse_travel("12.34"));
  EXPECT_FALSE(parse_travel("mm"));
  EXPECT_FALSE(parse_travel("12.34 mmm"));
  EXPECT_FALSE(parse_travel("1.2.3 mm"));
  EXPECT_FALSE(parse_travel("UC"));
}

TEST(Esm303, StatusSpeedAndTravelForce) {
  auto s = parse_status("DC");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->direction, Direction::down);
  EXPECT_EQ(s->mode, StandMode::c);
  EXPECT_EQ(parse_status("UL")->direction, Direction::up);
  EXPECT_EQ(parse_status("SM")->mode, StandMode::m);
  EXPECT_FALSE(parse_status("XC"));
  EXPECT_FALSE(parse_status("UCx"));
  EXPECT_DOUBLE_EQ(*parse_speed("0500.0"), 500.0);
  EXPECT_DOUBLE_EQ(*parse_speed("0005.0 mm/min"), 5.0);
  EXPECT_FALSE(parse_speed("fast"));
  auto tf = parse_travel_force("-7.52 mm,12.5 N");
  ASSERT_TRUE(tf);
  EXPECT_DOUBLE_EQ(tf->travel_mm, -7.52);
  EXPECT_DOUBLE_EQ(tf->force_n, 12.5);
  EXPECT_DOUBLE_EQ(parse_travel_force("1.00 mm, 2.00 kgF")->force_n, 2.0 * rig::common::kNewtonPerKgf);
  EXPECT_DOUBLE_EQ(parse_travel_force("1.00 mm,1 lbF")->force_n, rig::common::kNewtonPerLbf);
  EXPECT_FALSE(parse_travel_force("1.00 mm 12.5 N"));
  EXPECT_FALSE(parse_travel_force("1.00 mm,12.5 furlongs"));
}

TEST(Esm303, ReplyFormattersRoundTrip) {
  EXPECT_EQ(format_travel_reply(-7.52), "-7.52 mm\r\n");
  EXPECT_EQ(format_travel_reply(-0.001), "0.00 mm\r\n");
  EXPECT_EQ(format_status_reply({Direction::up, StandMode::l}), "UL\r\n");
  EXPECT_EQ(format_speed_reply(500), "0500.0\r\n");
  LineFramer lf;
  auto lines = lf.push(as_bytes(format_travel_reply(12.34) + format_status_reply({}) + format_speed_reply(5)));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_DOUBLE_EQ(*parse_travel(lines[0]), 12.34);
  EXPECT_EQ(parse_status(lines[1])->direction, Direction::stopped);
  EXPECT_DOUBLE_EQ(*parse_speed(lines[2]), 5.0);
}

TEST(LineFramer, SplitsAcrossReadsAndDropsOverlongLines) {
  LineFramer lf(16);
  const std::string s = "12.34 mm\r\n-7.52 mm\r\n";
  for (std::size_t cut = 0; cut <= s.size(); ++cut) {
    LineFramer f;
    auto a = f.push(as_bytes(s.substr(0, cut)));
    auto b = f.push(as_bytes(s.substr(cut)));
    a.insert(a.end(), b.begin(), b.end());
    ASSERT_EQ(a.size(), 2u) << cut;
    EXPECT_EQ(a[0], "12.34 mm");
    EXPECT_EQ(a[1], "-7.52 mm");
  }
  auto lines = lf.push(as_bytes(std::string(40, 'x') + "\r\n1.00 mm\r\n"));
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "1.00 mm");
  EXPECT_EQ(lf.discarded_bytes(), 41u);  // 40 bytes + the LF that ended the garbage line
}
