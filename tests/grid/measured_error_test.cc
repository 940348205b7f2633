// The lab's measured error model in the grid (issue 17): errors.localisation and
// errors.travel, Gaussian per axis with sd max(slope d + intercept, 0) by the distance d
// from the nest; errors.neighbour_miss_rate drawn apart from errors.detection_miss_rate;
// and what `formica validate` refuses of them.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "grid/grid_engine.h"
#include "tests/test_worlds.h"

namespace formica::grid {
namespace {

using formica::testing::DefaultGridWorld;
using formica::testing::ScriptedWorld;

// The lab's localisation line (docs/iant-robot.md), in metres.
DistanceError LabLocalisation() {
  DistanceError e;
  e.on = true;
  e.slope[0] = 0.164, e.slope[1] = 0.166;
  e.intercept_m[0] = -0.153, e.intercept_m[1] = -0.161;
  return e;
}

// Tests the sd at given distances, and zero below the intercept's root (0.933 m for x,
// 0.970 m for y).
TEST(MeasuredError, TheSdFollowsItsLineAndIsZeroBelowItsRoot) {
  const DistanceError e = LabLocalisation();
  EXPECT_NEAR(e.Sd(0, 5.0), 0.164 * 5 - 0.153, 1e-12);  // 0.667 m
  EXPECT_NEAR(e.Sd(1, 5.0), 0.166 * 5 - 0.161, 1e-12);
  EXPECT_NEAR(e.Sd(0, 2.5), 0.257, 1e-12);
  EXPECT_EQ(e.Sd(0, 0.5), 0.0);
  EXPECT_EQ(e.Sd(1, 0.95), 0.0);  // x's root passed, y's not
  EXPECT_GT(e.Sd(0, 0.95), 0.0);
  // Below both roots a cell is never moved.
  const ArenaGeometry arena;  // 90 cells of 1/9 m, nest (45, 45)
  Rng rng(3);
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(GridSim::PerturbByDistance(Cell{49, 47}, e, arena, rng), (Cell{49, 47}));
}

// Tests that PerturbByDistance draws each axis with its own sd at the cell's distance:
// 3 m from the nest, slope [0.1, 0.05] and intercept [0, -0.05] m give 0.3 and 0.1 m
// (2.7 and 0.9 cells); over 20,000 draws the offsets' sd is within 3% of
// sqrt(sd^2 + 1/12) (rounding to whole cells adds 1/12; the sd's standard error is 0.5%),
// and the mean within 4 standard errors of zero.
TEST(MeasuredError, EachAxisHasItsOwnSdAtTheCellsDistance) {
  DistanceError e;
  e.on = true;
  e.slope[0] = 0.1, e.slope[1] = 0.05;
  e.intercept_m[0] = 0.0, e.intercept_m[1] = -0.05;
  const ArenaGeometry arena;
  const Cell c{45 + 27, 45};  // 27 cells of 1/9 m: 3 m
  Rng rng(11);
  const int n = 20000;
  double sx = 0, sy = 0, sxx = 0, syy = 0;
  for (int k = 0; k < n; ++k) {
    const Cell p = GridSim::PerturbByDistance(c, e, arena, rng);
    const double dx = p.x - c.x, dy = p.y - c.y;
    sx += dx, sy += dy, sxx += dx * dx, syy += dy * dy;
  }
  const double mx = sx / n, my = sy / n;
  const double want_x = std::sqrt(2.7 * 2.7 + 1.0 / 12), want_y = std::sqrt(0.9 * 0.9 + 1.0 / 12);
  EXPECT_NEAR(std::sqrt(sxx / n - mx * mx), want_x, 0.03 * want_x);
  EXPECT_NEAR(std::sqrt(syy / n - my * my), want_y, 0.03 * want_y);
  EXPECT_LT(std::fabs(mx), 4 * want_x / std::sqrt(n));
  EXPECT_LT(std::fabs(my), 4 * want_y / std::sqrt(n));
}

// Tests where the models act in a run: the localisation model moves the find recorded
// at the nest (by the find's distance), the travel model the target of an informed trip
// (by the target's distance) and never an uninformed one. A find and a target 4 m out
// (36 cells); localisation sd 0.3 m (2.7 cells) in x only, travel 0.2 m (1.8 cells) in
// y only; over 2,000 trips each sd within 10% of sqrt(sd^2 + 1/12), the other axis
// never moved.
TEST(MeasuredError, LocalisationMovesTheRecordedFindAndTravelTheInformedTarget) {
  ScriptedWorld sw(1, {"errors.localisation.slope=[0.075, 0]", "errors.localisation.intercept_m=[0, 0]",
                       "errors.travel.slope=[0, 0.05]", "errors.travel.intercept_m=[0, 0]"});
  const Cell site{45 + 36, 45};
  TripKind next = TripKind::kSiteFidelity;
  std::vector<Cell> recorded;
  sw.script.at_nest = [&](int, const Observation&, const NestVisit& v) {
    if (v.carrying) recorded.push_back(sw.world.arena.WorldToCell(v.found_W_est));
    return Trip{next, sw.world.arena.CellToWorld(site)};
  };
  GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, Layout{});
  sim.Step();
  GridRobot& r = sim.robots()[0];
  for (TripKind kind : {TripKind::kSiteFidelity, TripKind::kUninformed}) {
    next = kind;
    recorded.clear();
    double tx = 0, ty = 0, fx = 0, fy = 0;
    const int n = 2000;
    for (int k = 0; k < n; ++k) {
      r.mode = Mode::kReturning;
      r.carrying = true;
      r.found = site;
      r.pos = Cell{46, 45};
      sim.Step();
      ASSERT_EQ(r.mode, Mode::kDeparting);
      tx += std::pow(r.target.x - site.x, 2), ty += std::pow(r.target.y - site.y, 2);
    }
    ASSERT_EQ(recorded.size(), static_cast<std::size_t>(n));
    for (const Cell& c : recorded) fx += std::pow(c.x - site.x, 2), fy += std::pow(c.y - site.y, 2);
    const double loc = std::sqrt(2.7 * 2.7 + 1.0 / 12), trav = std::sqrt(1.8 * 1.8 + 1.0 / 12);
    EXPECT_NEAR(std::sqrt(fx / n), loc, 0.1 * loc);
    EXPECT_EQ(fy, 0.0);
    EXPECT_EQ(tx, 0.0);
    if (kind == TripKind::kUninformed) {
      EXPECT_EQ(ty, 0.0);
    } else {
      EXPECT_NEAR(std::sqrt(ty / n), trav, 0.1 * trav);
    }
  }
}

// The mean neighbour count of a centre whose 8 neighbours all hold a resource, over
// 4,000 counts, in a grid world with `sets`.
double MeanCount(const std::vector<std::string>& sets) {
  const WorldSpec w = DefaultGridWorld(sets);
  GridSim sim(w, Genome{{0.005, 0.005, 0.002, 0.4, 0.15, 0.8, 0.5, 1.5, 0.0005}}, EvaluationSeeds{5, 6}, Layout{});
  const Cell centre{20, 20};
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) sim.SetResource(Cell{centre.x + dx, centre.y + dy}, true);
  }
  double sum = 0;
  for (int k = 0; k < 4000; ++k) sum += sim.CountNeighbours(centre, 0);
  return sum / 4000;
}

