// Determinism as a test (Box2D's test_determinism habit): a fixed-seed batch of
// evaluations hashed, the same for 1 and 2 threads, across runs, and equal to a
// recorded constant. A deliberate change of the model or of a random stream
// changes the constant; update it in the same commit and say why.
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "core/engine.h"
#include "core/hash.h"
#include "core/parallel.h"
#include "grid/grid_engine.h"
#include "tests/test_worlds.h"

namespace formica {
namespace {

std::uint64_t BatchHash(int threads, const WorldSpec& w, const Genome& g) {
  const std::size_t n = 24;
  std::vector<EvaluationResult> results(n);
  ParallelFor(n, threads, [&](std::size_t i, int) { results[i] = Evaluate(w, g, SeedsForReplicate(2013, i)); });
  std::uint64_t h = kFnvOffset;
  for (const EvaluationResult& r : results) {
    h = Fnv1aValue(r.collected, h);
    for (const Metric& m : r.metrics) h = Fnv1aValue(m.value, Fnv1a(m.name, h));
  }
  return h;
}

const Genome kGenome{{0.005, 0.005, 0.002, 0.4, 0.15, 0.8, 0.5, 1.5, 0.0005}};

// Tests that a batch gives the same bits on 1 and 2 threads and when repeated.
TEST(DeterminismTest, SameForAnyThreadCount) {
  const WorldSpec w = testing::DefaultGridWorld({"errors.positional_sigma_cells=2", "errors.detection_miss_rate=0.2"});
  const std::uint64_t one = BatchHash(1, w, kGenome);
  EXPECT_EQ(one, BatchHash(2, w, kGenome));
  EXPECT_EQ(one, BatchHash(4, w, kGenome));
  EXPECT_EQ(one, BatchHash(1, w, kGenome));
}

// Tests that the batch's hash matches the recorded one (catches silent changes
// of the model, the streams or the distributions between builds and machines).
TEST(DeterminismTest, MatchesRecordedHash) {
  const WorldSpec w = testing::DefaultGridWorld({"errors.positional_sigma_cells=2", "errors.detection_miss_rate=0.2"});
  // 2026-12-14: the robot_s_* metrics (time per mode) joined the hashed metrics; with
  // them left out the batch still hashes to the previous 0x2a0a9315c1a10e15 (checked).
  // 2026-12-17: robot_s_counting, neighbours_true/_counted and the lab's error profiles
  // (*_error_bin*) joined them; with those left out it still hashes to the previous
  // 0x3f881237bee4ee1f (checked).
  // 2026-12-24: the random generator became SplitMix64 (was PCG64): every draw changed.
  // The pile layout's PolarCell and RoundHalfAway in place of lround, built with PCG64,
  // still hash to the previous 0xaf67c51a154295aa (checked).
  // 2026-12-25: the return and recruit error profiles (return_error_bin*, recruit_error_bin*)
  // joined the hashed metrics; with them left out it still hashes to the previous
  // 0x8d858601e156f103 (checked).
  EXPECT_EQ(BatchHash(2, w, kGenome), 0x6372da996b567970ull) << std::hex << BatchHash(2, w, kGenome);
}

// Tests that layouts depend only on the layout seed: two teams with different
// behaviour seeds start on the same resources, and behave differently.
TEST(DeterminismTest, LayoutSharedByLayoutSeed) {
  const WorldSpec w = testing::DefaultGridWorld();
  grid::GridSim a(w, kGenome, EvaluationSeeds{77, 1});
  grid::GridSim b(w, kGenome, EvaluationSeeds{77, 2});
  grid::GridSim c(w, kGenome, EvaluationSeeds{78, 1});
  int same = 0, differ = 0, resources = 0;
  for (int x = 0; x < 90; ++x) {
    for (int y = 0; y < 90; ++y) {
      same += a.HasResource(Cell{x, y}) == b.HasResource(Cell{x, y});
      differ += a.HasResource(Cell{x, y}) != c.HasResource(Cell{x, y});
      resources += a.HasResource(Cell{x, y});
    }
  }
  EXPECT_EQ(resources, 256);
  EXPECT_EQ(same, 90 * 90);
  EXPECT_GT(differ, 0);
  a.Run();
  b.Run();
  EXPECT_NE(a.Result().metric("travel_steps"), b.Result().metric("travel_steps"));
}

// Tests that an evaluation's layout is the one its generator draws from the layout
// seed, however many evaluations before it on the thread shared the seed (layouts are
// cached per thread): also for another world's generator at the same seed, and for
// the same generator on another arena.
TEST(DeterminismTest, LayoutsAreTheGeneratorsWhateverRanBefore) {
  const WorldSpec power = testing::DefaultGridWorld();
  const WorldSpec piles = testing::DefaultGridWorld({"layout.type=clustered"});
  const WorldSpec wide = testing::DefaultGridWorld({"arena.cells=120", "nest.cell=[60, 60]"});
  const auto drawn = [](const WorldSpec& w, std::uint64_t seed) {
    Rng rng(seed);
    return w.layout->Generate(w.arena, rng).resources;
  };
  const auto held = [](const WorldSpec& w, std::uint64_t seed) {
    grid::GridSim sim(w, kGenome, EvaluationSeeds{seed, 5});
    std::vector<Cell> cells;
    for (int y = 0; y < w.arena.cells; ++y) {
      for (int x = 0; x < w.arena.cells; ++x) {
        if (sim.HasResource(Cell{x, y})) cells.push_back(Cell{x, y});
      }
    }
    return cells;
  };
  const auto sorted = [](std::vector<Cell> c) {
    std::sort(c.begin(), c.end(), [](Cell a, Cell b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
    c.erase(std::unique(c.begin(), c.end()), c.end());
    return c;
  };
  for (int round = 0; round < 2; ++round) {
    for (std::uint64_t seed : {3u, 4u, 3u}) {
      for (const WorldSpec* w : {&power, &piles, &wide}) {
        EXPECT_EQ(held(*w, seed), sorted(drawn(*w, seed))) << "seed " << seed << " cells " << w->arena.cells;
      }
    }
  }
  EXPECT_NE(held(power, 3), held(piles, 3));
}

}  // namespace
}  // namespace formica
