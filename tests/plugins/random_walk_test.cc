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

// Tests that the evolved CPFA (worlds/params/paper-evolved.yaml) outperforms
// the baseline on the power-law layout: over 30 paired layouts the means are
// about 165 and 117 with per-evaluation sd about 13, so a 20% margin is more
// than 10 standard errors of either mean.
TEST(RandomWalkTest, EvolvedCpfaBeatsBaseline) {
  const WorldSpec rw = testing::DefaultGridWorld({"robots.controller=formica.random_walk"});
  const WorldSpec cp = testing::DefaultGridWorld();
  const Genome cpfa = LoadGenomeFile(FORMICA_SOURCE_DIR "/worlds/params/paper-evolved.yaml",
                                     cp.controller->parameters(), "formica.cpfa");
  double a = 0, b = 0;
  for (std::uint64_t i = 0; i < 30; ++i) {
    a += Evaluate(rw, Genome{{0.002, 0.3}}, SeedsForReplicate(5, i)).collected;
    b += Evaluate(cp, cpfa, SeedsForReplicate(5, i)).collected;
  }
  EXPECT_GT(b, 1.2 * a);
}

}  // namespace
}  // namespace formica
