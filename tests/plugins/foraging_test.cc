#include "foraging/layouts.h"

#include <cmath>
#include <limits>
#include <numbers>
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

// Tests that PolarCell gives the integers the formula gives with libm's cos and sin:
// on 2 million random placements like a pile's (angles in [0, 2 pi), radii up to the
// 720 a 90-cell lattice can reach), at angles and radii far outside them, and where a
// coordinate lies on or next to a rounding boundary (the fallback's cases), e.g. r = 1
// at a = pi/3, where cos is 1/2 to within an ulp.
TEST(LayoutTest, PolarCellIsTheLibmFormulaBitForBit) {
  const auto libm = [](Cell c, double r, double a) {
    return Cell{static_cast<int>(std::lround(c.x + r * std::cos(a))),
                static_cast<int>(std::lround(c.y + r * std::sin(a)))};
  };
  Rng rng(17);
  long checked = 0;
  const auto check = [&](Cell c, double r, double a) {
    ASSERT_EQ(PolarCell(c, r, a), libm(c, r, a)) << c.x << " " << c.y << " r " << r << " a " << a;
    ++checked;
  };
  for (int i = 0; i < 2000000; ++i) {
    const Cell c{2 + static_cast<int>(rng.UniformInt(84)), 2 + static_cast<int>(rng.UniformInt(84))};
    const double radius = i % 4 == 0 ? 720.0 : 2.0 + static_cast<double>(rng.UniformInt(12));
    check(c, rng.Uniform(0.0, radius), rng.Uniform(0.0, 2 * std::numbers::pi));
  }
  for (int i = 0; i < 100000; ++i) {
    const Cell c{static_cast<int>(rng.UniformInt(200)) - 100, static_cast<int>(rng.UniformInt(200)) - 100};
    check(c, rng.Uniform(-50.0, 50.0), rng.Uniform(-0x1.0p21, 0x1.0p21));
  }
  // Boundaries: multiples of pi/6 and pi/4 (cos or sin near 0, 1/2, sqrt(2)/2, 1) at
  // radii that put the sum on a half-integer, and the neighbouring doubles of each.
  const double pi = std::numbers::pi;
  for (int m = -24; m <= 24; ++m) {
    for (const double base : {m * pi / 6, m * pi / 4}) {
      for (const double r : {0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 2.5 * std::sqrt(2.0), 5.0, 7.0, 11.0}) {
        double a = base;
        for (int k = 0; k < 4; ++k) a = std::nextafter(a, -10.0);
        for (int k = 0; k < 9; ++k, a = std::nextafter(a, 10.0)) check(Cell{45, 45}, r, a);
      }
    }
  }
  check(Cell{3, 4}, 0.0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_GT(checked, 2100000);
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
