// The real rig-emulate told the specimen: the flags, their precedence, the `specimen`
// control command, and what `status` reports (specimen with both tables' values, law
// parameters, the rate term at the speed the crosshead really penetrated at).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <thread>

#include "emulator_process.hpp"
#include "rig/emulate/soil_law.hpp"

using namespace emu_test;
using nlohmann::json;

TEST(EmulatorSpecimen, FlagsSetTheLawAndExplicitForcesOverrideIt) {
  EmulatorProcess emu({"--texture", "Sandy Loam", "--water", "20", "--adhesive-n", "2.5"});
  EXPECT_NE(emu.lines[1].find("specimen=\"sandy loam\" water-pct=20 compressive-n=74.141 adhesive-n=2.500"),
            std::string::npos)
      << emu.lines[1];
  const json soil = json::parse(control_request(emu.control, "status"))["soil"];
  EXPECT_EQ(soil["specimen"]["texture"], "sandy loam");
  EXPECT_DOUBLE_EQ(soil["specimen"]["water_pct"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(soil["specimen"]["table10_adhesive_n"].get<double>(), 1.765);
  EXPECT_DOUBLE_EQ(soil["compressive-n"].get<double>(), 74.141);
  EXPECT_DOUBLE_EQ(soil["adhesive-n"].get<double>(), 2.5);  // the flag wins
  EXPECT_DOUBLE_EQ(soil["specimen"]["table11_compressive_n"].get<double>(), 45.112);
  EXPECT_DOUBLE_EQ(soil["specimen"]["table11_adhesive_n"].get<double>(), 1.785);
  // The power law through Tables 10 and 11 (74.141 N at 500, 45.112 N at 50 mm/min).
  const double b = std::log10(74.141 / 45.112);
  EXPECT_NEAR(soil["rate-exponent"].get<double>(), b, 1e-12);
  // The stand's programmed speed is 100 mm/min: (100/500)^b of the 500 mm/min value.
  EXPECT_NEAR(soil["compressive_n_at_ref_depth_and_current_speed"].get<double>(), 74.141 * std::pow(0.2, b), 1e-9);
}

TEST(EmulatorSpecimen, ControlCommandSetsTheSpecimenAndStatusReportsIt) {
  EmulatorProcess emu({"--surface-mm", "-0.5", "--noise-steps", "0"});
  json soil = json::parse(control_request(emu.control, "status"))["soil"];
  EXPECT_TRUE(soil["specimen"].is_null());
  EXPECT_DOUBLE_EQ(soil["compressive-n"].get<double>(), 60.0);
  EXPECT_EQ(soil["rate-exponent"].get<double>(), 0.0);

  EXPECT_EQ(control_request(emu.control, "specimen \"sandy clay loam\" 17.5"), "ok");
  soil = json::parse(control_request(emu.control, "status"))["soil"];
  EXPECT_EQ(soil["specimen"]["texture"], "sandy clay loam");
  EXPECT_TRUE(soil["specimen"]["interpolated"].get<bool>());
  EXPECT_NEAR(soil["compressive-n"].get<double>(), (76.691 + 65.119) / 2, 1e-9);
  EXPECT_NEAR(soil["adhesive-n"].get<double>(), (0.785 + 1.765) / 2, 1e-9);
  // Interpolated at 17.5 %: b from the interpolated peaks of both tables.
  const double b_scl = std::log10(((76.691 + 65.119) / 2) / ((42.660 + 25.890) / 2));
  EXPECT_NEAR(soil["rate-exponent"].get<double>(), b_scl, 1e-12);

  const std::string bad = control_request(emu.control, "specimen clay 15");
  EXPECT_EQ(bad.rfind("error specimen: unknown texture 'clay'", 0), 0u) << bad;
  EXPECT_NE(control_request(emu.control, "specimen loam 26").find("outside 10-25 %"), std::string::npos);

  // 0.25 mm into the soil at 50 mm/min: the cycle's law peak carries the rate term.
  Serial stand(emu.stand_link);
  stand.write("e0050.0d");
  std::this_thread::sleep_for(900ms);
  stand.write("s");
  const json st = json::parse(control_request(emu.control, "status"));
  const double zmax = st["cycle"]["max_depth_mm"].get<double>();
  ASSERT_GT(zmax, 0.0) << st.dump();
  EXPECT_DOUBLE_EQ(st["cycle"]["penetration_speed_mm_min"].get<double>(), 50.0);
  // The first penetration of seed 1 (the default): its replicate factor, 5 % SD with a specimen.
  const auto factors = rig::emulate::replicate_factors(1, 0, rig::emulate::kSpecimenReplicateSdPct);
  EXPECT_EQ(st["cycle"]["replicate"].get<int>(), 0);
  EXPECT_DOUBLE_EQ(st["cycle"]["replicate_compressive_factor"].get<double>(), factors.compressive);
  EXPECT_DOUBLE_EQ(st["soil"]["replicate-sd-pct"].get<double>(), rig::emulate::kSpecimenReplicateSdPct);
  rig::emulate::SoilLawParams law;
  law.compressive_n_at_ref = (76.691 + 65.119) / 2 * factors.compressive;
  law.rate_exponent = b_scl;
  EXPECT_NEAR(st["cycle"]["law_compressive_peak_n"].get<double>(), rig::emulate::loading_force_n(law, zmax, 50.0),
              1e-9);
  // At 50 mm/min the rate factor is Table 11 / Table 10 (interpolated).
  EXPECT_NEAR(rig::emulate::rate_factor(law, 50.0), ((42.660 + 25.890) / 2) / ((76.691 + 65.119) / 2), 1e-9);

  // `set rate-exponent` is explicit: a later specimen keeps it.
  EXPECT_EQ(control_request(emu.control, "set rate-exponent 0"), "ok");
  EXPECT_EQ(control_request(emu.control, "specimen loam 20"), "ok");
  soil = json::parse(control_request(emu.control, "status"))["soil"];
  EXPECT_EQ(soil["rate-exponent"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(soil["compressive-n"].get<double>(), 72.768);
}

TEST(EmulatorSpecimen, BadSpecimenFlagsFailAtStartupNamingTheFlag) {
  EmulatorProcess bad_texture({"--texture", "clay", "--water", "20"}, /*wait_ready=*/false);
  ASSERT_TRUE(bad_texture.wait_exit(3.0));
  EXPECT_NE(WEXITSTATUS(bad_texture.exit_status), 0);
  EXPECT_NE(bad_texture.stderr_text().find("--texture"), std::string::npos) << bad_texture.stderr_text();
  EXPECT_NE(bad_texture.stderr_text().find("sandy loam, sandy clay loam, loam"), std::string::npos)
      << bad_texture.stderr_text();

  EmulatorProcess bad_water({"--texture", "loam", "--water", "40"}, false);
  ASSERT_TRUE(bad_water.wait_exit(3.0));
  EXPECT_NE(WEXITSTATUS(bad_water.exit_status), 0);
  EXPECT_NE(bad_water.stderr_text().find("--water: water content 40 % is outside 10-25 %"), std::string::npos)
      << bad_water.stderr_text();

  EmulatorProcess no_water({"--texture", "loam"}, false);
  ASSERT_TRUE(no_water.wait_exit(3.0));
  EXPECT_NE(no_water.stderr_text().find("--texture needs a water content"), std::string::npos) << no_water.stderr_text();
}
