// The grid's clock (the world's `grid:` section, docs/model.md §2): the tick's length,
// the ticks between search steps, the ticks a find holds its robot (the iAnt's sweep);
// the lab's error profiles and neighbour tallies the grid reports; and the shipped
// iAnt grid worlds.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "grid/grid_engine.h"
#include "tests/test_worlds.h"

namespace formica::grid {
namespace {

using formica::testing::DefaultGridWorld;
using formica::testing::ScriptedWorld;
using formica::testing::TestRegistry;

// Tests that grid.tick_s sets the length of a tick: 100 s of 0.5 s ticks is 200 ticks,
// an observation at tick t says t * 0.5 s, and the search step period the controller
// is told is search_step_ticks ticks of it.
TEST(GridTiming, TheTickSetsTheClockAndTheLength) {
  ScriptedWorld sw(1, {"evaluation.duration_s=100", "grid.tick_s=0.5", "grid.search_step_ticks=3"});
  double period = 0;
  sw.script.made = [&](const TeamContext& c) { period = c.search_step_period_s; };
  std::vector<double> times;
  sw.script.search_step = [&](int, const Observation& o) {
    times.push_back(o.time_s);
    return SearchAction{};
  };
  GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, Layout{});
  EXPECT_EQ(sim.ticks(), 200);
  EXPECT_EQ(period, 1.5);
  for (int t = 0; t < 10; ++t) sim.Step();
  // last_moved starts at 0: the first search acts at tick 3, then every 3 ticks.
  EXPECT_EQ(times, (std::vector<double>{1.5, 3.0, 4.5}));
}

// Tests that with grid.search_step_ticks 1 a searching robot steps one cell every tick.
TEST(GridTiming, SearchStepsComeEverySearchStepTicks) {
  for (long every : {1L, 2L, 4L}) {
    ScriptedWorld sw(1, {"grid.search_step_ticks=" + std::to_string(every)});
    std::vector<long> ticks;
    sw.script.search_step = [&](int, const Observation& o) {
      ticks.push_back(std::lround(SecondsToTicks(o.time_s)));
      return SearchAction{};
    };
    GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, Layout{});
    GridSim::SetHeading(sim.robots()[0], 0.0);  // east
    for (int t = 0; t < 13; ++t) sim.Step();
    std::vector<long> want;
    for (long t = every; t <= 12; t += every) want.push_back(t);
    EXPECT_EQ(ticks, want) << every;
    EXPECT_EQ(sim.robots()[0].pos, (Cell{45 + static_cast<int>(want.size()), 45})) << every;
  }
}

// Tests that grid.count_ticks holds a robot where it found a resource for that many
// ticks: the find at tick 1 (search_step_ticks 1, the resource two cells east), the
// return's first move at tick 2 + count_ticks, and robot_s_counting the held time; the
// same by Run() as by Step().
TEST(GridTiming, AFindHoldsItsRobotForCountTicks) {
  for (long count : {0L, 5L}) {
    ScriptedWorld sw(1, {"grid.search_step_ticks=1", "grid.count_ticks=" + std::to_string(count),
                         "evaluation.ticks=40"});
    Layout one;
    one.resources.push_back(Cell{47, 45});
    GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, one);
    GridSim::SetHeading(sim.robots()[0], 0.0);
    sim.Step();  // tick 0: the trip to its own cell ends
    sim.Step();  // tick 1: one step east, (47, 45) ahead is found
    ASSERT_FALSE(sim.HasResource(Cell{47, 45}));
    const GridRobot& r = sim.robots()[0];
    EXPECT_EQ(r.mode, count > 0 ? Mode::kCounting : Mode::kReturning);
    for (long t = 2; t < 2 + count; ++t) {
      sim.Step();
      EXPECT_EQ(r.pos, (Cell{46, 45})) << "tick " << t;
    }
    sim.Step();  // the return's first move: one cell back to the nest
    EXPECT_EQ(r.pos, (Cell{45, 45}));
    EXPECT_EQ(sim.collected(), 1);
    const double tick = 1800.0 / 6750.0;
    EXPECT_DOUBLE_EQ(sim.Result().metric("robot_s_counting"), static_cast<double>(count) * tick);

    GridSim run(sw.world, Genome{}, EvaluationSeeds{1, 2}, one);
    GridSim::SetHeading(run.robots()[0], 0.0);
    GridSim step(sw.world, Genome{}, EvaluationSeeds{1, 2}, one);
    GridSim::SetHeading(step.robots()[0], 0.0);
    run.Run();
    while (step.tick() < step.ticks()) step.Step();
    const EvaluationResult a = run.Result(), b = step.Result();
    ASSERT_EQ(a.metrics.size(), b.metrics.size());
    for (std::size_t m = 0; m < a.metrics.size(); ++m) EXPECT_EQ(a.metrics[m].value, b.metrics[m].value) << a.metrics[m].name;
  }
}

