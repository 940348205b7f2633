#include "foraging/layouts.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "tests/test_worlds.h"

namespace formica::foraging {
namespace {

std::set<std::pair<int, int>> Cells(const Layout& l) {
  std::set<std::pair<int, int>> s;
  for (const Cell& c : l.resources) s.insert({c.x, c.y});
  return s;
}

// Tests that the power-law layout has 256 distinct resources on the lattice.
TEST(LayoutTest, PowerLawCounts) {
  const PilesLayout layout = PowerLawLayout();
  EXPECT_EQ(layout.resource_count(), 256);
  EXPECT_EQ(layout.singles(), 64);
  ASSERT_EQ(layout.piles().size(), 3u);
  EXPECT_EQ(layout.piles()[0].count, 16);
  EXPECT_EQ(layout.piles()[0].size, 4);
  EXPECT_EQ(layout.piles()[1].count, 4);
  EXPECT_EQ(layout.piles()[1].size, 16);
  EXPECT_EQ(layout.piles()[2].count, 1);
  EXPECT_EQ(layout.piles()[2].size, 64);
  const ArenaGeometry arena;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    Rng rng(seed);
    const Layout l = layout.Generate(arena, rng);
    ASSERT_EQ(l.resources.size(), 256u);
    EXPECT_EQ(Cells(l).size(), 256u);
    for (const Cell& c : l.resources) ASSERT_TRUE(arena.InGrid(c));
  }
}

// Mean distance of a pile's members (a run of `size` in generation order) from their centroid.
double Spread(const Layout& l, std::size_t first, int size) {
  double mx = 0, my = 0;
  for (int k = 0; k < size; ++k) {
    mx += l.resources[first + static_cast<std::size_t>(k)].x;
    my += l.resources[first + static_cast<std::size_t>(k)].y;
  }
  mx /= size;
  my /= size;
  double d = 0;
  for (int k = 0; k < size; ++k) {
    d += std::hypot(l.resources[first + static_cast<std::size_t>(k)].x - mx,
                    l.resources[first + static_cast<std::size_t>(k)].y - my);
  }
  return d / size;
}

// Tests that piles are compact and singles are not: the 64-pile's members lie
// on average within 5 cells of their centroid (a packed disc of 64 cells has
// radius 4.5, mean distance 3), 4-piles within 2.5, while the 64 singles spread
// over the arena (mean distance ~ 35 cells).
TEST(LayoutTest, PilesAreCompact) {
  const PilesLayout layout = PowerLawLayout();
  const ArenaGeometry arena;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    Rng rng(seed);
    const Layout l = layout.Generate(arena, rng);
    EXPECT_GT(Spread(l, 0, 64), 20.0);
    for (int p = 0; p < 16; ++p) EXPECT_LT(Spread(l, 64 + 4 * static_cast<std::size_t>(p), 4), 2.5);
    for (int p = 0; p < 4; ++p) EXPECT_LT(Spread(l, 128 + 16 * static_cast<std::size_t>(p), 16), 3.5);
    EXPECT_LT(Spread(l, 192, 64), 5.0);
  }
}

// Tests that the same seed gives the same layout and another seed another.
TEST(LayoutTest, SeedDecides) {
  const PilesLayout layout = PowerLawLayout();
  const ArenaGeometry arena;
  Rng a(1), b(1), c(2);
  const Layout la = layout.Generate(arena, a), lb = layout.Generate(arena, b), lc = layout.Generate(arena, c);
  EXPECT_EQ(Cells(la), Cells(lb));
  EXPECT_NE(Cells(la), Cells(lc));
}

// Tests the clustered and random presets and overriding counts in a world.
TEST(LayoutTest, PresetsAndOverrides) {
  const WorldSpec clustered = testing::DefaultGridWorld({"layout.type=clustered"});
  EXPECT_EQ(clustered.layout->resource_count(), 256);
  const auto* piles = dynamic_cast<const PilesLayout*>(clustered.layout.get());
  ASSERT_NE(piles, nullptr);
  EXPECT_EQ(piles->singles(), 0);
  ASSERT_EQ(piles->piles().size(), 1u);
  EXPECT_EQ(piles->piles()[0].count, 4);
  const WorldSpec random = testing::DefaultGridWorld({"layout.type=random"});
  EXPECT_EQ(dynamic_cast<const PilesLayout*>(random.layout.get())->singles(), 256);
  const WorldSpec custom = testing::DefaultGridWorld({"layout.singles=10", "layout.piles=[{count: 2, size: 5}]"});
  EXPECT_EQ(custom.layout->resource_count(), 20);
  EXPECT_THROW(testing::DefaultGridWorld({"layout.piles=[{count: 2, sise: 5}]"}), ConfigError);
  EXPECT_THROW(testing::DefaultGridWorld({"layout.singles=-1"}), ConfigError);
}

// Tests that a layout too large for its lattice is refused, not looped on.
TEST(LayoutTest, TooManyRefused) {
  ArenaGeometry small;
  small.cells = 10;
  Rng rng(1);
  EXPECT_THROW(PilesLayout(60, {}).Generate(small, rng), std::runtime_error);
}

}  // namespace
}  // namespace formica::foraging
