// CI-600A frame grammars (CI-605 manual, RS-232 chapter, menu 2206).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "rig/common/units.hpp"
#include "rig/daq/ci600_frame.hpp"
#include "rig/daq/weight.hpp"

using namespace rig::daq;
using rig::common::kNewtonPerKgf;

namespace {
std::string bytes(std::initializer_list<int> v) {
  std::string s;
  for (int b : v) s.push_back(static_cast<char>(b));
  return s;
}
// A real capture of a CI-600A (device 0, no load).
const std::string kCapture = bytes({0x53, 0x54, 0x2C, 0x47, 0x53, 0x2C, 0x00, 0xC5, 0x2C, 0x20, 0x20,
                                    0x20, 0x20, 0x20, 0x30, 0x2E, 0x30, 0x20, 0x6B, 0x67, 0x0D, 0x0A});
}  // namespace

TEST(WeightField, BothPaddingsSignsAndPoints) {
  EXPECT_DOUBLE_EQ(*parse_weight_field("   -0.52"), -0.52);
  EXPECT_DOUBLE_EQ(*parse_weight_field("-0000.52"), -0.52);
  EXPECT_DOUBLE_EQ(*parse_weight_field("    12.3"), 12.3);
  EXPECT_DOUBLE_EQ(*parse_weight_field("000013.5"), 13.5);
  EXPECT_DOUBLE_EQ(*parse_weight_field("+00013.5"), 13.5);
  EXPECT_DOUBLE_EQ(*parse_weight_field("     0.0"), 0.0);
  EXPECT_DOUBLE_EQ(*parse_weight_field("     100"), 100.0);
  EXPECT_DOUBLE_EQ(*parse_weight_field("-   0.52"), -0.52);  // sign in column 0, then padding
  EXPECT_DOUBLE_EQ(*parse_weight_field("99999999"), 99999999.0);
}

TEST(WeightField, RejectsImpossibleWeights) {
  EXPECT_FALSE(parse_weight_field("        "));  // no digits
  EXPECT_FALSE(parse_weight_field("       -"));
  EXPECT_FALSE(parse_weight_field("       ."));
  EXPECT_FALSE(parse_weight_field("  1.2.30"));  // two decimal points
  EXPECT_FALSE(parse_weight_field("  12-3.4"));  // sign in the middle
  EXPECT_FALSE(parse_weight_field("  12.34-"));
  EXPECT_FALSE(parse_weight_field("  --1.23"));
  EXPECT_FALSE(parse_weight_field("  12.3  "));  // trailing padding
  EXPECT_FALSE(parse_weight_field("  1 2.34"));
  EXPECT_FALSE(parse_weight_field("   12.3"));   // 7 chars
  EXPECT_FALSE(parse_weight_field("  0x12.3"));
}

TEST(Units, FieldsAndNewtons) {
  EXPECT_EQ(parse_unit_field("kg"), WeightUnit::kg);
  EXPECT_EQ(parse_unit_field(" g"), WeightUnit::g);
  EXPECT_EQ(parse_unit_field("lb"), WeightUnit::lb);
  EXPECT_EQ(parse_unit_field("t "), WeightUnit::t);
  EXPECT_FALSE(parse_unit_field("g "));
  EXPECT_FALSE(parse_unit_field("KG"));
  EXPECT_DOUBLE_EQ(to_newtons(1.0, WeightUnit::kg), 9.80665);
  EXPECT_DOUBLE_EQ(to_newtons(1000.0, WeightUnit::g), 9.80665);
  EXPECT_DOUBLE_EQ(to_newtons(1.0, WeightUnit::lb), 0.45359237 * 9.80665);
  EXPECT_DOUBLE_EQ(to_newtons(1.0, WeightUnit::t), 9806.65);
}