// Tests that Run() gives every metric bit-identical to stepping in both shipped iAnt grid
// worlds (their own clock, one-tick search steps, 29 ticks of counting, the measured
// errors), for the evolved genome.
TEST(GridTiming, RunEqualsSteppingInTheIantGridWorlds) {
  const Genome g{{0.10346530241165543, 0.0002947279836887816, 0.00671798509610954, 0.3850148360792536,
                  0.3232787087939604, 0.5869846927911699, 0.6782914085302397, 0.5921901484342157,
                  0.0054351920510036875}};
  for (const char* file : {"iant-grid.yaml", "iant-grid-measured.yaml"}) {
    const WorldSpec w = LoadWorldFile(std::string(FORMICA_SOURCE_DIR) + "/worlds/" + file, {}, TestRegistry());
    EXPECT_EQ(TicksOf(w), 7335) << file;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      GridSim run(w, g, EvaluationSeeds{seed, seed + 10});
      GridSim step(w, g, EvaluationSeeds{seed, seed + 10});
      run.Run();
      while (step.tick() < step.ticks()) step.Step();
      const EvaluationResult a = run.Result(), b = step.Result();
      EXPECT_EQ(a.collected, b.collected);
      EXPECT_GT(a.metric("robot_s_counting"), 0) << file;
      ASSERT_EQ(a.metrics.size(), b.metrics.size());
      for (std::size_t m = 0; m < a.metrics.size(); ++m) {
        EXPECT_EQ(a.metrics[m].value, b.metrics[m].value) << a.metrics[m].name << " " << file << " seed " << seed;
      }
    }
  }
}

void ExpectRefused(const std::string& yaml, const std::string& where, const std::string& field,
                   const std::string& words) {
  try {
    ReadWorldSpec(ConfigNode::LoadString(yaml, "w.yaml"), TestRegistry());
    FAIL() << "no error for " << field;
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(where + ": " + field), std::string::npos) << what;
    EXPECT_NE(what.find(words), std::string::npos) << what;
  }
}

// Tests what the grid refuses of its clock, each at file:line and field: ticks out of
// range or not whole numbers, unknown keys, an evaluation that is not whole ticks of
// grid.tick_s, evaluation.ticks (the study's ticks) beside a clock of its own, a grid
// section in a physics world, and more ticks than evaluation.ticks allows.
TEST(GridTiming, BadClocksAreRefused) {
  const std::string head = "engine: grid\nevaluation: {duration_s: 100}\n";
  ExpectRefused(head + "grid:\n  tick_s: 0\n", "w.yaml:4", "grid.tick_s", ">= 0.001 and <= 3600 s");
  ExpectRefused(head + "grid:\n  tick_s: -1\n", "w.yaml:4", "grid.tick_s", ">= 0.001 and <= 3600 s");
  ExpectRefused(head + "grid:\n  search_step_ticks: 0\n", "w.yaml:4", "grid.search_step_ticks", "[1, 1000000]");
  ExpectRefused(head + "grid:\n  search_step_ticks: 1.5\n", "w.yaml:4", "grid.search_step_ticks", "integer");
  ExpectRefused(head + "grid:\n  count_ticks: -1\n", "w.yaml:4", "grid.count_ticks", "[0, 1000000]");
  ExpectRefused(head + "grid:\n  tick: 1\n", "w.yaml:4", "grid.tick", "unknown key");
  ExpectRefused(head + "grid:\n  tick_s: 0.3\n", "w.yaml:2", "evaluation.duration_s",
                "whole ticks of grid.tick_s = 0.3 s");
  ExpectRefused("engine: grid\nevaluation: {ticks: 100}\ngrid:\n  tick_s: 0.5\n", "w.yaml:2", "evaluation.ticks",
                "give evaluation.duration_s");
  ExpectRefused("engine: physics\ngrid:\n  tick_s: 0.5\n", "w.yaml:2", "grid", "unknown key");
  // No more ticks than evaluation.ticks allows: 1e7 s of 1 ms ticks would be 1e10.
  ExpectRefused("engine: grid\nevaluation: {duration_s: 10000000}\ngrid:\n  tick_s: 0.001\n", "w.yaml:4", "grid.tick_s",
                "at most 37500000 ticks an evaluation; 1e+07 s of grid.tick_s = 0.001 s is 1e+10 ticks");
  // The study's tick given explicitly beside evaluation.ticks is the same clock.
  const WorldSpec same = ReadWorldSpec(
      ConfigNode::LoadString("engine: grid\nevaluation: {ticks: 100}\ngrid: {tick_s: 0.26666666666666666}\n", "w.yaml"),
      TestRegistry());
  EXPECT_EQ(TicksOf(same), 100);
}

