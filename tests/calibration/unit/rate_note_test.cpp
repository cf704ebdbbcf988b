// What `rig calibrate` says of the twin's rate parameters for the speeds it is given.
#include <gtest/gtest.h>

#include <string>

#include "rig/calibration/workflows.hpp"

using namespace rig::calibration;

TEST(RateNote, OneSpeedIdentifiesNoRateParameterAndKeepsTheTwins) {
  CalibrateOptions o;
  rig::sim::TwinParams p;
  const std::string s = rate_identifiability_note(o, p, {});
  EXPECT_NE(s.find("one speed"), std::string::npos) << s;
  EXPECT_NE(s.find("beta cannot be identified from it and stays 0"), std::string::npos) << s;
  EXPECT_NE(s.find("overstress_ratio 0: rate-independent, overstress_relaxation_s 1 s"), std::string::npos) << s;
  EXPECT_NE(s.find("pore.storage_modulus_pa 0: no pore field, pore.consolidation_m2_s 0.0001"), std::string::npos) << s;
}

TEST(RateNote, FurtherSpeedsFitBetaAndThePhysicalRateParametersKeepTheTwins) {
  CalibrateOptions o;
  o.other_speeds_mm_min = {50, 250};
  rig::sim::TwinParams p;
  p.particle_particle.overstress_ratio = 2;
  p.particle_particle.overstress_relaxation_s = 0.3;
  p.pore.storage_modulus_pa = 3e5;
  const std::string s = rate_identifiability_note(o, p, {12, 0});
  EXPECT_NE(s.find("beta fitted per condition from the compression at 500 mm/min (the reference) and 50 mm/min (12 "
                   "series), 250 mm/min (0 series)"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("multiplies the twin's compressive force by (v/v_ref)^beta and leaves its pull"), std::string::npos)
      << s;
  EXPECT_NE(s.find("the reference speed's measured adhesion"), std::string::npos) << s;
  o.adhesion_target = CalibrateOptions::AdhesionTarget::mean_of_speeds;
  EXPECT_NE(rate_identifiability_note(o, p, {12, 0}).find("mean of the speeds' measured adhesion"), std::string::npos);
  EXPECT_NE(s.find("overstress_ratio 2, overstress_relaxation_s 0.3 s"), std::string::npos) << s;
  EXPECT_EQ(s.find("rate-independent"), std::string::npos) << s;
  EXPECT_NE(s.find("pore.storage_modulus_pa 300000, pore.consolidation_m2_s"), std::string::npos) << s;
  EXPECT_NE(s.find("physical rate parameters are not fitted"), std::string::npos) << s;
}
