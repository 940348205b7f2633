// Unit tests of the DDSA's spiral geometry and controller, built by this
// project's CMake when GTest is found (ctest in the example's build folder).
#include "ddsa.h"

#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include <gtest/gtest.h>

#include "core/settings.h"

namespace ddsa {
namespace {

using formica::Observation;
using formica::SearchAction;
using formica::TeamContext;
using formica::Trip;
using formica::Vec2;

ArenaGeometry Arena(int cells, Cell nest) {
  ArenaGeometry a;
  a.cells = cells;
  a.size_m = cells * 0.1;
  a.nest = nest;
  return a;
}

int Chebyshev(Cell a, Cell b) { return std::max(std::abs(a.x - b.x), std::abs(a.y - b.y)); }
bool Neighbours(Cell a, Cell b) { return Chebyshev(a, b) == 1; }

// How often each cell is a ring cell of one of the team's paths.
std::map<std::pair<int, int>, int> RingVisits(const ArenaGeometry& arena, int robots, int spacing) {
  std::map<std::pair<int, int>, int> visits;
  for (int i = 0; i < robots; ++i) {
    SpiralSpec s;
    s.robots = robots;
    s.robot = i;
    s.spacing_cells = spacing;
    for (const PathPoint& p : SpiralPath(arena, s)) {
      if (p.kind == PointKind::kRing) ++visits[{p.cell.x, p.cell.y}];
    }
  }
  return visits;
}

// Tests that a ring is the 8R cells at Chebyshev radius R, each once, walked in unit
// steps counter-clockwise and closing on its south-east corner.
TEST(DdsaGeometry, RingIsTheSquareWalkedOnce) {
  for (int r = 1; r <= 6; ++r) {
    const std::vector<Cell> ring = RingOffsets(r);
    ASSERT_EQ(ring.size(), static_cast<std::size_t>(8 * r));
    std::map<std::pair<int, int>, int> seen;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      EXPECT_EQ(Chebyshev(ring[k], {0, 0}), r);
      ++seen[{ring[k].x, ring[k].y}];
      const Cell& next = ring[(k + 1) % ring.size()];
      EXPECT_EQ(std::abs(next.x - ring[k].x) + std::abs(next.y - ring[k].y), 1) << "r " << r << " k " << k;
    }
    EXPECT_EQ(seen.size(), ring.size());
    EXPECT_EQ(ring.front(), (Cell{r, -r + 1}));
    EXPECT_EQ(ring.back(), (Cell{r, -r}));
    EXPECT_EQ(ring[1], (Cell{r, -r + 2}));  // counter-clockwise: north first
  }
  EXPECT_THROW(RingOffsets(0), std::invalid_argument);
}

// Tests that N interleaved spirals visit every cell of the square around a centred
// nest exactly once as ring cells (for several team sizes), and the nest never.
TEST(DdsaGeometry, InterleavedSpiralsCoverTheSquareOnce) {
  const ArenaGeometry arena = Arena(31, {15, 15});
  for (int robots : {1, 2, 3, 6}) {
    const auto visits = RingVisits(arena, robots, 1);
    EXPECT_EQ(visits.size(), static_cast<std::size_t>(31 * 31 - 1)) << robots << " robots";
    for (const auto& [cell, n] : visits) {
      EXPECT_EQ(n, 1) << robots << " robots, cell " << cell.first << "," << cell.second;
    }
    EXPECT_EQ(visits.count({15, 15}), 0u);
  }
}

// Tests that the paper's arena (90 cells, nest at 45,45, one ring partly off the
// lattice) is covered once by six robots: every lattice cell but the nest.
TEST(DdsaGeometry, PaperArenaCoveredOnceBySix) {
  const ArenaGeometry arena = Arena(90, {45, 45});
  EXPECT_EQ(LastRadius(arena), 45);
  const auto visits = RingVisits(arena, 6, 1);
  EXPECT_EQ(visits.size(), static_cast<std::size_t>(90 * 90 - 1));
  for (const auto& [cell, n] : visits) EXPECT_EQ(n, 1);
}

// Tests that a spacing of s puts the team's rings at every s-th radius only, once each.
TEST(DdsaGeometry, SpacingSkipsRings) {
  const ArenaGeometry arena = Arena(41, {20, 20});
  const auto visits = RingVisits(arena, 3, 2);
  std::size_t expected = 0;
  for (int r = 2; r <= 20; r += 2) expected += static_cast<std::size_t>(8 * r);
  EXPECT_EQ(visits.size(), expected);
  for (const auto& [cell, n] : visits) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(Chebyshev({cell.first, cell.second}, {20, 20}) % 2, 0);
  }
  // Robot 1 of 3: radii 4, 10, 16.
  SpiralSpec s;
  s.robots = 3;
  s.robot = 1;
  s.spacing_cells = 2;
  std::vector<int> radii;
  for (const PathPoint& p : SpiralPath(arena, s)) {
    if (p.kind == PointKind::kRing && (radii.empty() || radii.back() != p.ring)) radii.push_back(p.ring);
  }
  EXPECT_EQ(radii, (std::vector<int>{4, 10, 16}));
}

