#include "core/parallel.h"
#include "core/engine.h"

#include <atomic>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace formica {
namespace {

// Tests that every task runs exactly once on any thread count, with valid worker ids.
TEST(ParallelTest, EveryTaskOnce) {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<std::atomic<int>> hits(1000);
    std::atomic<bool> bad_worker{false};
    ParallelFor(hits.size(), threads, [&](std::size_t i, int w) {
      hits[i]++;
      if (w < 0 || w >= threads) bad_worker = true;
    });
    for (auto& h : hits) EXPECT_EQ(h.load(), 1);
    EXPECT_FALSE(bad_worker);
  }
}

// Tests that a task's exception reaches the caller.
TEST(ParallelTest, ExceptionPropagates) {
  EXPECT_THROW(ParallelFor(100, 2, [](std::size_t i, int) {
                 if (i == 37) throw std::runtime_error("task 37");
               }),
               std::runtime_error);
}

}  // namespace
}  // namespace formica

namespace {

// Tests that a batch's metric names are each one once, in the order they first appear,
// the completed evaluations' first: a failed evaluation that reported none (a plug-in that
// threw) neither empties nor reorders the columns, and a metric only some evaluations
// report is still a column; FindMetric answers by name.
TEST(MetricNames, AreTheUnionInOrderOfFirstAppearanceCompletedFirst) {
  formica::EvaluationResult failed;
  failed.ok = false;
  failed.failure = "the controller threw";
  formica::EvaluationResult a, b;
  a.metrics = {{"steps", 1}, {"finds", 2}};
  b.metrics = {{"steps", 3}, {"extra", 4}, {"finds", 5}};
  EXPECT_EQ(formica::MetricNames({failed, a, b}), (std::vector<std::string>{"steps", "finds", "extra"}));
  formica::EvaluationResult odd;
  odd.ok = false;
  odd.metrics = {{"partial", 9}, {"steps", 1}};
  EXPECT_EQ(formica::MetricNames({odd, a}), (std::vector<std::string>{"steps", "finds", "partial"}));
  EXPECT_TRUE(formica::MetricNames({failed}).empty());
  ASSERT_NE(b.FindMetric("extra"), nullptr);
  EXPECT_EQ(*b.FindMetric("extra"), 4);
  EXPECT_EQ(a.FindMetric("extra"), nullptr);
}

}  // namespace
