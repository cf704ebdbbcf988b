// CI-600A command type 1 (CI-605 manual, RS-232 chapter, menu 2207).
#include <gtest/gtest.h>

#include "rig/daq/ci600_command.hpp"
#include "rig/daq/errors.hpp"

using namespace rig::daq;

TEST(Ci600Command, Encoders) {
  EXPECT_EQ(encode_command(0, IndicatorCommand::request_weight).value(), "00RW\r\n");
  EXPECT_EQ(encode_command(7, IndicatorCommand::zero).value(), "07MZ\r\n");
  EXPECT_EQ(encode_command(44, IndicatorCommand::tare).value(), "44MT\r\n");
  auto bad = encode_command(100, IndicatorCommand::zero);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, errc::bad_argument);
  EXPECT_FALSE(encode_command(-1, IndicatorCommand::zero).ok());
}

TEST(Ci600Command, Replies) {
  auto e = reply_parse(as_bytes("07MZ\r\n"));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind, ReplyKind::echo);
  EXPECT_EQ(e->device_id, 7);
  EXPECT_EQ(e->command, "MZ");
  EXPECT_EQ(reply_parse(as_bytes("!\r\n"))->kind, ReplyKind::cannot_execute);
  EXPECT_EQ(reply_parse(as_bytes("?\r\n"))->kind, ReplyKind::unknown_command);
  EXPECT_FALSE(reply_parse(as_bytes("7MZ\r\n")));
  EXPECT_FALSE(reply_parse(as_bytes("07mz\r\n")));
  EXPECT_FALSE(reply_parse(as_bytes("07MZ\n")));
  EXPECT_FALSE(reply_parse(as_bytes("!\n")));
  EXPECT_FALSE(reply_parse(as_bytes("!!\r\n")));
  EXPECT_TRUE(reply_prefix_ok(as_bytes("0")));
  EXPECT_TRUE(reply_prefix_ok(as_bytes("07M")));
  EXPECT_FALSE(reply_prefix_ok(as_bytes("0x")));
}

TEST(Ci600Command, ErrorCategoryNamesTheFailure) {
  std::error_code ec = errc::port_vanished;
  EXPECT_STREQ(ec.category().name(), "rig.daq");
  EXPECT_EQ(ec.message(), "serial port vanished");
}