// Tests that a path is walkable: each point is one step (8-neighbourhood) from the
// previous one unless it is a jump, whose approach is an inside neighbour; and that
// the first point is reached from the cell before it on the diagonal.
TEST(DdsaGeometry, PathIsWalkableInSteps) {
  const ArenaGeometry arena = Arena(41, {20, 20});
  SpiralSpec s;
  s.robots = 4;
  s.robot = 2;
  const std::vector<PathPoint> path = SpiralPath(arena, s);
  ASSERT_FALSE(path.empty());
  EXPECT_TRUE(path[0].jump);
  EXPECT_EQ(path[0].cell, (Cell{23, 18}));      // ring 3, after its south-east corner
  EXPECT_EQ(path[0].approach, (Cell{22, 18}));  // (2, -2) from the nest
  for (std::size_t k = 1; k < path.size(); ++k) {
    EXPECT_FALSE(path[k].jump) << k;  // a centred nest: nothing to skip
    EXPECT_TRUE(Neighbours(path[k - 1].cell, path[k].cell)) << k;
  }
  // The connector from ring 3 to ring 7: diagonal, (4,-4) .. (6,-6), then east onto ring 7.
  std::size_t k = 0;
  while (path[k].kind == PointKind::kRing) ++k;
  EXPECT_EQ(k, 24u);
  EXPECT_EQ(path[k].cell, (Cell{24, 16}));
  EXPECT_EQ(path[k + 2].cell, (Cell{26, 14}));
  EXPECT_EQ(path[k + 3].kind, PointKind::kRing);
  EXPECT_EQ(path[k + 3].cell, (Cell{27, 14}));
}

// Tests that with an off-centre nest every point lies inside, the points beyond the
// arena's edge are skipped with a jump to the next inside point, and the path ends
// with the last ring that has an inside cell.
TEST(DdsaGeometry, OffCentreNestSkipsOutsideCells) {
  const ArenaGeometry arena = Arena(30, {5, 8});
  EXPECT_EQ(LastRadius(arena), 24);
  std::map<std::pair<int, int>, int> all;
  int jumps = 0;
  for (int i = 0; i < 3; ++i) {
    SpiralSpec s;
    s.robots = 3;
    s.robot = i;
    const std::vector<PathPoint> path = SpiralPath(arena, s);
    for (std::size_t k = 0; k < path.size(); ++k) {
      const PathPoint& p = path[k];
      EXPECT_TRUE(arena.InGrid(p.cell));
      if (p.kind == PointKind::kRing) ++all[{p.cell.x, p.cell.y}];
      if (p.jump) {
        ++jumps;
        EXPECT_TRUE(arena.InGrid(p.approach));
        EXPECT_TRUE(Neighbours(p.approach, p.cell)) << k;
      } else if (k > 0) {
        EXPECT_TRUE(Neighbours(path[k - 1].cell, p.cell)) << k;
      }
    }
  }
  EXPECT_GT(jumps, 3);
  EXPECT_EQ(all.size(), static_cast<std::size_t>(30 * 30 - 1));  // still every cell once
  for (const auto& [cell, n] : all) EXPECT_EQ(n, 1);
}

// Tests that an edge margin keeps the path off the cells whose centre lies nearer the edge.
TEST(DdsaGeometry, EdgeMarginExcludesBorderCells) {
  const ArenaGeometry arena = Arena(21, {10, 10});  // 0.1 m cells
  SpiralSpec s;
  s.edge_m = 0.12;  // cell 0 and 20 (centre 0.05 m from the edge) and 1, 19 (0.15 m) : only 0, 20 go
  int max_r = 0;
  for (const PathPoint& p : SpiralPath(arena, s)) {
    EXPECT_TRUE(Inside(arena, p.cell, s.edge_m));
    EXPECT_NE(p.cell.x, 0);
    EXPECT_NE(p.cell.y, 20);
    max_r = std::max(max_r, Chebyshev(p.cell, arena.nest));
  }
  EXPECT_EQ(max_r, 9);
  EXPECT_FALSE(Inside(arena, {0, 5}, 0.12));
  EXPECT_TRUE(Inside(arena, {1, 5}, 0.12));
}