// Tests the lab's terms a grid reports: in an error-free world every profile bin's sd
// is 0 and every neighbour present is counted; with the lab's lines injected the sd of
// the 2-3 and 3-4 m bins is within 10% of the line at the bin's mean distance with the
// rounding to cells added (sqrt(sd^2 + cell^2 / 12); thousands of events per bin give the
// sd a standard error near 1%, the fence clips a little of the 3-4 m bin), and the share
// of neighbours counted is within 0.02 of 1 - errors.neighbour_miss_rate.
TEST(GridTiming, TheProfilesRecordTheInjectedError) {
  const Genome g{{0.10346530241165543, 0.0002947279836887816, 0.00671798509610954, 0.3850148360792536,
                  0.3232787087939604, 0.5869846927911699, 0.6782914085302397, 0.5921901484342157,
                  0.0054351920510036875}};
  auto pooled = [&](const WorldSpec& w, const std::string& profile, int bin, double& n, double& sd_x, double& sd_y,
                    double& d, double& counted) {
    double sx = 0, sy = 0, qx = 0, qy = 0, sum_d = 0, nb_true = 0, nb_counted = 0;
    n = 0;
    for (std::uint64_t seed = 1; seed <= 60; ++seed) {
      GridSim sim(w, g, EvaluationSeeds{seed, seed});
      sim.Run();
      const EvaluationResult r = sim.Result();
      const std::string b = profile + "_bin" + std::to_string(bin);
      n += r.metric(b + "_n");
      sx += r.metric(b + "_sum_x_m"), sy += r.metric(b + "_sum_y_m");
      qx += r.metric(b + "_sq_x_m2"), qy += r.metric(b + "_sq_y_m2");
      sum_d += r.metric(b + "_sum_d_m");
      nb_true += r.metric("neighbours_true"), nb_counted += r.metric("neighbours_counted");
    }
    sd_x = std::sqrt(qx / n - (sx / n) * (sx / n));
    sd_y = std::sqrt(qy / n - (sy / n) * (sy / n));
    d = sum_d / n;
    counted = nb_counted / nb_true;
  };
  double n = 0, sx = 0, sy = 0, d = 0, counted = 0;
  const WorldSpec clean = LoadWorldFile(std::string(FORMICA_SOURCE_DIR) + "/worlds/iant-grid.yaml", {}, TestRegistry());
  for (const char* profile : {"localisation_error", "travel_error"}) {
    pooled(clean, profile, 3, n, sx, sy, d, counted);
    EXPECT_GT(n, 100);
    EXPECT_EQ(sx, 0.0);
    EXPECT_EQ(sy, 0.0);
    EXPECT_EQ(counted, 1.0);
  }
  const WorldSpec lab =
      LoadWorldFile(std::string(FORMICA_SOURCE_DIR) + "/worlds/iant-grid-measured.yaml", {}, TestRegistry());
  const double cell2 = 0.08 * 0.08 / 12;
  for (int bin : {2, 3}) {
    pooled(lab, "localisation_error", bin, n, sx, sy, d, counted);
    EXPECT_GT(n, 1000);
    EXPECT_GT(d, bin);
    EXPECT_LT(d, bin + 1);
    const double want_x = std::sqrt(std::pow(0.164 * d - 0.153, 2) + cell2);
    const double want_y = std::sqrt(std::pow(0.166 * d - 0.161, 2) + cell2);
    EXPECT_NEAR(sx, want_x, 0.1 * want_x) << bin;
    EXPECT_NEAR(sy, want_y, 0.1 * want_y) << bin;
    EXPECT_NEAR(counted, 0.43, 0.02);
    pooled(lab, "travel_error", bin, n, sx, sy, d, counted);
    const double tx = std::sqrt(std::pow(0.045 * d + 0.0932, 2) + cell2);
    const double ty = std::sqrt(std::pow(0.173 * d - 0.139, 2) + cell2);
    EXPECT_NEAR(sx, tx, 0.1 * tx) << bin;
    EXPECT_NEAR(sy, ty, 0.1 * ty) << bin;
  }
}

}  // namespace
}  // namespace formica::grid
