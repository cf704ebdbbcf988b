// rig probe --write's text edit (tools/rig/probe_config_text.cpp): only the probed keys'
// lines of the two sections change; comments, other keys and sections stay.
#include <gtest/gtest.h>

#include "probe_config_text.hpp"

using rig::cli::splice_section;
using rig::cli::TomlKeys;

TEST(ProbeConfigText, ReplacesKeysKeepsCommentsAndOtherKeys) {
  const std::string text =
      "# top comment\n"
      "[storage]\n"
      "database = \"x.db\"  # kept\n"
      "\n"
      "[indicator]   # CAS CI-600A\n"
      "# a comment line in the section\n"
      "port = \"/dev/ttyUSB0\"   # a \"#\" in the comment\n"
      "read_hold_ms = 20\n"
      "\n"
      "[stand]\n"
      "port = \"a#b\" # after a string with a hash\n";
  const TomlKeys keys{{"port", "\"/dev/pts/3\""}, {"baud", "19200"}};
  const std::string out = splice_section(text, "indicator", keys);
  EXPECT_EQ(out,
            "# top comment\n"
            "[storage]\n"
            "database = \"x.db\"  # kept\n"
            "\n"
            "[indicator]   # CAS CI-600A\n"
            "# a comment line in the section\n"
            "port = \"/dev/pts/3\"     # a \"#\" in the comment\n"
            "read_hold_ms = 20\n"
            "baud = 19200\n"
            "\n"
            "[stand]\n"
            "port = \"a#b\" # after a string with a hash\n");
  const std::string stand = splice_section(text, "stand", {{"port", "\"/dev/pts/4\""}});
  EXPECT_EQ(stand.substr(stand.find("[stand]")),
            "[stand]\nport = \"/dev/pts/4\" # after a string with a hash\n");
}

TEST(ProbeConfigText, AppendsAMissingSection) {
  EXPECT_EQ(splice_section("[storage]\ndatabase = \"x\"\n", "stand", {{"baud", "9600"}}),
            "[storage]\ndatabase = \"x\"\n\n[stand]\nbaud = 9600\n");
  EXPECT_EQ(splice_section("", "stand", {{"baud", "9600"}}), "[stand]\nbaud = 9600\n");
}

TEST(ProbeConfigText, TomlStringEscapes) {
  EXPECT_EQ(rig::cli::toml_string("a\"b\\c\n"), "\"a\\\"b\\\\c\\u000a\"");
}
