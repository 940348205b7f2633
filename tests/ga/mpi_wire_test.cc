// The MPI evaluator's wire form: what a worker sends is what rank 0 reads, bit for bit.
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "ga/mpi_evaluator.h"

namespace formica::ga {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Tests that a task survives encoding exactly: its id, its world's hash, both
// seeds (full 64 bits) and every gene, including values with no short decimal form.
TEST(MpiWireTest, TaskRoundTripIsExact) {
  const Genome g{{0.1, 1.0 / 3.0, std::nextafter(0.5, 1.0), 0.0, 1e-300, 123456.789}};
  const EvaluationSeeds seeds{0xfedcba9876543210ULL, 0x0123456789abcdefULL};
  std::uint64_t id = 0, world = 0;
  Genome back;
  EvaluationSeeds seeds_back;
  DecodeTask(EncodeTask(987654321012ULL, 0x8000000000000001ULL, g, seeds), id, world, back, seeds_back);
  EXPECT_EQ(id, 987654321012ULL);
  EXPECT_EQ(world, 0x8000000000000001ULL);
  EXPECT_EQ(seeds_back, seeds);
  ASSERT_EQ(back.values.size(), g.values.size());
  for (std::size_t i = 0; i < g.values.size(); ++i) EXPECT_TRUE(SameBits(back.values[i], g.values[i])) << i;
}

// Tests that a result survives encoding exactly: count, status, failure text and
// every metric's name and value (NaN and -0 included), in order.
TEST(MpiWireTest, ResultRoundTripIsExact) {
  EvaluationResult r;
  r.collected = 187;
  r.ok = false;
  r.failure = "robot 3 left the arena at t = 12.5 s";
  r.metrics = {{"collisions", 4.0},
               {"pickup_error_m", 0.1 + 0.2},
               {"nan", std::numeric_limits<double>::quiet_NaN()},
               {"neg_zero", -0.0},
               {"", 1e308}};
  std::uint64_t id = 0;
  const EvaluationResult back = DecodeResult(EncodeResult(42, r), id);
  EXPECT_EQ(id, 42u);
  EXPECT_EQ(back.collected, 187);
  EXPECT_FALSE(back.ok);
  EXPECT_EQ(back.failure, r.failure);
  ASSERT_EQ(back.metrics.size(), r.metrics.size());
  for (std::size_t i = 0; i < r.metrics.size(); ++i) {
    EXPECT_EQ(back.metrics[i].name, r.metrics[i].name);
    EXPECT_TRUE(SameBits(back.metrics[i].value, r.metrics[i].value)) << r.metrics[i].name;
  }
}

// Tests that a truncated or over-long message is refused, not read past its end.
TEST(MpiWireTest, MalformedMessagesAreRefused) {
  EvaluationResult r;
  r.metrics = {{"a", 1.0}, {"bb", 2.0}};
  const std::vector<char> good = EncodeResult(7, r);
  std::uint64_t id = 0;
  for (std::size_t n = 0; n < good.size(); ++n) {
    const std::vector<char> cut(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_THROW(DecodeResult(cut, id), std::runtime_error) << n << " bytes";
  }
  std::vector<char> longer = good;
  longer.push_back('x');
  EXPECT_THROW(DecodeResult(longer, id), std::runtime_error);

  const std::vector<char> task = EncodeTask(1, 2, Genome{{1.0, 2.0}}, {});
  Genome g;
  EvaluationSeeds s;
  std::uint64_t world = 0;
  EXPECT_THROW(DecodeTask(std::vector<char>(task.begin(), task.end() - 1), id, world, g, s), std::runtime_error);

  WorldSpec w;
  w.file = "worlds/paper-grid.yaml";
  w.overrides = {{"robots.count", "6"}};
  const std::vector<char> ref = EncodeWorld(w);
  EXPECT_THROW(DecodeWorld(std::vector<char>(ref.begin(), ref.end() - 1)), std::runtime_error);
}

// Tests that a world travels as what it takes to load it again: its hash,
// file name and every override (path and YAML text), in order.
TEST(MpiWireTest, WorldRoundTripIsExact) {
  WorldSpec w;
  w.file = "/shared/formica/worlds/paper-physics.yaml";
  w.hash = 0xdeadbeefcafef00dULL;
  w.overrides = {{"evaluation.duration_s", "600"}, {"errors.detection_miss_rate", "0.25"}, {"robots.count", ""}};
  const WorldRef back = DecodeWorld(EncodeWorld(w));
  EXPECT_EQ(back.hash, w.hash);
  EXPECT_EQ(back.file, w.file);
  ASSERT_EQ(back.overrides.size(), w.overrides.size());
  for (std::size_t i = 0; i < w.overrides.size(); ++i) {
    EXPECT_EQ(back.overrides[i].path, w.overrides[i].path);
    EXPECT_EQ(back.overrides[i].value, w.overrides[i].value);
  }
}

}  // namespace
}  // namespace formica::ga
