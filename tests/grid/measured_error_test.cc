// The lab's measured error model in the grid (issue 17): errors.localisation and
// errors.travel, Gaussian per axis with sd max(slope d + intercept, 0) by the distance d
// from the nest; errors.neighbour_miss_rate drawn apart from errors.detection_miss_rate;
// and what `formica validate` refuses of them.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/engine.h"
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

// Sums a profile's metric (`what`: "n", "sq_x_m2", ...) over its bins.
double ProfileSum(const EvaluationResult& r, const std::string& name, const std::string& what) {
  double sum = 0;
  for (int k = 0; r.metrics.Find(name + "_bin" + std::to_string(k) + "_n"); ++k) {
    sum += r.metric(name + "_bin" + std::to_string(k) + "_" + what);
  }
  return sum;
}

// Tests that an informed trip's arrival is measured from the true place of the find its
// target was recorded for: robot 0 delivers a find 36 cells east of the nest with only
// localisation error (so it arrives at the recorded cell), goes back to it by site fidelity
// (a return error: its own find), and robot 1 is sent there by robot 0's pheromone (a recruit
// error); each is the arrival cell minus the find, in the find's distance bin, once.
TEST(ReturnAndRecruitError, EachArrivalIsMeasuredFromItsTargetsTrueFind) {
  ScriptedWorld sw(2, {"errors.localisation.slope=[0.075, 0]", "errors.localisation.intercept_m=[0, 0]"});
  const Cell site{45 + 36, 45};
  Vec2 est(0, 0);
  bool recruit = false;
  sw.script.at_nest = [&](int i, const Observation& o, const NestVisit& v) {
    if (i == 0 && v.carrying) {
      est = v.found_W_est;
      return Trip{TripKind::kSiteFidelity, v.found_W_est};
    }
    if (i == 1 && recruit) return Trip{TripKind::kPheromone, est};
    return Trip{TripKind::kUninformed, o.p_WR_est};
  };
  sw.script.search_step = [](int, const Observation&) {
    SearchAction a;
    a.move = false;  // stay: the search moves nobody
    return a;
  };
  GridSim sim(sw.world, Genome{}, EvaluationSeeds{3, 4}, Layout{});
  sim.Step();
  GridRobot& r0 = sim.robots()[0];
  r0.mode = Mode::kReturning;
  r0.carrying = true;
  r0.found = site;
  r0.pos = Cell{46, 45};
  sim.Step();  // home: the delivery, and the trip back to the recorded place
  ASSERT_EQ(r0.mode, Mode::kDeparting);
  ASSERT_EQ(r0.trip, TripKind::kSiteFidelity);
  const Cell recorded = sw.world.arena.WorldToCell(est);
  ASSERT_NE(recorded, site) << "no localisation error drawn: pick another seed";
  for (int k = 0; k < 400 && r0.mode == Mode::kDeparting; ++k) sim.Step();
  ASSERT_EQ(r0.pos, recorded);
  GridRobot& r1 = sim.robots()[1];
  recruit = true;
  r1.mode = Mode::kReturning;
  r1.carrying = false;
  r1.pos = Cell{46, 45};
  sim.Step();  // home, and sent by robot 0's pheromone
  ASSERT_EQ(r1.trip, TripKind::kPheromone);
  for (int k = 0; k < 400 && r1.mode == Mode::kDeparting; ++k) sim.Step();
  ASSERT_EQ(r1.pos, recorded);

  const EvaluationResult res = sim.Result();
  const Vec2 find = sw.world.arena.CellToWorld(site), nest = sw.world.arena.CellToWorld(sw.world.arena.nest);
  const int bin = static_cast<int>(std::floor((find - nest).norm()));
  const Vec2 error = sw.world.arena.CellToWorld(recorded) - find;
  for (const char* name : {"return_error", "recruit_error"}) {
    SCOPED_TRACE(name);
    const std::string b = std::string(name) + "_bin" + std::to_string(bin);
    EXPECT_EQ(ProfileSum(res, name, "n"), 1.0);
    EXPECT_EQ(res.metric(b + "_n"), 1.0);
    EXPECT_NEAR(res.metric(b + "_sum_x_m"), error.x(), 1e-12);
    EXPECT_NEAR(res.metric(b + "_sum_y_m"), error.y(), 1e-12);
    EXPECT_NEAR(res.metric(b + "_sum_d_m"), (find - nest).norm(), 1e-12);
  }
}