TEST(Cas22, RealCapture) {
  ASSERT_TRUE(cas22_valid(as_bytes(kCapture)));
  auto f = cas22_parse(as_bytes(kCapture));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->format, FrameFormat::cas22);
  EXPECT_EQ(f->stability, Stability::stable);
  EXPECT_FALSE(f->net);
  EXPECT_EQ(f->device_id, 0);
  EXPECT_EQ(f->lamp, 0xC5);
  // 0xC5 = 1100 0101: bit7, bit6 stable, (bit2 ignored), bit0 zero.
  EXPECT_TRUE(f->lamp_bits.stable);
  EXPECT_FALSE(f->lamp_bits.hold);
  EXPECT_FALSE(f->lamp_bits.print);
  EXPECT_FALSE(f->lamp_bits.tare);
  EXPECT_TRUE(f->lamp_bits.zero);
  EXPECT_EQ(f->weight_text, "     0.0");
  EXPECT_DOUBLE_EQ(*f->weight, 0.0);
  EXPECT_EQ(f->unit, WeightUnit::kg);
  EXPECT_DOUBLE_EQ(f->force_n, 0.0);
}

TEST(Cas22, DeviceIdCommaIsLegal) {
  auto s = encode_cas22(Stability::stable, false, 0x2C, 0xC0, "   -0.52", WeightUnit::kg);
  ASSERT_EQ(s.size(), 22u);
  EXPECT_EQ(s[6], ',');
  auto f = cas22_parse(as_bytes(s));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->device_id, 0x2C);
  EXPECT_DOUBLE_EQ(f->force_n, -0.52 * kNewtonPerKgf);
}

TEST(Cas22, HeadersAndGrossNet) {
  auto us = cas22_parse(as_bytes(encode_cas22(Stability::unstable, true, 1, 0x82, "-0000.52", WeightUnit::kg)));
  ASSERT_TRUE(us);
  EXPECT_EQ(us->stability, Stability::unstable);
  EXPECT_TRUE(us->net);
  EXPECT_TRUE(us->lamp_bits.tare);
  EXPECT_FALSE(us->lamp_bits.stable);
  auto ol = cas22_parse(as_bytes(encode_cas22(Stability::overload, false, 1, 0x80, "  150.02", WeightUnit::kg)));
  ASSERT_TRUE(ol);
  EXPECT_TRUE(ol->overload());
  EXPECT_DOUBLE_EQ(ol->force_n, 150.02 * kNewtonPerKgf);
  // OL with a non-numeric weight field is still a frame (it must reach the safety check).
  auto ol2 = cas22_parse(as_bytes(encode_cas22(Stability::overload, false, 1, 0x80, "   OL   ", WeightUnit::kg)));
  ASSERT_TRUE(ol2);
  EXPECT_FALSE(ol2->weight);
  EXPECT_DOUBLE_EQ(ol2->force_n, rig::common::kIndicatorOverload_n);
  // ...but ST/US need a number.
  EXPECT_FALSE(cas22_valid(as_bytes(encode_cas22(Stability::stable, false, 1, 0x80, "   OL   ", WeightUnit::kg))));
}

TEST(Cas22, EachUnit) {
  struct Case { WeightUnit u; double n; };
  for (auto c : {Case{WeightUnit::kg, 12.3 * 9.80665}, Case{WeightUnit::g, 12.3 * 9.80665e-3},
                 Case{WeightUnit::lb, 12.3 * 0.45359237 * 9.80665}, Case{WeightUnit::t, 12.3 * 9806.65}}) {
    auto f = cas22_parse(as_bytes(encode_cas22(Stability::stable, false, 0, 0xC0, "    12.3", c.u)));
    ASSERT_TRUE(f);
    EXPECT_EQ(f->unit, c.u);
    EXPECT_NEAR(f->force_n, c.n, 1e-9 * std::fabs(c.n));
  }
}

TEST(Cas22, EveryFixedByteIsChecked) {
  // Corrupting any byte except the device ID (6) and the lamp's low bits must invalidate it.
  for (std::size_t i = 0; i < kCapture.size(); ++i) {
    if (i == 6) continue;
    std::string bad = kCapture;
    bad[i] = 'X';
    if (i >= 9 && i <= 16) bad[i] = 'X';
    EXPECT_FALSE(cas22_valid(as_bytes(bad))) << "byte " << i;
  }
  std::string any_id = kCapture;
  for (int id = 0; id < 256; ++id) {
    any_id[6] = static_cast<char>(id);
    EXPECT_TRUE(cas22_valid(as_bytes(any_id))) << id;
  }
  std::string lamp = kCapture;
  lamp[7] = 0x45;  // bit7 clear
  EXPECT_FALSE(cas22_valid(as_bytes(lamp)));
  EXPECT_FALSE(cas22_valid(as_bytes(kCapture.substr(0, 21))));
  EXPECT_FALSE(cas22_valid(as_bytes(kCapture + "x")));
  // Weight grammar inside a frame.
  EXPECT_FALSE(cas22_valid(as_bytes(encode_cas22(Stability::stable, false, 0, 0xC0, "  1.2.30", WeightUnit::kg))));
  EXPECT_FALSE(cas22_valid(as_bytes(encode_cas22(Stability::stable, false, 0, 0xC0, "        ", WeightUnit::kg))));
  EXPECT_FALSE(cas22_valid(as_bytes(encode_cas22(Stability::stable, false, 0, 0xC0, "  12-3.4", WeightUnit::kg))));
}

