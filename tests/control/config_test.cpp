#include <gtest/gtest.h>

#include "rig/control/config.hpp"

using rig::control::parse_config;

namespace {
std::string error_of(const std::string& toml) {
  try {
    parse_config(toml, "rigd.toml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, ShippedReferenceConfigParses) {
  auto c = rig::control::load_config(std::string(RIG_SOURCE_DIR) + "/systemd/rigd.toml");
  EXPECT_EQ(c.indicator.format, rig::daq::FrameFormat::cas22);
  EXPECT_EQ(c.indicator.baud, 115200);
  EXPECT_EQ(c.socket, "/run/soilrig/rigd.sock");
  EXPECT_EQ(c.socket_mode, 0660);
  EXPECT_EQ(c.stand.poll_interval_ms, 20);
}

TEST(Config, EmptyFileGivesEmbeddedDefaults) {
  auto c = parse_config("", "x.toml");
  EXPECT_EQ(c.indicator.baud, 9600);  // the CI-605 manual states no factory rate: 9600 8N1 assumed
  EXPECT_EQ(c.indicator.framing, "8N1");
  EXPECT_EQ(c.commit_interval_ms, 100);
  EXPECT_EQ(c.commit_stall_ms, 2000);  // the commit-stall abort bound (README "Where the data lives")
  EXPECT_NE(c.database.find("soilrig.db"), std::string::npos);
}

TEST(Config, ErrorsNameTheKeyAndTheLine) {
  auto e = error_of("[indicator]\nport = \"/dev/ttyUSB0\"\nbaud = 9601\n");
  EXPECT_NE(e.find("rigd.toml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("indicator.baud"), std::string::npos) << e;

  e = error_of("[stand]\nspeed = 3\n");
  EXPECT_NE(e.find("rigd.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("stand.speed"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;

  e = error_of("[indicator]\nformat = \"cas23\"\n");
  EXPECT_NE(e.find("indicator.format"), std::string::npos) << e;
  EXPECT_NE(e.find("cas22"), std::string::npos) << e;  // says what is allowed

  e = error_of("[storage]\ncommit_interval_ms = 400\n");  // at most 250 ms
  EXPECT_NE(e.find("storage.commit_interval_ms"), std::string::npos) << e;
  e = error_of("[storage]\ncommit_stall_ms = 100\n");  // at least 500 ms
  EXPECT_NE(e.find("storage.commit_stall_ms"), std::string::npos) << e;
  EXPECT_EQ(rig::control::parse_config("[storage]\ncommit_stall_ms = 1500\n", "t.toml").commit_stall_ms, 1500);

  e = error_of("[indicator]\nread_hold_ms = 80\n");  // at most 50 ms
  EXPECT_NE(e.find("indicator.read_hold_ms"), std::string::npos) << e;
  EXPECT_EQ(rig::control::parse_config("[indicator]\nread_hold_ms = 0\n", "t.toml").indicator.read_hold_ms, 0);
  EXPECT_EQ(rig::control::parse_config("", "t.toml").indicator.read_hold_ms, 20);

  e = error_of("[indicator]\nbaud = \"fast\"\n");
  EXPECT_NE(e.find("must be an integer"), std::string::npos) << e;

  e = error_of("[safety]\nsoft_lower_mm = 10.0\nsoft_upper_mm = -10.0\n");
  EXPECT_NE(e.find("safety.soft_lower_mm"), std::string::npos) << e;

  e = error_of("[control]\nsocket_mode = \"rw\"\n");
  EXPECT_NE(e.find("control.socket_mode"), std::string::npos) << e;

  e = error_of("[nonsense]\n");
  EXPECT_NE(e.find("unknown section"), std::string::npos) << e;

  e = error_of("[indicator\nport = 1\n");  // TOML syntax error: line and column
  EXPECT_NE(e.find("rigd.toml:1"), std::string::npos) << e;
}

TEST(Config, FrameFormatAndIndicatorModeBecomeEnumsOnce) {
  auto c = parse_config("[indicator]\nformat = \"and18\"\nmode = \"command\"\n", "rigd.toml");
  EXPECT_EQ(c.indicator.format, rig::daq::FrameFormat::and18);
  EXPECT_EQ(c.indicator.mode, rig::daq::IndicatorMode::command);
  c = parse_config("", "rigd.toml");
  EXPECT_EQ(c.indicator.format, rig::daq::FrameFormat::cas22);
  EXPECT_EQ(c.indicator.mode, rig::daq::IndicatorMode::stream);
}

// A wrong value is a config error with file:line:key, never a silent fallback to a default.
TEST(Config, WrongIndicatorModeOrFormatIsAnErrorWithFileLineKey) {
  auto e = error_of("[indicator]\nport = \"/dev/ttyUSB0\"\nmode = \"poll\"\n");
  EXPECT_NE(e.find("rigd.toml:3: key 'indicator.mode'"), std::string::npos) << e;
  EXPECT_NE(e.find("'poll' is not one of command, stream"), std::string::npos) << e;

  e = error_of("[indicator]\nformat = \"CAS22\"\n");  // spelling is exact: no case folding
  EXPECT_NE(e.find("rigd.toml:2: key 'indicator.format'"), std::string::npos) << e;

  e = error_of("[indicator]\nmode = 1\n");
  EXPECT_NE(e.find("indicator.mode"), std::string::npos) << e;
  EXPECT_NE(e.find("must be a string"), std::string::npos) << e;
}

TEST(Config, MissingFileIsAClearError) {
  try {
    rig::control::load_config("/nonexistent/rigd.toml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/rigd.toml"), std::string::npos);
  }
}

// TOML accepts nan and inf literals; a NaN soft limit passes every comparison and so
// disables the limit. Every float key refuses a non-finite value with file:line:key.
TEST(Config, NonFiniteNumbersAreErrorsWithFileLineKey) {
  for (const char* key : {"soft_lower_mm", "soft_upper_mm"})
    for (const char* value : {"nan", "+nan", "-nan", "inf", "+inf", "-inf"}) {
      const std::string toml = std::string("[safety]\n") + key + " = " + value + "\n";
      const auto e = error_of(toml);
      EXPECT_NE(e.find("rigd.toml:2: key 'safety." + std::string(key) + "'"), std::string::npos) << toml << e;
      EXPECT_NE(e.find("finite"), std::string::npos) << toml << e;
    }
}

// [campaign]: rig's executor defaults; rigd accepts the section and leaves unset keys unset
// (the command line's defaults apply to them).
TEST(Config, CampaignSectionGivesRigItsExecutorDefaults) {
  const auto c = parse_config(
      "[campaign]\nexecutor = \"slurm\"\ncampaign_root = \"/shared/campaigns\"\npartition = \"short\"\n"
      "account = \"soil\"\ntime_limit_min = 30\nmax_array_size = 500\nsbatch_options = [\"--qos=short\", "
      "\"--exclusive\"]\nretries = 3\nrig_binary = \"/opt/soilrig/bin/rig\"\n",
      "rigd.toml");
  EXPECT_EQ(c.campaign.executor, "slurm");
  EXPECT_EQ(c.campaign.campaign_root, "/shared/campaigns");
  EXPECT_EQ(c.campaign.partition, "short");
  EXPECT_EQ(c.campaign.account, "soil");
  EXPECT_EQ(c.campaign.time_limit_min, 30);
  EXPECT_EQ(c.campaign.max_array_size, 500);
  EXPECT_EQ(c.campaign.sbatch_options, (std::vector<std::string>{"--qos=short", "--exclusive"}));
  EXPECT_EQ(c.campaign.retries, 3);
  EXPECT_EQ(c.campaign.rig_binary, "/opt/soilrig/bin/rig");

  const auto partial = parse_config("[campaign]\npartition = \"short\"\n", "rigd.toml");
  EXPECT_EQ(partial.campaign.partition, "short");
  EXPECT_FALSE(partial.campaign.executor);
  EXPECT_FALSE(partial.campaign.retries);
  EXPECT_FALSE(partial.campaign.sbatch_options);
  EXPECT_FALSE(parse_config("", "rigd.toml").campaign.campaign_root);
}

TEST(Config, CampaignErrorsNameTheFileSectionAndKey) {
  auto e = error_of("[campaign]\nexecutor = \"pbs\"\n");
  EXPECT_NE(e.find("rigd.toml:2: key 'campaign.executor'"), std::string::npos) << e;
  EXPECT_NE(e.find("local, slurm"), std::string::npos) << e;
  e = error_of("[campaign]\nretries = -1\n");
  EXPECT_NE(e.find("rigd.toml:2: key 'campaign.retries'"), std::string::npos) << e;
  e = error_of("[campaign]\ntime_limit_min = 0\n");
  EXPECT_NE(e.find("campaign.time_limit_min"), std::string::npos) << e;
  e = error_of("[campaign]\nmax_array_size = 2.5\n");
  EXPECT_NE(e.find("campaign.max_array_size"), std::string::npos) << e;
  e = error_of("[campaign]\nsbatch_options = \"--qos=short\"\n");
  EXPECT_NE(e.find("campaign.sbatch_options"), std::string::npos) << e;
  EXPECT_NE(e.find("array of strings"), std::string::npos) << e;
  e = error_of("[campaign]\nsbatch_options = [\"qos=short\"]\n");
  EXPECT_NE(e.find("campaign.sbatch_options"), std::string::npos) << e;
  e = error_of("[campaign]\npartition = 3\n");
  EXPECT_NE(e.find("campaign.partition"), std::string::npos) << e;
  e = error_of("[campaign]\nqueue = \"short\"\n");
  EXPECT_NE(e.find("rigd.toml:2: key 'campaign.queue': unknown key"), std::string::npos) << e;
}

// Numbers in messages are the shortest that read back the same: std::to_string printed
// 1e308 as 309 digits and the range as "[-1000.000000, 1000.000000]".
TEST(Config, OutOfRangeNumbersArePrintedShortest) {
  auto e = error_of("[safety]\nsoft_lower_mm = 1e308\n");
  EXPECT_NE(e.find("rigd.toml:2: key 'safety.soft_lower_mm': 1e+308 is outside [-1000, 1000]"), std::string::npos)
      << e;
  EXPECT_LT(e.size(), 120u) << e;
  e = error_of("[safety]\nzero_preload_limit_n = 981.5\n");
  EXPECT_NE(e.find("981.5 is outside [0, 981]"), std::string::npos) << e;
  e = error_of("[safety]\nsoft_upper_mm = inf\n");
  EXPECT_NE(e.find("must be a finite number in [-1000, 1000] (not nan or inf)"), std::string::npos) << e;
}

// [safety] force_limit_n: the load cell's 90 % by default, never above its 981 N capacity
// (paper Table 2), whatever a lab writes.
TEST(Config, SafetyForceLimitDefaultsToTheLoadCellsAndStaysUnderItsCapacity) {
  EXPECT_DOUBLE_EQ(parse_config("", "x.toml").safety.force_limit_n, 882.6);
  EXPECT_DOUBLE_EQ(parse_config("[safety]\nforce_limit_n = 300.0\n", "x.toml").safety.force_limit_n, 300.0);
  const auto e = error_of("[safety]\nforce_limit_n = 1400.0\n");
  EXPECT_NE(e.find("rigd.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("safety.force_limit_n"), std::string::npos) << e;
}
