#include "core/random.h"

#include <cmath>
#include <stdexcept>
#include <set>
#include <vector>

#include <gtest/gtest.h>

namespace formica {
namespace {

// Tests that a stream is a pure function of its seed.
TEST(RandomTest, SameSeedSameStream) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = a.Next();
    EXPECT_EQ(x, b.Next());
    differs = differs || x != c.Next();
  }
  EXPECT_TRUE(differs);
}

// Tests that the first draws of a fixed seed never change (a changed generator
// or distribution would silently change every published result).
TEST(RandomTest, GoldenDraws) {
  // Next, Uniform and UniformInt against the published SplitMix64 (Vigna's splitmix64.c,
  // seeded with its own first output for 2013), computed apart from this code; the
  // normal (the ziggurat on the third word) pinned from this build.
  Rng r(2013);
  EXPECT_EQ(r.Next(), 13543446167380850286ull);
  EXPECT_EQ(r.Uniform(), 0.7958337667587071);
  EXPECT_EQ(r.Normal(), -0.81940037591078418);
  EXPECT_EQ(r.UniformInt(90), 65u);
}

// Tests that a saved state restores the stream where it was: after 1,000 draws of seed
// 2013 the next word is the reference's 1,001st, in a fresh generator too; a state
// with another generator's tag is refused.
TEST(RandomTest, SavedStateJumpsToTheSamePoint) {
  Rng a(2013);
  for (int i = 0; i < 1000; ++i) a.Next();
  EXPECT_EQ(a.SaveState(), "splitmix64 2013 1000");
  Rng b(5);
  b.LoadState(a.SaveState());
  EXPECT_EQ(b.Next(), 2017599443832372002ull);
  EXPECT_EQ(a.Next(), 2017599443832372002ull);
  EXPECT_EQ(b.SaveState(), "splitmix64 2013 1001");
  EXPECT_THROW(b.LoadState("2013 1000"), std::invalid_argument);  // a PCG64 state (before the change)
  EXPECT_THROW(b.LoadState("splitmix64 2013"), std::invalid_argument);
  EXPECT_THROW(b.LoadState("splitmix64 2013 10 x"), std::invalid_argument);
}

// Tests that derived seeds differ by tag and index and are stable.
TEST(RandomTest, DeriveSeedSeparatesStreams) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t i = 0; i < 100; ++i) {
    seen.insert(DeriveSeed(1, StreamTag::kMotion, i));
    seen.insert(DeriveSeed(1, StreamTag::kController, i));
    seen.insert(DeriveSeed(2, StreamTag::kMotion, i));
  }
  EXPECT_EQ(seen.size(), 300u);
  EXPECT_EQ(DeriveSeed(5, 9), DeriveSeed(5, 9));
}

// Tests UniformInt is unbiased: chi-square over 10 bins of 100,000 draws.
// The 0.999 quantile of chi-square with 9 dof is 27.88; a correct generator
// fails this one time in a thousand, and this seed is fixed.
TEST(RandomTest, UniformIntChiSquare) {
  Rng r(3);
  const int bins = 10, n = 100000;
  std::vector<int> count(bins, 0);
  for (int i = 0; i < n; ++i) ++count[r.UniformInt(bins)];
  double chi2 = 0;
  for (int c : count) chi2 += (c - n / 10.0) * (c - n / 10.0) / (n / 10.0);
  EXPECT_LT(chi2, 27.88);
  for (int i = 0; i < 1000; ++i) EXPECT_LT(r.UniformInt(7), 7u);
}

// Tests the normal's first four moments over 400,000 draws. Standard errors:
// mean 1/sqrt(n) = 0.0016, variance sqrt(2/n) = 0.0022, skewness sqrt(6/n) =
// 0.0039, kurtosis sqrt(24/n) = 0.0077; the tolerances are 5 of those.
TEST(RandomTest, NormalMoments) {
  Rng r(11);
  const int n = 400000;
  double s1 = 0, s2 = 0, s3 = 0, s4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.Normal();
    s1 += x;
    s2 += x * x;
    s3 += x * x * x;
    s4 += x * x * x * x;
  }
  const double mean = s1 / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.008);
  EXPECT_NEAR(var, 1.0, 0.011);
  EXPECT_NEAR(s3 / n, 0.0, 0.02);
  EXPECT_NEAR(s4 / n, 3.0, 0.04);
}

// Tests the normal's tail mass beyond 2 and 3 sigma (within 5 binomial
// standard errors of 0.04550 and 0.00270 over 400,000 draws).
TEST(RandomTest, NormalTails) {
  Rng r(12);
  const int n = 400000;
  int beyond2 = 0, beyond3 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = std::fabs(r.Normal());
    beyond2 += x > 2;
    beyond3 += x > 3;
  }
  EXPECT_NEAR(beyond2 / double(n), 0.04550, 5 * std::sqrt(0.0455 * 0.9545 / n));
  EXPECT_NEAR(beyond3 / double(n), 0.00270, 5 * std::sqrt(0.0027 * 0.9973 / n));
}

// Tests the exponential's mean 1/rate (5 standard errors of 1/(rate sqrt n)).
TEST(RandomTest, ExponentialMean) {
  Rng r(13);
  const int n = 200000;
  double s = 0;
  for (int i = 0; i < n; ++i) s += r.Exponential(5.0);
  EXPECT_NEAR(s / n, 0.2, 5 * 0.2 / std::sqrt(double(n)));
}

// Tests Bernoulli's edge cases: p >= 1 always, p <= 0 never.
TEST(RandomTest, BernoulliEdges) {
  Rng r(14);
  for (int i = 0; i < 10000; ++i) {
    EXPECT_TRUE(r.Bernoulli(1.0));
    EXPECT_TRUE(r.Bernoulli(1.7));
    EXPECT_FALSE(r.Bernoulli(0.0));
  }
}

}  // namespace
}  // namespace formica
