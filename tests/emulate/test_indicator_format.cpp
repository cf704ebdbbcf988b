// CI-600A frames byte by byte (CI-605 manual, RS-232 chapter, menu 2206).
#include <gtest/gtest.h>

#include <string>

#include "rig/emulate/indicator_format.hpp"

namespace re = rig::emulate;

TEST(IndicatorFormat, ReproducesTheRealCapture) {
  // A real capture of a CI-600A (device 0, no load):
  // 53 54 2C 47 53 2C 00 C5 2C 20 20 20 20 20 30 2E 30 20 6B 67 0D 0A
  const unsigned char capture[] = {0x53, 0x54, 0x2C, 0x47, 0x53, 0x2C, 0x00, 0xC5, 0x2C, 0x20, 0x20,
                                   0x20, 0x20, 0x20, 0x30, 0x2E, 0x30, 0x20, 0x6B, 0x67, 0x0D, 0x0A};
  re::FrameStyle style{re::FrameFormat::cas22, re::Padding::space, re::WeightUnit::kg, 0.1};
  re::FrameContent c;
  c.stability = re::Stability::stable;
  c.at_zero = true;
  c.device_id = 0;
  c.lamp_extra_bits = 0x04;
  c.counts = 0;
  EXPECT_EQ(re::encode_frame(style, c), std::string(reinterpret_cast<const char*>(capture), sizeof capture));
}

TEST(IndicatorFormat, Cas22Positions) {
  re::FrameStyle style{re::FrameFormat::cas22, re::Padding::space, re::WeightUnit::kg, 0.02};
  re::FrameContent c;
  c.stability = re::Stability::unstable;
  c.net = true;
  c.device_id = 0x2C;  // ',' is a legal id
  c.lamp_extra_bits = 0;
  c.counts = -62;
  const std::string f = re::encode_frame(style, c);
  ASSERT_EQ(f.size(), 22u);
  EXPECT_EQ(f.substr(0, 2), "US");
  EXPECT_EQ(f.substr(3, 2), "NT");
  EXPECT_EQ(f[2], ',');
  EXPECT_EQ(f[5], ',');
  EXPECT_EQ(f[8], ',');
  EXPECT_EQ(static_cast<unsigned char>(f[6]), 0x2C);
  EXPECT_EQ(static_cast<unsigned char>(f[7]), 0x80 | 0x02);  // bit7, tare; not stable, not zero
  EXPECT_EQ(f.substr(9, 8), "   -1.24");
  EXPECT_EQ(f[17], ' ');
  EXPECT_EQ(f.substr(18, 2), "kg");
  EXPECT_EQ(f.substr(20), "\r\n");
  c.stability = re::Stability::overload;
  EXPECT_EQ(re::encode_frame(style, c).substr(0, 2), "OL");
}

TEST(IndicatorFormat, WeightField) {
  EXPECT_EQ(re::format_weight(-62, 0.02, re::Padding::space), "   -1.24");
  EXPECT_EQ(re::format_weight(-62, 0.02, re::Padding::zero), "-0001.24");
  EXPECT_EQ(re::format_weight(62, 0.02, re::Padding::zero), "00001.24");
  EXPECT_EQ(re::format_weight(0, 0.02, re::Padding::space), "    0.00");
  EXPECT_EQ(re::format_weight(-1, 0.02, re::Padding::space), "   -0.02");
  EXPECT_EQ(re::format_weight(5000, 0.02, re::Padding::space), "  100.00");
  EXPECT_EQ(re::format_weight(3, 20.0, re::Padding::space), "      60");       // grams, no decimals
  EXPECT_EQ(re::format_weight(5, 0.00002, re::Padding::space), " 0.00010");   // tonnes
  EXPECT_EQ(re::format_weight(135, 0.1, re::Padding::zero), "000013.5");
  EXPECT_EQ(re::format_weight(1000000000, 0.02, re::Padding::space), "99999.99");  // clamped, still 8 chars
  EXPECT_EQ(re::format_weight(-1000000000, 0.02, re::Padding::zero), "-9999.99");
}

TEST(IndicatorFormat, OtherFormatsAndUnits) {
  re::FrameContent c;
  c.counts = 135;
  re::FrameStyle and18{re::FrameFormat::and18, re::Padding::zero, re::WeightUnit::kg, 0.1};
  EXPECT_EQ(re::encode_frame(and18, c), "ST,GS,000013.5kg\r\n");  // the manual's AND 18 example
  re::FrameStyle cas10{re::FrameFormat::cas10, re::Padding::space, re::WeightUnit::kg, 0.1};
  EXPECT_EQ(re::encode_frame(cas10, c), "    13.5\r\n");
  re::FrameStyle grams{re::FrameFormat::cas22, re::Padding::space, re::WeightUnit::g, 20.0};
  EXPECT_EQ(re::encode_frame(grams, c).substr(17, 3), "  g");
  re::FrameStyle tonnes{re::FrameFormat::cas22, re::Padding::space, re::WeightUnit::t, 0.00002};
  EXPECT_EQ(re::encode_frame(tonnes, c).substr(18, 2), "t ");
  EXPECT_EQ(re::frame_length(re::FrameFormat::cas22), 22u);
  EXPECT_EQ(re::frame_length(re::FrameFormat::cas10), 10u);
  EXPECT_EQ(re::frame_length(re::FrameFormat::and18), 18u);
  EXPECT_EQ(re::decimals_for(0.02), 2);
  EXPECT_EQ(re::decimals_for(20.0), 0);
  EXPECT_EQ(re::decimals_for(0.00002), 5);
  EXPECT_THROW(re::parse_frame_format("cas23"), std::invalid_argument);
}