TEST(Cas22, PrefixCheck) {
  for (std::size_t n = 0; n <= kCapture.size(); ++n)
    EXPECT_TRUE(cas22_prefix_ok(as_bytes(kCapture.substr(0, n)))) << n;
  EXPECT_FALSE(cas22_prefix_ok(as_bytes("SX")));
  EXPECT_FALSE(cas22_prefix_ok(as_bytes("ST;")));
  EXPECT_FALSE(cas22_prefix_ok(as_bytes("X")));
}

TEST(Cas10, NoStatusTreatedAsStableGross) {
  auto f = cas10_parse(as_bytes("   -0.52\r\n"));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->format, FrameFormat::cas10);
  EXPECT_TRUE(f->stable());
  EXPECT_FALSE(f->net);
  EXPECT_FALSE(f->device_id);
  EXPECT_DOUBLE_EQ(f->force_n, -0.52 * kNewtonPerKgf);
  auto g = cas10_parse(as_bytes("-0000.52\r\n"), WeightUnit::lb);
  ASSERT_TRUE(g);
  EXPECT_DOUBLE_EQ(g->force_n, -0.52 * 0.45359237 * 9.80665);
  EXPECT_FALSE(cas10_valid(as_bytes("   -0.52\n\r")));
  EXPECT_FALSE(cas10_valid(as_bytes("        \r\n")));
  EXPECT_FALSE(cas10_valid(as_bytes("  1.2.30\r\n")));
  EXPECT_FALSE(cas10_valid(as_bytes("   -0.52\r")));
}

TEST(And18, DesignExample) {
  auto f = and18_parse(as_bytes("ST,GS,000013.5kg\r\n"));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->format, FrameFormat::and18);
  EXPECT_TRUE(f->stable());
  EXPECT_FALSE(f->net);
  EXPECT_DOUBLE_EQ(*f->weight, 13.5);
  EXPECT_DOUBLE_EQ(f->force_n, 13.5 * kNewtonPerKgf);
  auto n = and18_parse(as_bytes("US,NT,-0000.52 g\r\n"));
  ASSERT_TRUE(n);
  EXPECT_EQ(n->stability, Stability::unstable);
  EXPECT_TRUE(n->net);
  EXPECT_EQ(n->unit, WeightUnit::g);
  auto ol = and18_parse(as_bytes("OL,GS,  +OL   lb\r\n"));
  ASSERT_TRUE(ol);
  EXPECT_TRUE(ol->overload());
  EXPECT_FALSE(and18_valid(as_bytes("ST,GS,000013.5kg\r")));
  EXPECT_FALSE(and18_valid(as_bytes("ST,GX,000013.5kg\r\n")));
  EXPECT_FALSE(and18_valid(as_bytes("ST,GS,000013.5KG\r\n")));
  EXPECT_FALSE(and18_valid(as_bytes("ST.GS,000013.5kg\r\n")));
  EXPECT_FALSE(and18_valid(as_bytes("ST,GS,0000+13.5kg\r\n")));
  EXPECT_EQ(encode_and18(Stability::stable, false, "000013.5", WeightUnit::kg), "ST,GS,000013.5kg\r\n");
}

TEST(FrameFormat, Names) {
  for (auto f : {FrameFormat::cas22, FrameFormat::cas10, FrameFormat::and18})
    EXPECT_EQ(frame_format_from_string(to_string(f)), f);
  EXPECT_FALSE(frame_format_from_string("cas99"));
}
