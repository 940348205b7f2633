#include "core/parallel.h"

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