// Tests that the clockwise spiral is the counter-clockwise one mirrored in y.
TEST(DdsaGeometry, ClockwiseIsTheMirror) {
  const ArenaGeometry arena = Arena(21, {10, 10});
  SpiralSpec ccw;
  ccw.robots = 2;
  SpiralSpec cw = ccw;
  cw.clockwise = true;
  const auto a = SpiralPath(arena, ccw);
  const auto b = SpiralPath(arena, cw);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(b[k].cell, (Cell{a[k].cell.x, 20 - a[k].cell.y}));
  }
}

// Tests the spacing a genome value stands for.
TEST(DdsaGeometry, SpacingFromGenome) {
  EXPECT_EQ(SpacingCells(0.0), 1);
  EXPECT_EQ(SpacingCells(1.49), 1);
  EXPECT_EQ(SpacingCells(1.5), 2);
  EXPECT_EQ(SpacingCells(3.2), 3);
}

// ---------------------------------------------------------------------------
// The controller, driven the grid's way: one cell per step along the rounded heading.
// ---------------------------------------------------------------------------

struct Walker {
  ArenaGeometry arena;
  Cell pos;
  double heading = 0.3;
  void Apply(const SearchAction& a) {
    if (a.turn) heading = std::remainder(heading + a.turn_rad, 2 * std::numbers::pi);
    if (!a.move) return;
    pos.x += static_cast<int>(std::lround(std::cos(heading)));
    pos.y += static_cast<int>(std::lround(std::sin(heading)));
  }
  Observation Obs() const {
    Observation o;
    o.p_WR_est = arena.CellToWorld(pos);
    o.heading_est_rad = heading;
    o.at_nest = pos == arena.nest;
    return o;
  }
};

std::unique_ptr<formica::TeamController> Team(const ArenaGeometry& arena, int robots, double spacing,
                                              formica::Settings settings = {}) {
  DdsaPlugin plugin;
  TeamContext ctx;
  ctx.robots = robots;
  ctx.arena = arena;
  ctx.settings = settings.Names().empty() ? formica::DefaultSettings(plugin.settings(), "ddsa") : settings;
  return plugin.MakeTeam(formica::Genome{{spacing}}, ctx);
}

// Tests that a robot walks its whole path by search steps (every point stepped on, in
// order), then gives up, is sent home and stays: turns alone of nothing forever.
TEST(DdsaController, WalksItsPathThenStaysHome) {
  const ArenaGeometry arena = Arena(21, {10, 10});
  auto team = Team(arena, 2, 1.0);
  SpiralSpec s;
  s.robots = 2;
  s.robot = 1;
  const std::vector<PathPoint> path = SpiralPath(arena, s);
  Walker w{arena, arena.nest};
  const Trip first = team->Begin(1, w.Obs());
  EXPECT_EQ(arena.WorldToCell(first.target_W), path[0].approach);
  w.pos = path[0].approach;
  team->Arrived(1, w.Obs());
  std::size_t k = 0;
  int steps = 0;
  for (; steps < 10000; ++steps) {
    const SearchAction a = team->SearchStep(1, w.Obs());
    if (a.give_up) break;
    ASSERT_TRUE(a.move);
    w.Apply(a);
    ASSERT_LT(k, path.size());
    ASSERT_EQ(w.pos, path[k].cell) << "step " << steps;
    ++k;
  }
  EXPECT_EQ(k, path.size());
  EXPECT_EQ(steps, static_cast<int>(path.size()));  // one step per point: no turn alone by default
  w.pos = arena.nest;
  const Trip home = team->AtNest(1, w.Obs(), {});
  EXPECT_EQ(arena.WorldToCell(home.target_W), arena.nest);
  team->Arrived(1, w.Obs());
  for (int j = 0; j < 3; ++j) {
    const SearchAction a = team->SearchStep(1, w.Obs());
    EXPECT_FALSE(a.give_up);
    EXPECT_FALSE(a.move);
  }
  formica::Metrics m;
  team->AppendMetrics(m);
  ASSERT_FALSE(m.empty());
}

