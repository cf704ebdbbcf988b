// The emulated soil's replicate scatter (soil_replicate.hpp): deterministic per seed and
// penetration, the documented SD, nothing at SD 0.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rig/common/descriptive.hpp"
#include "rig/emulate/soil_replicate.hpp"

namespace re = rig::emulate;

TEST(SoilReplicate, SameSeedSameSeriesOtherSeedOtherSeries) {
  for (std::uint64_t k = 0; k < 20; ++k) {
    const auto a = re::replicate_factors(3, k, 5.0), b = re::replicate_factors(3, k, 5.0);
    EXPECT_EQ(a.compressive, b.compressive);
    EXPECT_EQ(a.adhesive, b.adhesive);
    EXPECT_NE(a.compressive, re::replicate_factors(4, k, 5.0).compressive);
    EXPECT_NE(a.compressive, re::replicate_factors(3, k + 1, 5.0).compressive);
  }
  const auto none = re::replicate_factors(3, 0, 0.0);
  EXPECT_EQ(none.compressive, 1.0);
  EXPECT_EQ(none.adhesive, 1.0);
}

TEST(SoilReplicate, FactorsHaveMeanOneAndTheGivenSdAndAreIndependent) {
  // 4000 penetrations: the SE of the mean is 0.05 / sqrt(4000) = 0.0008, of the SD about
  // 0.05 / sqrt(8000) = 0.00056; tolerances are 4 SE.
  std::vector<double> c, a;
  double cross = 0;
  for (std::uint64_t k = 0; k < 4000; ++k) {
    const auto f = re::replicate_factors(11, k, 5.0);
    c.push_back(f.compressive);
    a.push_back(f.adhesive);
    cross += (f.compressive - 1.0) * (f.adhesive - 1.0);
    EXPECT_GE(f.compressive, 1.0 - 3 * 0.05);  // clipped at 3 SD
    EXPECT_LE(f.adhesive, 1.0 + 3 * 0.05);
  }
  const auto sc = rig::common::summarize(c), sa = rig::common::summarize(a);
  EXPECT_NEAR(sc.mean, 1.0, 0.0032);
  EXPECT_NEAR(sa.mean, 1.0, 0.0032);
  EXPECT_NEAR(sc.sd, 0.05, 0.0023);
  EXPECT_NEAR(sa.sd, 0.05, 0.0023);
  EXPECT_NEAR(cross / 4000 / (0.05 * 0.05), 0.0, 0.07);  // correlation: 4 / sqrt(4000) = 0.063
}
