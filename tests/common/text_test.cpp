// text_problem / escape_controls (rig/common/text.hpp): stored free text is one line of
// printable text, refused otherwise at input and escaped at output; shortest_number for
// messages.
#include "rig/common/text.hpp"

#include <gtest/gtest.h>

namespace rig::common {
namespace {

TEST(Text, PrintableSingleLineTextPasses) {
  EXPECT_FALSE(text_problem("", 10));
  EXPECT_FALSE(text_problem("kim", 10));
  EXPECT_FALSE(text_problem("Müller – B-7 (≈40 mm)", 30));
  // The limit counts characters, not bytes: 100 "ü" are 200 bytes.
  std::string u;
  for (int i = 0; i < 100; ++i) u += "ü";
  EXPECT_FALSE(text_problem(u, 100));
  EXPECT_EQ(*text_problem(u + "x", 100), "101 characters: at most 100");
}

TEST(Text, ControlCharactersAreRefusedWithTheirNameAndPlace) {
  // What forged a line of `rig show` and cleared the screen: ESC [2J, CR, LF.
  EXPECT_EQ(*text_problem("kim\x1b[2J", 100),
            "contains the control character ESC (0x1b) at character 4: one line of printable text only");
  EXPECT_NE(text_problem("kim\rstatus: completed", 100)->find("CR (0x0d) at character 4"), std::string::npos);
  EXPECT_NE(text_problem("a\nb", 100)->find("LF (0x0a)"), std::string::npos);
  EXPECT_NE(text_problem("a\tb", 100)->find("TAB (0x09)"), std::string::npos);
  EXPECT_NE(text_problem(std::string("a\0b", 3), 100)->find("NUL"), std::string::npos);
  EXPECT_NE(text_problem("a\x7f", 100)->find("DEL"), std::string::npos);
  EXPECT_NE(text_problem("a\xc2\x9b" "2J", 100)->find("U+009B"), std::string::npos);  // C1 CSI in UTF-8
  EXPECT_NE(text_problem("abc\xe2\x80\xae", 100)->find("U+202E"), std::string::npos);  // right-to-left override
  EXPECT_NE(text_problem("a\xe2\x80\xa8" "b", 100)->find("U+2028"), std::string::npos);  // line separator
  EXPECT_NE(text_problem("a\xff", 100)->find("not valid UTF-8"), std::string::npos);
  EXPECT_NE(text_problem("\xc0\xaf", 100)->find("not valid UTF-8"), std::string::npos);  // overlong '/'
}

TEST(Text, CheckTextNamesTheField) {
  try {
    check_text("operator", "a\x1b", 100);
    FAIL() << "not refused";
  } catch (const TextError& e) {
    EXPECT_EQ(e.field(), "operator");
    EXPECT_EQ(std::string(e.what()).rfind("operator: contains the control character ESC", 0), 0u) << e.what();
  }
  EXPECT_NO_THROW(check_text("operator", "kim", 100));
}

TEST(Text, EscapingLeavesOneVisibleLine) {
  EXPECT_EQ(escape_controls("kim\x1b[2J\r\nstatus: ok\t\x7f"), "kim\\e[2J\\r\\nstatus: ok\\t\\x7f");
  EXPECT_EQ(escape_controls("a\xc2\x9b" "b\xe2\x80\xae" "c\xff"), "a\\x9bb\\u202ec\\xff");
  EXPECT_EQ(escape_controls("Müller – B-7"), "Müller – B-7");
  EXPECT_FALSE(text_problem(escape_controls("\x1b\r\n\xc2\x9b\xe2\x80\xae\xff"), 100));
}

TEST(Text, ShortestNumberRoundTrips) {
  EXPECT_EQ(shortest_number(1e308), "1e+308");
  EXPECT_EQ(shortest_number(-1000), "-1000");
  EXPECT_EQ(shortest_number(0.2), "0.2");
  EXPECT_EQ(shortest_number(882.6), "882.6");
}

}  // namespace
}  // namespace rig::common
