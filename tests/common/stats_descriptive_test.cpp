// The seed mean's precision: its relative standard error, and the sample size a target asks
// for, against hand computations; then the rule itself checked by simulation (a lognormal
// population of the twin's spread, CV 40 %: at the size asked for, the seed means' relative
// spread is at the target).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "rig/common/descriptive.hpp"

namespace rig::common {
namespace {

TEST(Precision, RelativeStandardErrorIsTheSeOverTheMean) {
  const std::vector<double> x{8, 10, 12};  // mean 10, sd 2, SE 2/√3
  const Summary s = summarize(x);
  EXPECT_NEAR(relative_standard_error(s), 2.0 / std::sqrt(3.0) / 10.0, 1e-12);
  EXPECT_EQ(relative_standard_error(summarize(std::vector<double>{5})), 0.0);      // n = 1: unknown, 0
  EXPECT_EQ(relative_standard_error(summarize(std::vector<double>{3, 3, 3})), 0.0);  // no spread
  EXPECT_TRUE(std::isinf(relative_standard_error(summarize(std::vector<double>{-1, 1}))));
}

TEST(Precision, SampleSizeIsTheSquareOfCvOverTheTarget) {
  const Summary s = summarize(std::vector<double>{8, 10, 12});  // CV 0.2
  EXPECT_EQ(sample_size_for_relative_se(s, 0.05), 16u);   // (0.2 / 0.05)² = 16 exactly
  EXPECT_EQ(sample_size_for_relative_se(s, 0.03), 45u);   // 44.4 -> 45
  EXPECT_EQ(sample_size_for_relative_se(s, 0.5), 3u);     // never below the seeds run
  EXPECT_EQ(sample_size_for_relative_se(summarize(std::vector<double>{7}), 0.03), 2u);
  EXPECT_EQ(sample_size_for_relative_se(summarize(std::vector<double>{3, 3}), 0.03), 2u);
  EXPECT_EQ(sample_size_for_relative_se(summarize(std::vector<double>{-1, 1}), 0.03),
            std::numeric_limits<std::size_t>::max());
  EXPECT_THROW(sample_size_for_relative_se(s, 0.0), std::invalid_argument);
  EXPECT_THROW(sample_size_for_relative_se(s, std::nan("")), std::invalid_argument);
}

// The rule by simulation, as rig replay and rig sim run use it (calibration/precision.hpp):
// 10 pilot seeds of a CV 40 % population, then rounds of the seeds the spread so far asks
// for at a 5 % target. Over 2000 runs the final seed mean's relative SD is 5 % within 0.45
// points. One round alone falls short (about 6 %: a pilot's CV is often low, and then the
// size is too), which is why the seeds are asked for again after each round.
TEST(Precision, TheAskedSampleSizeReachesTheTargetOverRounds) {
  std::mt19937_64 rng(11);
  const double cv = 0.4, s = std::sqrt(std::log(1 + cv * cv));
  std::lognormal_distribution<double> ln(-0.5 * s * s, s);  // mean 1
  auto rms_error = [&](int rounds) {
    double sum_sq = 0;
    const int trials = 2000;
    for (int t = 0; t < trials; ++t) {
      std::vector<double> x(10);
      for (auto& v : x) v = ln(rng);
      for (int r = 0; r < rounds; ++r) {
        const std::size_t n = sample_size_for_relative_se(summarize(x), 0.05);
        if (n <= x.size()) break;
        while (x.size() < n) x.push_back(ln(rng));
      }
      const double mean = summarize(x).mean;
      sum_sq += (mean - 1) * (mean - 1);
    }
    return std::sqrt(sum_sq / trials);
  };
  EXPECT_NEAR(rms_error(8), 0.05, 0.0045);
  EXPECT_GT(rms_error(1), 0.055);
}

}  // namespace
}  // namespace rig::common
