#include <gtest/gtest.h>

#include "control_protocol.hpp"

using namespace rig::rigd;

TEST(ControlProtocol, ParsesEachCommand) {
  EXPECT_TRUE(std::holds_alternative<StatusRequest>(*parse_request(R"({"cmd":"status"})")));
  EXPECT_TRUE(std::holds_alternative<SubscribeRequest>(*parse_request(R"({"cmd":"subscribe"})")));
  auto s = parse_request(R"({"cmd":"start","specimen_id":3,"method":"paper-500","operator":"kim"})");
  ASSERT_TRUE(s);
  const auto& st = std::get<StartRequest>(*s);
  EXPECT_EQ(st.specimen_id, 3);
  EXPECT_EQ(st.method, "paper-500");
  EXPECT_EQ(st.operator_name, "kim");
  auto a = parse_request(R"({"cmd":"abort","reason":"cable"})");
  ASSERT_TRUE(a);
  EXPECT_EQ(std::get<AbortRequest>(*a).reason, "cable");
}

TEST(ControlProtocol, RefusesMalformedMessagesWithAReason) {
  auto msg = [](std::string_view l) {
    auto r = parse_request(l);
    return r ? std::string() : r.error().message;
  };
  EXPECT_EQ(msg("{not json"), "not valid JSON");
  EXPECT_EQ(msg("[1,2]"), "not a JSON object");
  EXPECT_EQ(msg(R"({"command":"status"})"), "missing string key 'cmd'");
  EXPECT_NE(msg(R"({"cmd":"start","method":"paper-500"})").find("specimen_id"), std::string::npos);
  EXPECT_NE(msg(R"({"cmd":"start","specimen_id":"3","method":"paper-500"})").find("specimen_id"), std::string::npos);
  EXPECT_NE(msg(R"({"cmd":"start","specimen_id":-1,"method":"paper-500"})").find("positive"), std::string::npos);
  EXPECT_NE(msg(R"({"cmd":"start","specimen_id":1})").find("method"), std::string::npos);
  EXPECT_NE(msg(R"({"cmd":"launch"})").find("unknown command"), std::string::npos);
  std::string big = R"({"cmd":"abort","reason":")" + std::string(kMaxMessageBytes, 'x') + "\"}";
  EXPECT_NE(msg(big).find("over"), std::string::npos);
}
