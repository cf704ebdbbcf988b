// The CI-600A framer: resynchronisation over garbage, split and truncated frames, replies.
#include <gtest/gtest.h>

#include <string>
#include <variant>

#include "rig/common/units.hpp"
#include "rig/daq/ci600_framer.hpp"

using namespace rig::daq;

namespace {
std::string cas22(const char* weight, std::uint8_t id = 0, Stability s = Stability::stable,
                  WeightUnit u = WeightUnit::kg) {
  return encode_cas22(s, false, id, 0xC0, weight, u);
}
std::vector<IndicatorFrame> frames_of(const std::vector<IndicatorFramer::Event>& ev) {
  std::vector<IndicatorFrame> f;
  for (const auto& e : ev)
    if (auto* p = std::get_if<IndicatorFrame>(&e)) f.push_back(*p);
  return f;
}
}  // namespace

TEST(IndicatorFramer, GarbageBeforeAndBetweenFrames) {
  IndicatorFramer fr(FrameFormat::cas22);
  const std::string garbage1 = "\x01\xff,ST,GS";  // even a false start of a header
  const std::string garbage2 = "noise\r\n";
  const std::string stream = garbage1 + cas22("   -0.52") + garbage2 + cas22("    12.3", 0x2C);
  auto f = frames_of(fr.push(as_bytes(stream)));
  ASSERT_EQ(f.size(), 2u);
  EXPECT_DOUBLE_EQ(*f[0].weight, -0.52);
  EXPECT_DOUBLE_EQ(*f[1].weight, 12.3);
  EXPECT_EQ(f[1].device_id, 0x2C);
  EXPECT_EQ(fr.discarded_bytes(), garbage1.size() + garbage2.size());
  EXPECT_EQ(fr.frames(), 2u);
  EXPECT_EQ(fr.buffered_bytes(), 0u);
}

TEST(IndicatorFramer, SplitAtEveryBytePosition) {
  const std::string a = cas22("   -0.52", 0x2C), b = cas22("-0000.52", 7);
  const std::string stream = "xx" + a + b;
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    IndicatorFramer fr(FrameFormat::cas22);
    auto f1 = frames_of(fr.push(as_bytes(stream.substr(0, cut))));
    auto f2 = frames_of(fr.push(as_bytes(stream.substr(cut))));
    f1.insert(f1.end(), f2.begin(), f2.end());
    ASSERT_EQ(f1.size(), 2u) << "cut at " << cut;
    EXPECT_EQ(f1[0].device_id, 0x2C);
    EXPECT_EQ(f1[1].device_id, 7);
    EXPECT_EQ(fr.discarded_bytes(), 2u);
    // The first frame is complete exactly when its last byte has been pushed.
    if (cut >= 2 + a.size()) {
      EXPECT_EQ(frames_of(IndicatorFramer(FrameFormat::cas22).push(as_bytes(stream.substr(0, cut)))).size() >= 1,
                true);
    }
  }
}

TEST(IndicatorFramer, OneByteAtATimeEmitsOnTheLastByte) {
  IndicatorFramer fr(FrameFormat::cas22);
  const std::string a = cas22("    12.3");
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto ev = fr.push(as_bytes(a.substr(i, 1)));
    EXPECT_EQ(ev.size(), i + 1 == a.size() ? 1u : 0u) << i;
  }
}

TEST(IndicatorFramer, TruncatedFrameFollowedByANewOne) {
  const std::string good = cas22("    12.3");
  for (std::size_t keep = 1; keep < good.size(); ++keep) {
    IndicatorFramer fr(FrameFormat::cas22);
    const std::string stream = good.substr(0, keep) + good + good;
    auto f = frames_of(fr.push(as_bytes(stream)));
    ASSERT_EQ(f.size(), 2u) << "truncated after " << keep << " bytes";
    EXPECT_EQ(fr.discarded_bytes(), keep);
  }
}

TEST(IndicatorFramer, Cas10AndAnd18Streams) {
  IndicatorFramer f10(FrameFormat::cas10, WeightUnit::g);
  auto e10 = frames_of(f10.push(as_bytes("zz   -0.52\r\n-0000.52\r\n\r\n    12.3\r\n")));
  ASSERT_EQ(e10.size(), 3u);
  EXPECT_DOUBLE_EQ(e10[2].force_n, 12.3 * rig::common::kNewtonPerKgf / 1000.0);
  EXPECT_EQ(f10.discarded_bytes(), 4u);

  IndicatorFramer f18(FrameFormat::and18);
  const std::string s = "ST,GS,000013.5kg\r\n";
  const std::string stream = "\x13" + s + s.substr(0, 9) + s + "OL,GS,+9999999kg\r\n";
  auto e18 = frames_of(f18.push(as_bytes(stream)));
  ASSERT_EQ(e18.size(), 3u);
  EXPECT_TRUE(e18[2].overload());
  EXPECT_EQ(f18.discarded_bytes(), 10u);
}

TEST(IndicatorFramer, CommandRepliesAmongFrames) {
  IndicatorFramer fr(FrameFormat::cas22);
  const std::string stream = "01MZ\r\n" + cas22("     0.0") + "!\r\n?\r\n" + "x01MT\r\n";
  auto ev = fr.push(as_bytes(stream));
  ASSERT_EQ(ev.size(), 5u);
  auto r0 = std::get<CommandReply>(ev[0]);
  EXPECT_EQ(r0.kind, ReplyKind::echo);
  EXPECT_EQ(r0.device_id, 1);
  EXPECT_EQ(r0.command, "MZ");
  EXPECT_TRUE(std::holds_alternative<IndicatorFrame>(ev[1]));
  EXPECT_EQ(std::get<CommandReply>(ev[2]).kind, ReplyKind::cannot_execute);
  EXPECT_EQ(std::get<CommandReply>(ev[3]).kind, ReplyKind::unknown_command);
  EXPECT_EQ(std::get<CommandReply>(ev[4]).command, "MT");
  EXPECT_EQ(fr.replies(), 4u);
  EXPECT_EQ(fr.discarded_bytes(), 1u);
}

TEST(IndicatorFramer, ShortReplyIsNotHeldBackByGarbage) {
  // A '!' after noise must come out at once, not wait for a frame's worth of bytes.
  IndicatorFramer fr(FrameFormat::cas22);
  auto ev = fr.push(as_bytes("Z!\r\n"));
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(std::get<CommandReply>(ev[0]).kind, ReplyKind::cannot_execute);
}

TEST(IndicatorFramer, BufferStaysBounded) {
  IndicatorFramer fr(FrameFormat::cas22);
  std::string junk(10000, 'S');
  fr.push(as_bytes(junk));
  EXPECT_LE(fr.buffered_bytes(), 22u);
  EXPECT_GE(fr.discarded_bytes(), 10000u - 22u);
}

TEST(IndicatorFramer, SevenBitFramingRestoresTheLampBit) {
  // 7E1: bit 7 of every byte is lost on the wire, so the lamp byte 0xC5 arrives as 0x45.
  std::string seven = cas22("    12.3", 0x2C);
  for (auto& c : seven) c = static_cast<char>(c & 0x7F);
  EXPECT_TRUE(frames_of(IndicatorFramer(FrameFormat::cas22).push(as_bytes(seven))).empty());
  IndicatorFramer fr(FrameFormat::cas22, WeightUnit::kg, true, /*seven_bit_data=*/true);
  auto f = frames_of(fr.push(as_bytes("x" + seven + seven.substr(0, 9) + seven)));
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].device_id, 0x2C);
  EXPECT_EQ(fr.discarded_bytes(), 10u);
}
