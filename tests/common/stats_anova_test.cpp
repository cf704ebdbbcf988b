// Two-way ANOVA with interaction against R's warpbreaks analysis and hand computation.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "rig/common/anova.hpp"

using rig::common::AnovaObservation;
using rig::common::two_way_anova;

namespace {

void add(std::vector<AnovaObservation>& v, const std::string& a, const std::string& b,
         std::initializer_list<double> ys) {
  for (double y : ys) v.push_back({a, b, y});
}

}  // namespace

TEST(TwoWayAnova, WarpbreaksMatchesR) {
  // Tippett (1950), R's `warpbreaks`: breaks by wool (A, B) x tension (L, M, H), 9 looms
  // per cell. R: summary(aov(breaks ~ wool * tension, data = warpbreaks))
  //               Df Sum Sq Mean Sq F value   Pr(>F)
  //   wool         1  450.7   450.7   3.765 0.058213
  //   tension      2 2034.3  1017.1   8.498 0.000693
  //   wool:tension 2 1002.8   501.4   4.189 0.021044
  //   Residuals   48 5745.1   119.7
  std::vector<AnovaObservation> d;
  add(d, "A", "L", {26, 30, 54, 25, 70, 52, 51, 26, 67});
  add(d, "A", "M", {18, 21, 29, 17, 12, 18, 35, 30, 36});
  add(d, "A", "H", {36, 21, 24, 18, 10, 43, 28, 15, 26});
  add(d, "B", "L", {27, 14, 29, 19, 29, 31, 41, 20, 44});
  add(d, "B", "M", {42, 26, 19, 16, 39, 28, 21, 39, 29});
  add(d, "B", "H", {20, 21, 24, 17, 13, 15, 15, 16, 28});
  const auto r = two_way_anova(d, "wool", "tension");
  EXPECT_TRUE(r.balanced);
  EXPECT_EQ(r.n, 54u);
  EXPECT_DOUBLE_EQ(r.a.df, 1);
  EXPECT_DOUBLE_EQ(r.b.df, 2);
  EXPECT_DOUBLE_EQ(r.interaction.df, 2);
  EXPECT_DOUBLE_EQ(r.residual.df, 48);
  EXPECT_NEAR(r.a.ss, 450.7, 0.05);
  EXPECT_NEAR(r.b.ss, 2034.3, 0.05);
  EXPECT_NEAR(r.interaction.ss, 1002.8, 0.05);
  EXPECT_NEAR(r.residual.ss, 5745.1, 0.05);
  EXPECT_NEAR(r.a.f, 3.765, 5e-4);
  EXPECT_NEAR(r.b.f, 8.498, 5e-4);
  EXPECT_NEAR(r.interaction.f, 4.189, 5e-4);
  EXPECT_NEAR(r.a.p, 0.058213, 5e-7);
  EXPECT_NEAR(r.b.p, 0.000693, 5e-7);
  EXPECT_NEAR(r.interaction.p, 0.021044, 5e-7);
  EXPECT_EQ(r.interaction.name, "wool:tension");
}

TEST(TwoWayAnova, HandComputedTwoByTwo) {
  // Cells (2 replicates): a1b1 {1,3}, a1b2 {5,7}, a2b1 {2,4}, a2b2 {10,12}.
  // Cell means 2 6 3 11, grand mean 5.5; A means 4, 7 -> SS_A = 4 (1.5² + 1.5²) = 18;
  // B means 2.5, 8.5 -> SS_B = 4 (3² + 3²) = 72; interaction residuals +-1 -> SS_AB = 8;
  // within-cell deviations +-1 -> SS_E = 8 on 4 df, MS_E = 2: F = 9, 36, 4.
  std::vector<AnovaObservation> d;
  add(d, "a1", "b1", {1, 3});
  add(d, "a1", "b2", {5, 7});
  add(d, "a2", "b1", {2, 4});
  add(d, "a2", "b2", {10, 12});
  const auto r = two_way_anova(d);
  EXPECT_NEAR(r.a.ss, 18, 1e-9);
  EXPECT_NEAR(r.b.ss, 72, 1e-9);
  EXPECT_NEAR(r.interaction.ss, 8, 1e-9);
  EXPECT_NEAR(r.residual.ss, 8, 1e-9);
  EXPECT_NEAR(r.ss_total, 106, 1e-9);
  EXPECT_NEAR(r.a.f, 9, 1e-9);
  EXPECT_NEAR(r.b.f, 36, 1e-9);
  EXPECT_NEAR(r.interaction.f, 4, 1e-9);
}

TEST(TwoWayAnova, UnbalancedResidualIsWithinCellSumOfSquares) {
  // For any design with every cell filled, the full model fits the cell means, so the
  // residual SS is the within-cell SS: here (1-2)² + (3-2)² + (5-6)² + (7-6)² +
  // (2-4)² + (4-4)² + (6-4)² + 0 (a single value) = 12, on 7 - 4 = 3 df.
  std::vector<AnovaObservation> d;
  add(d, "a1", "b1", {1, 3});
  add(d, "a1", "b2", {5, 7});
  add(d, "a2", "b1", {2, 4, 6});
  add(d, "a2", "b2", {10});
  const auto r = two_way_anova(d);
  EXPECT_FALSE(r.balanced);
  EXPECT_NEAR(r.residual.ss, 12, 1e-9);
  EXPECT_DOUBLE_EQ(r.residual.df, 4);
  EXPECT_GT(r.b.p, 0.0);
  EXPECT_LT(r.b.p, 1.0);
}

TEST(TwoWayAnova, RejectsEmptyCellAndNoReplicates) {
  std::vector<AnovaObservation> d;
  add(d, "a1", "b1", {1, 3});
  add(d, "a1", "b2", {5, 7});
  add(d, "a2", "b1", {2, 4});
  EXPECT_THROW(two_way_anova(d), std::invalid_argument);
  std::vector<AnovaObservation> e;
  add(e, "a1", "b1", {1});
  add(e, "a1", "b2", {5});
  add(e, "a2", "b1", {2});
  add(e, "a2", "b2", {4});
  EXPECT_THROW(two_way_anova(e), std::invalid_argument);
}
