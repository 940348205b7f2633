#include "core/stats.h"

#include <cmath>

#include <gtest/gtest.h>

namespace formica {
namespace {

// Tests Student-t quantiles against textbook table values (to the table's 3 decimals).
TEST(StatsTest, StudentTQuantiles) {
  EXPECT_NEAR(StudentTQuantile(0.05, 1), 12.706, 5e-4);
  EXPECT_NEAR(StudentTQuantile(0.05, 9), 2.262, 5e-4);
  EXPECT_NEAR(StudentTQuantile(0.05, 29), 2.045, 5e-4);
  EXPECT_NEAR(StudentTQuantile(0.01, 10), 3.169, 5e-4);
}

// Tests mean, sample sd and the t interval of a small known sample.
TEST(StatsTest, Summary) {
  const Summary s = Summarize({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(s.n, 8);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.sd, std::sqrt(32.0 / 7.0), 1e-12);
  EXPECT_NEAR(s.ci95, 2.365 * std::sqrt(32.0 / 7.0) / std::sqrt(8.0), 1e-3);
  EXPECT_TRUE(std::isnan(Summarize({3}).ci95));
}

// Student's sleep data (Cushny & Peebles, as in R's `sleep`): extra hours of
// sleep under two drugs for the same 10 patients.
const std::vector<double> kDrug1{0.7, -1.6, -0.2, -1.2, -0.1, 3.4, 3.7, 0.8, 0.0, 2.0};
const std::vector<double> kDrug2{1.9, 0.8, 1.1, 0.1, -0.1, 4.4, 5.5, 1.6, 4.6, 3.4};

// Tests the t-tests against the textbook values of the sleep data (R's t.test:
// Welch t = -1.8608, df = 17.776, p = 0.07939; pooled t = -1.8608, df = 18,
// p = 0.07919; paired t = -4.0621, df = 9, p = 0.002833), to their printed digits.
TEST(StatsTest, TTestsOnSleepData) {
  const TTest w = WelchTTest(kDrug1, kDrug2);
  EXPECT_NEAR(w.t, -1.8608, 5e-5);
  EXPECT_NEAR(w.dof, 17.776, 5e-4);
  EXPECT_NEAR(w.p, 0.07939, 5e-6);
  const TTest s = StudentTTest(kDrug1, kDrug2);
  EXPECT_NEAR(s.t, -1.8608, 5e-5);
  EXPECT_EQ(s.dof, 18);
  EXPECT_NEAR(s.p, 0.07919, 5e-6);
  const TTest p = PairedTTest(kDrug1, kDrug2);
  EXPECT_NEAR(p.t, -4.0621, 5e-5);
  EXPECT_EQ(p.dof, 9);
  EXPECT_NEAR(p.p, 0.002833, 5e-7);
}

// Tests the degenerate cases: identical samples give t = 0, p = 1; constant
// but different samples give an infinite t and p = 0.
TEST(StatsTest, TTestDegenerate) {
  EXPECT_EQ(WelchTTest({2, 2, 2}, {2, 2, 2}).p, 1.0);
  EXPECT_EQ(StudentTTest({2, 2, 2}, {3, 3, 3}).p, 0.0);
  EXPECT_TRUE(std::isinf(PairedTTest({2, 2, 2}, {3, 3, 3}).t));
}

}  // namespace
}  // namespace formica