// Tests that after a find the robot travels back to the point where it found it and
// resumes with the next point of its path.
TEST(DdsaController, ResumesAtTheNextPointAfterAFind) {
  const ArenaGeometry arena = Arena(21, {10, 10});
  auto team = Team(arena, 3, 1.0);
  SpiralSpec s;
  s.robots = 3;
  s.robot = 0;
  const std::vector<PathPoint> path = SpiralPath(arena, s);
  Walker w{arena, arena.nest};
  team->Begin(0, w.Obs());
  w.pos = path[0].approach;
  team->Arrived(0, w.Obs());
  for (int j = 0; j < 5; ++j) w.Apply(team->SearchStep(0, w.Obs()));
  ASSERT_EQ(w.pos, path[4].cell);
  team->PickedUp(0, w.Obs(), 0);
  const Cell left_at = w.pos;
  w.pos = arena.nest;
  w.heading = -2.0;  // whatever the trip left
  const Trip back = team->AtNest(0, w.Obs(), {true, 0, {0, 0}});
  EXPECT_EQ(back.kind, formica::TripKind::kSiteFidelity);
  EXPECT_EQ(arena.WorldToCell(back.target_W), left_at);
  w.pos = left_at;
  team->Arrived(0, w.Obs());
  w.Apply(team->SearchStep(0, w.Obs()));
  EXPECT_EQ(w.pos, path[5].cell);
  w.Apply(team->SearchStep(0, w.Obs()));
  EXPECT_EQ(w.pos, path[6].cell);
}

// Tests that with turn_in_place a corner is turned alone (no step), then stepped.
TEST(DdsaController, TurnInPlaceTurnsCornersAlone) {
  const ArenaGeometry arena = Arena(21, {10, 10});
  DdsaPlugin plugin;
  formica::Settings set = formica::DefaultSettings(plugin.settings(), "ddsa");
  set.SetBoolean("turn_in_place", true);
  auto team = Team(arena, 1, 1.0, set);
  Walker w{arena, arena.nest};
  w.heading = 0.0;
  team->Begin(0, w.Obs());
  team->Arrived(0, w.Obs());
  // Ring 1 of one robot: east onto (1, 0), then a corner north.
  SearchAction a = team->SearchStep(0, w.Obs());
  EXPECT_TRUE(a.move);
  w.Apply(a);
  EXPECT_EQ(w.pos, (Cell{11, 10}));
  a = team->SearchStep(0, w.Obs());
  EXPECT_FALSE(a.move);
  EXPECT_NEAR(a.turn_rad, std::numbers::pi / 2, 1e-12);
  w.Apply(a);
  a = team->SearchStep(0, w.Obs());
  EXPECT_TRUE(a.move);
  w.Apply(a);
  EXPECT_EQ(w.pos, (Cell{11, 11}));
}

// Tests that points beyond the arena's edge are skipped by going home and travelling
// to the approach of the next inside point.
TEST(DdsaController, SkipsOutsidePointsByATrip) {
  const ArenaGeometry arena = Arena(20, {3, 10});
  auto team = Team(arena, 1, 1.0);
  SpiralSpec s;
  const std::vector<PathPoint> path = SpiralPath(arena, s);
  std::size_t jump = 1;
  while (!path[jump].jump) ++jump;
  Walker w{arena, arena.nest};
  team->Begin(0, w.Obs());
  w.pos = path[0].approach;
  team->Arrived(0, w.Obs());
  SearchAction a;
  for (std::size_t k = 0; k < jump; ++k) {
    a = team->SearchStep(0, w.Obs());
    ASSERT_FALSE(a.give_up) << k;
    w.Apply(a);
  }
  a = team->SearchStep(0, w.Obs());
  EXPECT_TRUE(a.give_up);
  w.pos = arena.nest;
  const Trip t = team->AtNest(0, w.Obs(), {});
  EXPECT_EQ(t.kind, formica::TripKind::kUninformed);
  EXPECT_EQ(arena.WorldToCell(t.target_W), path[jump].approach);
  w.pos = path[jump].approach;
  team->Arrived(0, w.Obs());
  w.Apply(team->SearchStep(0, w.Obs()));
  EXPECT_EQ(w.pos, path[jump].cell);
}

// Tests that the parameter and settings declarations are what the README lists.
TEST(DdsaController, Declarations) {
  DdsaPlugin plugin;
  ASSERT_EQ(plugin.parameters().size(), 1u);
  EXPECT_EQ(plugin.parameters()[0].name, "ring_spacing");
  EXPECT_TRUE(formica::SettingSpecProblems(plugin.settings()).empty());
  const formica::Settings d = formica::DefaultSettings(plugin.settings(), "ddsa");
  EXPECT_FALSE(d.Boolean("clockwise"));
  EXPECT_FALSE(d.Boolean("turn_in_place"));
  EXPECT_TRUE(d.Boolean("return_when_done"));
  EXPECT_EQ(d.Number("edge_clearance_m"), 0.0);
}

}  // namespace
}  // namespace ddsa
