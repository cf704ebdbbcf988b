#include <gtest/gtest.h>

#include "rig/control/control_protocol.hpp"

using namespace rig::control;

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

TEST(ControlProtocol, ParsesStandActions) {
  auto parse = [](std::string_view l) { return std::get<StandRequest>(*parse_request(l)); };
  EXPECT_EQ(parse(R"({"cmd":"stand","action":"up"})").action, StandRequest::Action::up);
  EXPECT_EQ(parse(R"({"cmd":"stand","action":"down"})").action, StandRequest::Action::down);
  EXPECT_EQ(parse(R"({"cmd":"stand","action":"stop"})").action, StandRequest::Action::stop);
  EXPECT_EQ(parse(R"({"cmd":"stand","action":"return"})").action, StandRequest::Action::go_return);
  const auto j = parse(R"({"cmd":"stand","action":"jog","mm":-2,"speed_mm_min":50})");
  EXPECT_EQ(j.action, StandRequest::Action::jog);
  EXPECT_DOUBLE_EQ(j.jog_mm, -2.0);
  ASSERT_TRUE(j.speed_mm_min);
  EXPECT_DOUBLE_EQ(*j.speed_mm_min, 50.0);
  EXPECT_FALSE(parse(R"({"cmd":"stand","action":"up"})").speed_mm_min);

  auto msg = [](std::string_view l) {
    auto r = parse_request(l);
    return r ? std::string() : r.error().message;
  };
  EXPECT_NE(msg(R"({"cmd":"stand"})").find("action"), std::string::npos);
  EXPECT_NE(msg(R"({"cmd":"stand","action":"sideways"})").find("up, down, stop, jog or return"), std::string::npos);
  EXPECT_NE(msg(R"({"cmd":"stand","action":"jog"})").find("'mm'"), std::string::npos);
  EXPECT_NE(msg(R"({"cmd":"stand","action":"jog","mm":0})").find("'mm'"), std::string::npos);
  EXPECT_NE(msg(R"({"cmd":"stand","action":"jog","mm":"2"})").find("'mm'"), std::string::npos);
  EXPECT_NE(msg(R"({"cmd":"stand","action":"up","speed_mm_min":"fast"})").find("speed_mm_min"), std::string::npos);
}

// The operator is stored with the trial and printed by `rig show`: ESC, CR and LF in it
// forged a line and cleared the screen. A start is refused with the reason; an abort never
// is (a stop must get through), its reason is kept with the control characters escaped.
TEST(ControlProtocol, StartRefusesControlCharactersAndOverlongOperatorAndMethod) {
  auto msg = [](const std::string& l) {
    auto r = parse_request(l);
    return r ? std::string() : r.error().message;
  };
  const std::string start = R"({"cmd":"start","specimen_id":3,"method":"paper-500","operator":)";
  EXPECT_EQ(msg(start + R"("kim\u001b[2J\r\ntrial 9: completed"})"),
            "key 'operator': contains the control character ESC (0x1b) at character 4: one line of printable text only");
  EXPECT_NE(msg(start + R"("kim\rx"})").find("CR (0x0d)"), std::string::npos);
  EXPECT_NE(msg(start + R"("kim\nx"})").find("LF (0x0a)"), std::string::npos);
  EXPECT_NE(msg(start + R"("kim\u202e"})").find("U+202E"), std::string::npos);
  EXPECT_EQ(msg(start + "\"" + std::string(101, 'k') + "\"}"), "key 'operator': 101 characters: at most 100");
  std::string hundred;
  for (int i = 0; i < 100; ++i) hundred += "ü";  // 100 characters, 200 bytes: accepted whole
  auto ok = parse_request(start + "\"" + hundred + "\"}");
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(std::get<StartRequest>(*ok).operator_name, hundred);
  EXPECT_NE(msg(R"({"cmd":"start","specimen_id":3,"method":"paper\u001b500"})").find("key 'method': contains"),
            std::string::npos);

  auto a = parse_request(R"({"cmd":"abort","reason":"cable\u001b[2J\r\nforged"})");
  ASSERT_TRUE(a);
  EXPECT_EQ(std::get<AbortRequest>(*a).reason, "cable\\e[2J\\r\\nforged");
}