// Tests that the two miss rates are drawn apart: the neighbour count uses
// errors.neighbour_miss_rate where given (whatever d_e is), else d_e as the study did;
// each mean within 0.1 of 8 (1 - rate) (its standard error is under 0.025). And a
// search with d_e = 0 misses nothing however high the neighbour miss rate.
TEST(MeasuredError, TheTwoMissRatesAreDrawnApart) {
  EXPECT_EQ(MeanCount({"errors.detection_miss_rate=0.6", "errors.neighbour_miss_rate=0"}), 8.0);
  EXPECT_NEAR(MeanCount({"errors.detection_miss_rate=0", "errors.neighbour_miss_rate=0.57"}), 8 * 0.43, 0.1);
  EXPECT_NEAR(MeanCount({"errors.detection_miss_rate=0.45"}), 8 * 0.55, 0.1);
  const WorldSpec w = DefaultGridWorld({"errors.detection_miss_rate=0", "errors.neighbour_miss_rate=0.9"});
  GridSim sim(w, Genome{{0.005, 0.005, 0.002, 0.4, 0.15, 0.8, 0.5, 1.5, 0.0005}}, EvaluationSeeds{3, 4});
  sim.Run();
  EXPECT_EQ(sim.Result().metric("detection_misses"), 0.0);
  EXPECT_GT(sim.collected(), 50);
}

// Expects reading the grid world with `sets` to fail at `location` on `field` with `words`.
void ExpectRefused(const std::vector<std::string>& sets, const std::string& field, const std::string& words) {
  try {
    DefaultGridWorld(sets);
    FAIL() << "no error for " << field;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

// Tests what the world reader refuses: a negative slope, lists of the wrong length,
// an unknown key, a miss rate out of [0, 1), and a σ above 0 beside either model.
TEST(MeasuredError, BadModelsAreRefused) {
  ExpectRefused({"errors.localisation.slope=[-0.1, 0.1]", "errors.localisation.intercept_m=[0, 0]"},
                "errors.localisation.slope", "must be >= 0");
  ExpectRefused({"errors.travel.slope=[0.1]", "errors.travel.intercept_m=[0, 0]"}, "errors.travel.slope",
                "two numbers");
  ExpectRefused({"errors.travel.slope=[0.1, 0.1]", "errors.travel.intercept_m=[0, 0, 0]"}, "errors.travel.intercept_m",
                "two numbers");
  ExpectRefused({"errors.travel.slope=[0.1, 0.1]"}, "errors.travel.intercept_m", "missing required field");
  ExpectRefused({"errors.localisation.slope=[0.1, 0.1]", "errors.localisation.intercept_m=[0, 0]",
                 "errors.localisation.offset=1"},
                "errors.localisation.offset", "unknown key");
  ExpectRefused({"errors.neighbour_miss_rate=1"}, "errors.neighbour_miss_rate", "[0, 1)");
  ExpectRefused({"errors.positional_sigma_cells=2", "errors.travel.slope=[0.1, 0.1]", "errors.travel.intercept_m=[0, 0]"},
                "errors.positional_sigma_cells", "cannot be combined");
  // σ = 0 beside a model is no conflict.
  const WorldSpec ok = DefaultGridWorld({"errors.positional_sigma_cells=0", "errors.travel.slope=[0.1, 0.1]",
                                         "errors.travel.intercept_m=[0, 0]"});
  EXPECT_TRUE(ok.errors.travel.on);
  EXPECT_FALSE(ok.errors.localisation.on);
}

}  // namespace
}  // namespace formica::grid
