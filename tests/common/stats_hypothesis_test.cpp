// Paired t-test against R's classic example and a closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "rig/common/hypothesis.hpp"

using rig::common::paired_t_test;

TEST(PairedTTest, StudentSleepDataMatchesR) {
  // Cushny & Peebles (1905) as used by "Student" (1908); R's `sleep` data set.
  // R: t.test(extra ~ group, data = sleep, paired = TRUE)
  //   t = -4.0621, df = 9, p-value = 0.002833
  //   95 percent confidence interval: -2.4598858 -0.7001142
  //   mean difference -1.58
  const std::vector<double> g1{0.7, -1.6, -0.2, -1.2, -0.1, 3.4, 3.7, 0.8, 0.0, 2.0};
  const std::vector<double> g2{1.9, 0.8, 1.1, 0.1, -0.1, 4.4, 5.5, 1.6, 4.6, 3.4};
  const auto r = paired_t_test(g1, g2);
  EXPECT_EQ(r.n, 10u);
  EXPECT_NEAR(r.mean_diff, -1.58, 1e-12);
  EXPECT_NEAR(r.t, -4.0621, 5e-5);
  EXPECT_DOUBLE_EQ(r.df, 9.0);
  EXPECT_NEAR(r.p_two_sided, 0.002833, 5e-7);
  EXPECT_NEAR(r.ci_low, -2.4598858, 1e-6);
  EXPECT_NEAR(r.ci_high, -0.7001142, 1e-6);
}

TEST(PairedTTest, TwoDegreesOfFreedomClosedForm) {
  // d = 1 2 3: mean 2, sd 1, t = 2 sqrt(3) = 3.4641016, df = 2. For nu = 2 the t CDF is
  // F(t) = 1/2 + t / (2 sqrt(t^2 + 2)), so p = 1 - t / sqrt(t^2 + 2) = 1 - sqrt(12/14).
  const std::vector<double> a{1, 2, 3}, b{0, 0, 0};
  const auto r = paired_t_test(a, b);
  EXPECT_NEAR(r.t, 2.0 * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(r.p_two_sided, 1.0 - std::sqrt(12.0 / 14.0), 1e-12);
  // 95 % CI: t_{0.975,2} = 4.302653 (= sqrt(2/(alpha(2-alpha)) - 2) with alpha = 0.05:
  // the nu = 2 quantile in closed form), half-width 4.302653 / sqrt(3).
  const double tq = std::sqrt(2.0 / (0.05 * (2.0 - 0.05)) - 2.0);
  EXPECT_NEAR(r.ci_high - r.ci_low, 2.0 * tq / std::sqrt(3.0), 1e-9);
}

TEST(PairedTTest, IdenticalSeriesGiveNoDifference) {
  const std::vector<double> a{1.5, 2.5, 3.5};
  const auto r = paired_t_test(a, a);
  EXPECT_EQ(r.t, 0.0);
  EXPECT_EQ(r.p_two_sided, 1.0);
}

TEST(PairedTTest, RejectsBadInput) {
  EXPECT_THROW(paired_t_test(std::vector<double>{1, 2}, std::vector<double>{1}), std::invalid_argument);
  EXPECT_THROW(paired_t_test(std::vector<double>{1}, std::vector<double>{1}), std::invalid_argument);
}
