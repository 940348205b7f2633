// Grid versus physics comparison: statistics against known values, and paired
// layouts that really are the same resource cells in both worlds.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "app/builtins.h"
#include "core/error.h"
#include "core/params.h"
#include "core/random.h"
#include "core/world_spec.h"
#include "experiments/compare.h"
#include "physics/physics_sim.h"

namespace formica::experiments {
namespace {

const std::string kSrc = FORMICA_SOURCE_DIR;

TEST(Compare, SummariesAndPairedDifferencesMatchKnownValues) {
  // Differences 2, 3, 3, 4: mean 3, sd sqrt(2/3); t = 3 / (sd / 2) = 7.3485 on 3 dof,
  // two-sided p = 0.0052079 (closed form of Student's t CDF for 3 dof); the 95% half
  // width t_{0.975,3} sd / 2 = 3.18245 * 0.40825 = 1.29923.
  const Comparison c = Compare({{"grid", {1, 2, 4, 5}, {true, true, true, true}},
                                {"physics", {3, 5, 7, 9}, {true, true, true, true}}});
  ASSERT_EQ(c.worlds.size(), 2u);
  EXPECT_DOUBLE_EQ(c.worlds[0].mean, 3.0);
  EXPECT_NEAR(c.worlds[0].sd, std::sqrt(10.0 / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(c.worlds[1].mean, 6.0);
  ASSERT_EQ(c.paired.size(), 1u);
  const PairedDifference& d = c.paired[0];
  EXPECT_EQ(d.n, 4);
  EXPECT_DOUBLE_EQ(d.mean, 3.0);
  EXPECT_NEAR(d.sd, std::sqrt(2.0 / 3.0), 1e-12);
  EXPECT_NEAR(d.t, 7.3484692283495345, 1e-9);
  EXPECT_DOUBLE_EQ(d.dof, 3.0);
  EXPECT_NEAR(d.p, 0.005207858944662913, 1e-9);
  EXPECT_NEAR(d.ci95, 1.2992282636253374, 1e-9);
  EXPECT_DOUBLE_EQ(d.gap, 1.0);  // 24 / 12 - 1
}

TEST(Compare, FailedEvaluationsDropOutOfThePairsOnly) {
  const Comparison c = Compare({{"a", {1, 2, 4, 5}, {true, false, true, true}},
                                {"b", {3, 5, 7, 9}, {true, true, true, false}}});
  EXPECT_EQ(c.worlds[0].n, 3);
  EXPECT_EQ(c.worlds[0].failed, 1);
  EXPECT_DOUBLE_EQ(c.worlds[0].mean, 10.0 / 3.0);
  EXPECT_EQ(c.paired[0].n, 2);  // replicates 0 and 2
  EXPECT_DOUBLE_EQ(c.paired[0].mean, 2.5);  // (3-1 + 7-4) / 2
  EXPECT_THROW(Compare({{"a", {1, 2}, {true, true}}, {"b", {1}, {true}}}), std::invalid_argument);
}

TEST(Compare, PairedLayoutsAreTheSameCellsInTheGridAndTheSameSpotsInThePhysicsWorld) {
  const Registry registry = BuiltinRegistry();
  const WorldSpec grid = LoadWorldFile(kSrc + "/worlds/paper-grid.yaml", {}, registry);
  const WorldSpec physics = LoadWorldFile(kSrc + "/worlds/paper-physics.yaml", {}, registry);
  EXPECT_NO_THROW(CheckPaired({&grid, &physics}, 7, 5));
  const Genome genome = LoadGenomeFile(kSrc + "/worlds/params/paper-evolved.yaml", grid.controller->parameters(),
                                       grid.controller_id);
  for (std::uint64_t r = 0; r < 3; ++r) {
    const EvaluationSeeds seeds = SeedsForReplicate(7, r);
    Rng rng(seeds.layout);
    const Layout layout = grid.layout->Generate(grid.arena, rng);
    // The physics evaluation with the same seeds lays its tags at those cells' centres.
    physics::PhysicsSim sim(physics, genome, seeds);
    ASSERT_EQ(sim.tags().size(), layout.resources.size());
    for (std::size_t k = 0; k < layout.resources.size(); ++k) {
      const Vec2 c = grid.arena.CellToWorld(layout.resources[k]);
      EXPECT_EQ(sim.tags()[k].p_W, c) << "replicate " << r << " tag " << k;
    }
  }
}

TEST(Compare, WorldsThatCannotBePairedAreRefused) {
  const Registry registry = BuiltinRegistry();
  const WorldSpec grid = LoadWorldFile(kSrc + "/worlds/paper-grid.yaml", {}, registry);
  const WorldSpec other_layout =
      LoadWorldFile(kSrc + "/worlds/paper-physics.yaml", {ConfigOverride::Parse("layout.type=random")}, registry);
  const WorldSpec other_nest =
      LoadWorldFile(kSrc + "/worlds/paper-physics.yaml", {ConfigOverride::Parse("nest.cell=[10, 10]")}, registry);
  try {
    CheckPaired({&grid, &other_layout}, 1, 3);
    FAIL() << "a different layout was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("resource cells"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CheckPaired({&grid, &other_nest}, 1, 3), ConfigError);
}

}  // namespace
}  // namespace formica::experiments
