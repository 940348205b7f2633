#include "random_walk/random_walk.h"

#include <gtest/gtest.h>

#include "tests/test_worlds.h"

namespace formica {
namespace {

// Tests that the baseline declares its own two parameters and forages in the
// paper's grid, so the controller interface is not CPFA-specific.
TEST(RandomWalkTest, ForagesInGrid) {
  const WorldSpec w = testing::DefaultGridWorld({"robots.controller=formica.random_walk"});
  ASSERT_EQ(w.controller->parameters().size(), 2u);
  EXPECT_EQ(w.controller->parameters()[1].name, "turn_sigma");
  const EvaluationResult r = Evaluate(w, Genome{{0.002, 0.3}}, EvaluationSeeds{1, 2});
  EXPECT_GT(r.collected, 5);
  EXPECT_EQ(r.collected, Evaluate(w, Genome{{0.002, 0.3}}, EvaluationSeeds{1, 2}).collected);
}

}  // namespace
}  // namespace formica