// Tests, over whole CPFA evaluations, that every informed trip that arrives is traced to a
// delivered find (the CPFA sends robots only to recorded places): return and recruit events
// together are the travel profile's; both kinds occur; without error every one is zero, and
// with the lab's localisation error they are not.
TEST(ReturnAndRecruitError, EveryInformedArrivalOfTheCpfaIsTracedToItsFind) {
  const Genome g{{0.005, 0.005, 0.002, 0.4, 0.15, 0.8, 0.5, 1.5, 0.0005}};
  for (bool with_error : {false, true}) {
    SCOPED_TRACE(with_error ? "localisation error" : "no error");
    const WorldSpec w = DefaultGridWorld(with_error ? std::vector<std::string>{"errors.localisation.slope=[0.164, 0.166]",
                                                                               "errors.localisation.intercept_m=[-0.153, -0.161]"}
                                                    : std::vector<std::string>{});
    const EvaluationResult r = Evaluate(w, g, SeedsForReplicate(7, 0));
    const double returns = ProfileSum(r, "return_error", "n"), recruits = ProfileSum(r, "recruit_error", "n");
    EXPECT_GT(returns, 0);
    EXPECT_GT(recruits, 0);
    EXPECT_EQ(returns + recruits, ProfileSum(r, "travel_error", "n"));
    const double sq = ProfileSum(r, "return_error", "sq_x_m2") + ProfileSum(r, "recruit_error", "sq_y_m2");
    if (with_error) {
      EXPECT_GT(sq, 0);
    } else {
      EXPECT_EQ(sq, 0);
    }
  }
}

// Tests each robot's constant bias (errors.robot_bias) over 20 CPFA evaluations of the
// iAnt grid (8 cm cells): with an odometry scale and a heading offset of sd 0.12 (6.9
// degrees) the recorded finds err by about 0.12 d per axis (the 3-5 m bins' sd within 25%
// of it: their thousands of events hold the sd to a few per cent, the lognormal scale, the
// rounding onto cells and the spread of d inside a bin to about 10%); a robot going back
// to its own find undoes its bias, arriving within 2 cells of it in rms (only the recorded
// cell's rounding is left), while one recruited to another's misses by about the two
// robots' biases together (rms above 0.1 d); off, nothing is drawn (the determinism hash).
TEST(RobotBias, AReturnUndoesTheRobotsOwnBiasAndARecruitDoesNot) {
  std::vector<ConfigOverride> o;
  for (const char* set : {"errors.robot_bias.scale_sd=0.12", "errors.robot_bias.heading_sd_deg=6.875"}) {
    o.push_back(ConfigOverride::Parse(set));
  }
  const WorldSpec w = LoadWorldFile(std::string(FORMICA_SOURCE_DIR) + "/worlds/iant-grid.yaml", o, formica::testing::TestRegistry());
  ASSERT_TRUE(w.errors.robot_bias.on());
  EXPECT_NEAR(w.errors.robot_bias.heading_sd_rad, 0.12, 1e-3);
  const Genome g{{0.005, 0.005, 0.002, 0.4, 0.15, 0.8, 0.5, 1.5, 0.0005}};
  std::vector<EvaluationResult> results;
  for (std::size_t i = 0; i < 20; ++i) results.push_back(Evaluate(w, g, SeedsForReplicate(11, i)));
  auto pooled = [&](const std::string& name, int bin, const std::string& what) {
    double sum = 0;
    for (const EvaluationResult& r : results) sum += r.metric(name + "_bin" + std::to_string(bin) + "_" + what);
    return sum;
  };
  for (int bin : {3, 4}) {
    SCOPED_TRACE("bin " + std::to_string(bin));
    const double n = pooled("localisation_error", bin, "n"), d = pooled("localisation_error", bin, "sum_d_m") / n;
    ASSERT_GT(n, 500);
    for (const char* axis : {"x", "y"}) {
      const double m = pooled("localisation_error", bin, std::string("sum_") + axis + "_m") / n;
      const double sd = std::sqrt(pooled("localisation_error", bin, std::string("sq_") + axis + "_m2") / n - m * m);
      EXPECT_NEAR(sd, 0.12 * d, 0.25 * 0.12 * d) << axis;
    }
    auto rms = [&](const char* name) {
      const double k = pooled(name, bin, "n");
      EXPECT_GT(k, 50) << name;
      return std::sqrt((pooled(name, bin, "sq_x_m2") + pooled(name, bin, "sq_y_m2")) / k);
    };
    EXPECT_LT(rms("return_error"), 2 * 0.08);
    EXPECT_GT(rms("recruit_error"), 0.1 * d);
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
