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

}  // namespace
}  // namespace formica
