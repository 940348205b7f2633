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

// Tests that results reporting the same metric names share one copy of them (issue 33,
// class 4: a batch of N results held N copies, about 12 KB each), that each keeps its own
// values, and that changing one list (push_back) leaves the lists sharing its names as they
// were; a result whose names differ gets its own.
TEST(ResultMetrics, ShareTheirNamesAndKeepTheirValues) {
  std::vector<formica::EvaluationResult> batch(100);
  for (std::size_t i = 0; i < batch.size(); ++i) {
    batch[i].metrics = formica::Metrics{{"steps", double(i)}, {"finds", 2.0 * double(i)}};
  }
  for (const auto& r : batch) EXPECT_EQ(r.metrics.names_id(), batch[0].metrics.names_id());
  EXPECT_EQ(*batch[7].FindMetric("finds"), 14.0);
  EXPECT_EQ(batch[7].metrics[0].name, "steps");
  EXPECT_EQ(batch[7].metrics[0].value, 7.0);
  batch[3].metrics.push_back({"extra", 1.0});
  EXPECT_NE(batch[3].metrics.names_id(), batch[0].metrics.names_id());
  EXPECT_EQ(batch[0].metrics.size(), 2u);
  EXPECT_EQ(batch[3].metrics.size(), 3u);
  EXPECT_EQ(batch[0].FindMetric("extra"), nullptr);
  formica::EvaluationResult other;
  other.metrics = {{"finds", 1.0}, {"steps", 2.0}};  // the same names, another order
  EXPECT_NE(other.metrics.names_id(), batch[0].metrics.names_id());
  EXPECT_EQ(formica::MetricNames(batch), (std::vector<std::string>{"steps", "finds", "extra"}));
  const formica::Metrics back = batch[3].metrics.ToMetrics();
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[2].name, "extra");
  EXPECT_EQ(back[1].value, 6.0);
}

}  // namespace
