#include "grid/grid_engine.h"

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/test_worlds.h"

namespace formica::grid {
namespace {

using formica::testing::DefaultGridWorld;
using formica::testing::ScriptedWorld;
constexpr double kPi = std::numbers::pi;

// A far-away trip target in world coordinates for cell c.
Vec2 At(const WorldSpec& w, Cell c) { return w.arena.CellToWorld(c); }
int Chebyshev(Cell a, Cell b) { return std::max(std::abs(a.x - b.x), std::abs(a.y - b.y)); }

// Tests that a robot next to its target steps onto it, and one on it stays.
TEST(KennethMoveTest, AdjacentTargetIsEntered) {
  const ArenaGeometry arena;
  Rng rng(1);
  for (Cell t : {Cell{11, 11}, Cell{9, 10}, Cell{10, 11}, Cell{9, 9}}) {
    Cell p{10, 10};
    GridSim::KennethMove(p, t, arena, rng);
    EXPECT_EQ(p, t);
  }
  Cell p{10, 10};
  GridSim::KennethMove(p, Cell{10, 10}, arena, rng);
  EXPECT_EQ(p, (Cell{10, 10}));
}

// Tests that a Kenneth move picks only neighbours that strictly reduce the
// distance, with chance proportional to the reduction: chi-square over 200,000
// moves from (40,40) toward (60,45); 4 closer neighbours ((1,-1), (1,0), (1,1),
// (0,1)), so 3 dof, whose 0.999 quantile is 16.27. The prepared table and the direct computation agree draw for draw.
TEST(KennethMoveTest, ProportionalToReduction) {
  const WorldSpec w = DefaultGridWorld();
  const Cell from{40, 40}, to{60, 45};
  const double d0 = std::hypot(20.0, 5.0);
  std::map<std::pair<int, int>, double> expected;
  double total = 0;
  for (int sx = -1; sx <= 1; ++sx) {
    for (int sy = -1; sy <= 1; ++sy) {
      const double red = d0 - std::hypot(20.0 - sx, 5.0 - sy);
      if ((sx || sy) && red > 0) {
        expected[{sx, sy}] = red;
        total += red;
      }
    }
  }
  ASSERT_EQ(expected.size(), 4u);
  Rng a(5), b(5);
  std::map<std::pair<int, int>, int> seen;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    Cell p = from, q = from;
    GridSim::KennethMove(p, to, w.arena, a, w.engine_data.get());
    GridSim::KennethMove(q, to, w.arena, b, nullptr);
    ASSERT_EQ(p, q);
    seen[{p.x - from.x, p.y - from.y}]++;
  }
  double chi2 = 0;
  for (const auto& [k, v] : seen) {
    ASSERT_TRUE(expected.count(k)) << "moved to a neighbour that is not closer: " << k.first << "," << k.second;
    const double e = n * expected[k] / total;
    chi2 += (v - e) * (v - e) / e;
  }
  EXPECT_LT(chi2, 16.27);
}

// Tests that the integer form of a Kenneth move (the prepared table's) gives the
// floating-point rule's move for every offset of a 256-cell lattice in each of the
// four quadrants, at each
// threshold, one below and one above it, at both ends of the draw's range and at
// random draws: u = U * total with U = r 2^-53, the first neighbour whose running
// sum exceeds u, the last neighbour of positive weight if u reaches the total.
TEST(KennethMoveTest, IntegerFormIsTheFloatingPointRule) {
  static constexpr int kCx[5] = {1, 0, 1, 1, -1};
  static constexpr int kCy[5] = {0, 1, 1, -1, 1};
  const auto rule = [](const double cum[5], unsigned q, std::uint64_t r) {
    const double u = static_cast<double>(r) * 0x1.0p-53 * cum[4];
    int pick = 0;
    for (int j = 0; j < 5; ++j) pick += cum[j] <= u ? 1 : 0;
    if (pick > 4) {
      pick = 0;
      for (int j = 1; j < 5; ++j) pick = cum[j] > cum[j - 1] ? j : pick;
    }
    return Cell{(q & 1u) ? -kCx[pick] : kCx[pick], (q & 2u) ? -kCy[pick] : kCy[pick]};
  };
  constexpr std::uint64_t kTop = (std::uint64_t{1} << 53) - 1;
  Rng rng(9);
  long checked = 0;
  for (int ax = 0; ax < 256; ++ax) {
    for (int ay = 0; ay < 256; ++ay) {
      if (ax <= 1 && ay <= 1) continue;
      double cum[5];
      KennethWeights(ax, ay, cum);
      const KennethEntry e = MakeKennethEntry(ax, ay);
      std::vector<std::uint64_t> rs{0, 1, kTop - 1, kTop};
      for (std::uint64_t t : e.threshold) {
        if (t > kTop) continue;
        rs.push_back(t);
        if (t > 0) rs.push_back(t - 1);
        if (t < kTop) rs.push_back(t + 1);
      }
      for (int k = 0; k < 4; ++k) rs.push_back(rng.Next() >> 11);
      for (std::uint64_t r : rs) {
        for (unsigned q = 0; q < 4; ++q) {
          ASSERT_EQ(KennethEntryMove(e, q, r), rule(cum, q, r)) << ax << "," << ay << " q " << q << " r " << r;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 65000 * 8 * 4);
}

// Tests that moves along the border stay on the grid and always get closer.
TEST(KennethMoveTest, BorderStaysOnGrid) {
  const ArenaGeometry arena;
  Rng rng(2);
  for (int i = 0; i < 2000; ++i) {
    Cell p{0, 0};
    const Cell t{0, 30};
    GridSim::KennethMove(p, t, arena, rng);
    ASSERT_TRUE(arena.InGrid(p));
    ASSERT_LT(std::hypot(t.x - p.x, t.y - p.y), 30.0);
  }
}

// Tests the start: every robot at the nest, departing, and its tick-0 action is
// one travel step toward its target, after the give-up test.
TEST(GridSimTest, StartAndFirstTravelStep) {
  ScriptedWorld sw(6);
  std::vector<long> give_up_ticks;
  sw.script.begin = [&](int, const Observation& o) {
    EXPECT_TRUE(o.at_nest);
    EXPECT_EQ(o.time_s, 0.0);
    return Trip{TripKind::kUninformed, At(sw.world, Cell{80, 45})};
  };
  sw.script.give_up_travel = [&](int, const Observation& o) {
    give_up_ticks.push_back(std::lround(SecondsToTicks(o.time_s)));
    return false;
  };
  GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, Layout{});
  for (const GridRobot& r : sim.robots()) {
    EXPECT_EQ(r.pos, (Cell{45, 45}));
    EXPECT_EQ(r.mode, Mode::kDeparting);
  }
  sim.Step();
  EXPECT_EQ(give_up_ticks, std::vector<long>(6, 0));
  for (const GridRobot& r : sim.robots()) {
    EXPECT_EQ(Chebyshev(r.pos, Cell{45, 45}), 1);
    EXPECT_EQ(r.pos.x, 46);  // the closer neighbours of an eastward target all have x = 46
  }
}

// Tests that a travel give-up starts a search where the robot stands, without moving.
TEST(GridSimTest, TravelGiveUpSearchesWithoutMoving) {
  ScriptedWorld sw(1);
  sw.script.begin = [&](int, const Observation&) { return Trip{TripKind::kUninformed, At(sw.world, Cell{80, 80})}; };
  sw.script.give_up_travel = [](int, const Observation&) { return true; };
  bool arrived = false;
  sw.script.arrived = [&](int, const Observation&) { arrived = true; };
  GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, Layout{});
  sim.Step();
  EXPECT_EQ(sim.robots()[0].mode, Mode::kSearching);
  EXPECT_EQ(sim.robots()[0].pos, (Cell{45, 45}));
  EXPECT_FALSE(arrived);
}

// Tests that a trip to the robot's own cell ends on its first tick.
TEST(GridSimTest, TripToOwnCellEndsAtOnce) {
  ScriptedWorld sw(1);
  long arrived_tick = -1;
  sw.script.arrived = [&](int, const Observation& o) { arrived_tick = std::lround(SecondsToTicks(o.time_s)); };
  GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, Layout{});
  sim.Step();
  EXPECT_EQ(arrived_tick, 0);
  EXPECT_EQ(sim.robots()[0].mode, Mode::kSearching);
}

// Tests that a searching robot acts only once every 4 ticks, moving one cell
// along its heading each time, and that travel never changes the heading.
TEST(GridSimTest, SearchActsEveryFourthTick) {
  ScriptedWorld sw(1);
  std::vector<long> ticks;
  sw.script.search_step = [&](int, const Observation& o) {
    ticks.push_back(std::lround(SecondsToTicks(o.time_s)));
    return SearchAction{};
  };
  GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, Layout{});
  GridSim::SetHeading(sim.robots()[0], 0.0);  // east
  Cell last = sim.robots()[0].pos;
  for (int t = 0; t < 41; ++t) {
    sim.Step();
    const Cell now = sim.robots()[0].pos;
    EXPECT_LE(Chebyshev(now, last), 1);
    last = now;
  }
  // last_moved starts at 0: the first search acts at tick 4, then every 4 ticks.
  EXPECT_EQ(ticks, (std::vector<long>{4, 8, 12, 16, 20, 24, 28, 32, 36, 40}));
  EXPECT_EQ(sim.robots()[0].pos, (Cell{55, 45}));
  EXPECT_EQ(sim.robots()[0].theta, 0.0);
}

// Tests that a turn changes the heading by exactly the controller's angle.
TEST(GridSimTest, TurnAddsAngle) {
  ScriptedWorld sw(1);
  sw.script.search_step = [](int, const Observation&) { return SearchAction{false, true, kPi / 2}; };
  GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, Layout{});
  GridSim::SetHeading(sim.robots()[0], 0.0);
  for (int t = 0; t < 5; ++t) sim.Step();  // one search step at tick 4: turn north, move
  EXPECT_DOUBLE_EQ(sim.robots()[0].theta, kPi / 2);
  EXPECT_EQ(sim.robots()[0].pos, (Cell{45, 46}));
}

// Tests look-ahead detection: a resource ahead of the new cell is found, one
// beside the path or on the robot's own cell never is.
TEST(GridSimTest, OnlyTheCellAheadIsChecked) {
  ScriptedWorld sw(1);
  int pickups = 0;
  sw.script.picked_up = [&](int, const Observation&, int) { ++pickups; };
  // Resources beside the eastward path and on it right under the first step.
  Layout beside;
  for (int x = 46; x < 60; ++x) {
    beside.resources.push_back(Cell{x, 46});
    beside.resources.push_back(Cell{x, 44});
  }
  beside.resources.push_back(Cell{46, 45});  // the first step lands on it; ahead is (47,45)
  GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, beside);
  GridSim::SetHeading(sim.robots()[0], 0.0);
  for (int t = 0; t < 5; ++t) sim.Step();  // one search step: onto (46,45)
  EXPECT_EQ(pickups, 0);
  EXPECT_TRUE(sim.HasResource(Cell{46, 45}));
  for (int t = 0; t < 40; ++t) sim.Step();
  EXPECT_EQ(pickups, 0);
  // Now a resource right ahead is found on the next step.
  const Cell p = sim.robots()[0].pos;
  sim.SetResource(Cell{p.x + 2, p.y}, true);
  for (int t = 0; t < 4; ++t) sim.Step();
  EXPECT_EQ(pickups, 1);
  EXPECT_FALSE(sim.HasResource(Cell{p.x + 2, p.y}));
  EXPECT_EQ(sim.robots()[0].mode, Mode::kReturning);
  EXPECT_TRUE(sim.robots()[0].carrying);
}

// Tests the neighbour count of a resource in a full 3x3 block: 8 with d_e = 0.
TEST(GridSimTest, FullBlockCountsEight) {
  ScriptedWorld sw(1);
  int counted = -1;
  sw.script.picked_up = [&](int, const Observation&, int c) { counted = c; };
  // A full block centred on (47,45): the robot's first search step lands on
  // (46,45), inside the block, and looks at the centre.
  Layout block;
  for (int x = 46; x <= 48; ++x)
    for (int y = 44; y <= 46; ++y) block.resources.push_back(Cell{x, y});
  GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, block);
  GridSim::SetHeading(sim.robots()[0], 0.0);
  for (int t = 0; t < 5; ++t) sim.Step();
  EXPECT_EQ(counted, 8);
  EXPECT_EQ(sim.robots()[0].found, (Cell{47, 45}));
}

// Tests that the miss chance is a fresh draw per look and per neighbour: with
// d_e = 0.5, the first-look detection rate over 4000 trials is within 5
// binomial standard errors (0.04) of 0.5, and a full block's mean count within
// 5 standard errors (sd of Binomial(8, 0.5) = sqrt(2) over 4000 trials) of 4.
TEST(GridSimTest, DetectionErrorIsPerLook) {
  ScriptedWorld sw(1, {"errors.detection_miss_rate=0.5"});
  int found = 0, counts = 0, trials = 4000, total = 0;
  sw.script.picked_up = [&](int, const Observation&, int c) {
    ++found;
    total += c;
    ++counts;
  };
  for (int k = 0; k < trials; ++k) {
    Layout block;
    for (int x = 46; x <= 48; ++x)
      for (int y = 44; y <= 46; ++y) block.resources.push_back(Cell{x, y});  // centre (47,45)
    GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, static_cast<std::uint64_t>(k)}, block);
    GridSim::SetHeading(sim.robots()[0], 0.0);
    for (int t = 0; t < 5; ++t) sim.Step();  // one look at (47,45)
  }
  EXPECT_NEAR(found / double(trials), 0.5, 5 * 0.5 / std::sqrt(double(trials)));
  EXPECT_NEAR(total / double(counts), 4.0, 5 * std::sqrt(2.0) / std::sqrt(double(counts)));
}

// Tests that with d_e = 1 nothing is ever found in a full evaluation.
TEST(GridSimTest, MissRateOneFindsNothing) {
  // World files take d_e in [0, 1); the engine itself is checked at exactly 1.
  WorldSpec exact = DefaultGridWorld();
  const Genome g{{0.01, 0.01, 0.001, 0.5, 0.1, 1, 1, 1, 0.01}};
  exact.errors.detection_miss_rate = 1.0;
  const EvaluationResult r = Evaluate(exact, g, EvaluationSeeds{1, 2});
  EXPECT_EQ(r.collected, 0);
  EXPECT_EQ(r.metric("pickups"), 0);
  EXPECT_GT(r.metric("detection_misses"), 0);
}

// Tests that the step offsets derived from the heading alone equal the rounded
// sums (round(x + cos θ), round(y + sin θ)) for every cell coordinate, over a
// million headings including those within 1e-12 of the ±1/2 boundaries.
TEST(GridSimTest, StepOffsetsMatchRoundedSums) {
  Rng rng(8);
  std::vector<double> thetas;
  for (int k = 0; k < 1000000; ++k) thetas.push_back(rng.Uniform(-kPi, kPi));
  for (double b : {kPi / 6, kPi / 3, 2 * kPi / 3, 5 * kPi / 6}) {
    for (double e : {-1e-12, -1e-15, 0.0, 1e-15, 1e-12, 2e-9, -2e-9}) {
      thetas.push_back(b + e);
      thetas.push_back(-b - e);
    }
  }
  for (double t : thetas) {
    GridRobot r;
    GridSim::SetHeading(r, t);
    for (int x : {0, 1, 44, 88, 89}) {
      const Cell want{static_cast<int>(std::lround(x + std::cos(t))), static_cast<int>(std::lround(x + std::sin(t)))};
      ASSERT_EQ(GridSim::Ahead(r, Cell{x, x}), want) << "theta " << t << " x " << x;
    }
  }
}

// Tests that a heading is kept in [-pi, pi] as std::remainder(theta, 2 pi) keeps it,
// bit for bit: within one turn either way (turns and redraws) and beyond it.
TEST(GridSimTest, HeadingWrapIsRemainder) {
  Rng rng(12);
  std::vector<double> thetas{kPi, -kPi, 2 * kPi, -2 * kPi, std::nextafter(kPi, 4.0), std::nextafter(-kPi, -4.0),
                             std::nextafter(2 * kPi, 0.0), std::nextafter(2 * kPi, 7.0), 3 * kPi, -7.5, 100.0};
  for (int k = 0; k < 200000; ++k) thetas.push_back(rng.Uniform(-2 * kPi, 2 * kPi));
  for (double t : thetas) {
    GridRobot r;
    GridSim::SetHeading(r, t);
    const double want = t > kPi || t < -kPi ? std::remainder(t, 2 * kPi) : t;
    ASSERT_EQ(r.theta, want) << "theta " << t;
  }
}

// Tests that an off-grid step redraws the heading until the step stays on the grid.
TEST(GridSimTest, OffGridHeadingRedrawn) {
  ScriptedWorld sw(1, {"nest.cell=[0, 45]"});
  GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, Layout{});
  GridSim::SetHeading(sim.robots()[0], kPi);  // west, off the grid
  for (int t = 0; t < 5; ++t) sim.Step();
  const GridRobot& r = sim.robots()[0];
  EXPECT_TRUE(sim.arena().InGrid(r.pos));
  EXPECT_NE(r.pos, (Cell{0, 45}));
  EXPECT_GE(std::lround(std::cos(r.theta)), 0);  // the kept heading points back into the grid
  EXPECT_EQ(sim.Result().metric("heading_redraws") > 0, true);
}

// Tests that every observation carries the robot's true heading: at the start, at
// each search step (a turn shows in the next one), and after an off-grid redraw.
TEST(GridSimTest, ObservationsCarryTheHeading) {
  ScriptedWorld sw(1, {"nest.cell=[0, 45]"});
  double begun = -10;
  std::vector<double> seen;
  sw.script.begin = [&](int, const Observation& o) {
    begun = o.heading_est_rad;
    return Trip{TripKind::kUninformed, o.p_WR_est};
  };
  sw.script.search_step = [&](int, const Observation& o) {
    seen.push_back(o.heading_est_rad);
    return SearchAction{false, seen.size() == 1, kPi / 2};
  };
  GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, Layout{});
  EXPECT_EQ(begun, sim.robots()[0].theta);
  GridSim::SetHeading(sim.robots()[0], kPi / 2);  // north
  for (int t = 0; t < 9; ++t) sim.Step();  // steps at ticks 4 and 8
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0], kPi / 2);
  EXPECT_EQ(seen[1], sim.robots()[0].theta);  // pi, less the redraw: west is off the grid
  EXPECT_NE(seen[1], kPi);
  EXPECT_GT(sim.Result().metric("heading_redraws"), 0);
}

// Tests a turn alone (move = false): the heading turns, the robot stays in its cell,
// nothing is detected, and the next step is due four ticks on, as after a move.
TEST(GridSimTest, TurnAloneStaysAndDetectsNothing) {
  ScriptedWorld sw(1);
  std::vector<long> ticks;
  std::vector<double> headings;
  sw.script.search_step = [&](int, const Observation& o) {
    ticks.push_back(std::lround(SecondsToTicks(o.time_s)));
    headings.push_back(o.heading_est_rad);
    SearchAction a;
    a.turn = true;
    a.turn_rad = kPi / 2;
    a.move = false;
    return a;
  };
  int pickups = 0;
  sw.script.picked_up = [&](int, const Observation&, int) { ++pickups; };
  // A resource on every neighbour of the nest (each would be ahead of a move).
  Layout around;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      if (dx != 0 || dy != 0) around.resources.push_back(Cell{45 + dx, 45 + dy});
    }
  }
  for (int dx = -2; dx <= 2; ++dx) {
    for (int dy = -2; dy <= 2; ++dy) {
      if (std::abs(dx) == 2 || std::abs(dy) == 2) around.resources.push_back(Cell{45 + dx, 45 + dy});
    }
  }
  GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, around);
  GridSim::SetHeading(sim.robots()[0], 0.0);
  for (int t = 0; t < 17; ++t) sim.Step();
  EXPECT_EQ(ticks, (std::vector<long>{4, 8, 12, 16}));
  ASSERT_EQ(headings.size(), 4u);
  EXPECT_DOUBLE_EQ(headings[1], kPi / 2);
  EXPECT_DOUBLE_EQ(headings[2], kPi);
  EXPECT_EQ(sim.robots()[0].pos, (Cell{45, 45}));
  EXPECT_EQ(pickups, 0);
  EXPECT_EQ(sim.Result().metric("search_steps"), 0);
}

// Tests that the team is told the grid's edge margin (0) and the world's settings.
TEST(GridSimTest, TeamContextHasEdgeMarginAndSettings) {
  ScriptedWorld sw(1);
  double margin = -1;
  std::size_t settings = 99;
  sw.script.made = [&](const TeamContext& c) {
    margin = c.search_edge_margin_m;
    settings = c.settings.Names().size();
  };
  GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, Layout{});
  EXPECT_EQ(margin, 0.0);
  EXPECT_EQ(settings, 0u);
}

// Tests the nest: a returning robot delivers, the nest logic runs in the same
// tick, and its first travel step (with the give-up test) comes on the next tick.
TEST(GridSimTest, DeliveryAndNestLogicSameTick) {
  ScriptedWorld sw(1);
  long nest_tick = -1, first_travel = -1;
  bool delivered = false;
  int phase = 0;
  sw.script.give_up_travel = [&](int, const Observation& o) {
    if (phase == 1 && first_travel < 0) first_travel = std::lround(SecondsToTicks(o.time_s));
    return false;
  };
  sw.script.at_nest = [&](int, const Observation& o, const NestVisit& v) {
    nest_tick = std::lround(SecondsToTicks(o.time_s));
    delivered = v.carrying;
    phase = 1;
    return Trip{TripKind::kUninformed, At(sw.world, Cell{45, 80})};
  };
  GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, Layout{});
  sim.Step();  // tick 0: arrives (own cell), searching
  GridRobot& r = sim.robots()[0];
  r.mode = Mode::kReturning;
  r.carrying = true;
  r.found = Cell{47, 45};
  r.pos = Cell{46, 46};
  sim.Step();  // tick 1: steps onto the nest, delivers, decides
  EXPECT_EQ(nest_tick, 1);
  EXPECT_TRUE(delivered);
  EXPECT_EQ(sim.collected(), 1);
  EXPECT_EQ(r.mode, Mode::kDeparting);
  sim.Step();
  EXPECT_EQ(first_travel, 2);
}

// Tests that a robot that gives up searching on the nest runs the nest logic on the next tick.
TEST(GridSimTest, GiveUpOnNestRunsNestNextTick) {
  ScriptedWorld sw(1);
  sw.script.search_step = [](int, const Observation&) { return SearchAction{true, false, 0}; };
  long nest_tick = -1;
  sw.script.at_nest = [&](int, const Observation& o, const NestVisit& v) {
    EXPECT_FALSE(v.carrying);
    if (nest_tick < 0) nest_tick = std::lround(SecondsToTicks(o.time_s));
    return Trip{TripKind::kUninformed, At(sw.world, Cell{45, 80})};
  };
  GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, Layout{});
  for (int t = 0; t < 6; ++t) sim.Step();  // gives up at tick 4 on the nest
  EXPECT_EQ(nest_tick, 5);
}

// Tests where positional error goes: to the found location recorded at the nest
// and to pheromone and site-fidelity targets, never to edge targets or the nest.
// With sigma = 3 cells, the perturbed offsets' sd over 3000 draws is within 10%
// of 3 (the sd's standard error is 3/sqrt(2n) = 1.3%).
TEST(GridSimTest, PositionalErrorWhereSpecSays) {
  ScriptedWorld sw(1, {"errors.positional_sigma_cells=3"});
  const Cell site{30, 60};
  TripKind next = TripKind::kUninformed;
  std::vector<Vec2> recorded;
  sw.script.at_nest = [&](int, const Observation&, const NestVisit& v) {
    if (v.carrying) recorded.push_back(v.found_W_est);
    return Trip{next, At(sw.world, site)};
  };
  GridSim sim(sw.world, Genome{}, EvaluationSeeds{1, 2}, Layout{});
  sim.Step();
  GridRobot& r = sim.robots()[0];
  std::vector<double> target_dx, found_dx;
  for (TripKind kind : {TripKind::kUninformed, TripKind::kSiteFidelity, TripKind::kPheromone}) {
    next = kind;
    target_dx.clear();
    recorded.clear();
    for (int k = 0; k < 3000; ++k) {
      r.mode = Mode::kReturning;
      r.carrying = true;
      r.found = site;
      r.pos = Cell{46, 45};
      sim.Step();
      ASSERT_EQ(sim.robots()[0].mode, Mode::kDeparting);  // reached the exact nest cell
      target_dx.push_back(r.target.x - site.x);
    }
    double ss = 0, sf = 0;
    for (double d : target_dx) ss += d * d;
    for (const Vec2& p : recorded) {
      const double d = sim.arena().WorldToCell(p).x - site.x;
      sf += d * d;
    }
    EXPECT_NEAR(std::sqrt(sf / recorded.size()), 3.0, 0.3);  // recorded find: always perturbed
    if (kind == TripKind::kUninformed) {
      EXPECT_EQ(ss, 0.0);  // edge/uninformed targets are never perturbed
    } else {
      EXPECT_NEAR(std::sqrt(ss / target_dx.size()), 3.0, 0.3);
    }
  }
}

// Tests that with sigma = 0 nothing is perturbed at all.
TEST(GridSimTest, NoErrorNoPerturbation) {
  Rng rng(1);
  const ArenaGeometry arena;
  for (int i = 0; i < 100; ++i) EXPECT_EQ(GridSim::Perturb(Cell{3, 88}, 0.0, arena, rng), (Cell{3, 88}));
  // Clipping keeps perturbed cells on the lattice.
  for (int i = 0; i < 1000; ++i) EXPECT_TRUE(arena.InGrid(GridSim::Perturb(Cell{0, 89}, 20.0, arena, rng)));
}

// Tests that the CPFA in the paper world collects resources and that an
// evaluation lasts exactly 6750 ticks.
TEST(GridSimTest, PaperWorldCollects) {
  const WorldSpec w = DefaultGridWorld();
  const Genome g{{0.005, 0.005, 0.002, 0.4, 0.15, 0.8, 0.5, 1.5, 0.0005}};
  GridSim sim(w, g, EvaluationSeeds{3, 4});
  sim.Run();
  EXPECT_EQ(sim.tick(), 6750);
  EXPECT_GT(sim.collected(), 50);
  EXPECT_LE(sim.collected(), 256);
  // Every robot-tick is accounted to one mode: 6 robots x 6750 ticks x 1800/6750 s.
  const EvaluationResult r = sim.Result();
  const double t = r.metric("robot_s_travelling"), s = r.metric("robot_s_searching"), h = r.metric("robot_s_returning");
  EXPECT_DOUBLE_EQ(t + s + h, 6 * 1800.0);
  EXPECT_GT(t, 0);
  EXPECT_GT(s, 0);
  EXPECT_GT(h, 0);
}

// Tests that Run() (travel and return run through per robot, private searches run
// ahead up to each look at a resource) gives every metric bit-identical to stepping
// tick by tick, for both genomes the benches use, with and without errors, for a
// short world that ends mid-trip, and for crowded worlds where robots search the
// same piles and take resources from under each other's looks (24 robots on four
// piles, with misses and a count after each find); also after some ticks stepped first.
TEST(GridSimTest, RunEqualsStepping) {
  const std::vector<Genome> genomes{
      Genome{{0.005, 0.005, 0.002, 0.4, 0.15, 0.8, 0.5, 1.5, 0.0005}},
      Genome{{0.10346530241165543, 0.0002947279836887816, 0.00671798509610954, 0.3850148360792536,
              0.3232787087939604, 0.5869846927911699, 0.6782914085302397, 0.5921901484342157,
              0.0054351920510036875}}};
  const std::vector<std::vector<std::string>> worlds{
      {},
      {"errors.positional_sigma_cells=2", "errors.detection_miss_rate=0.4"},
      {"evaluation.ticks=333"},
      {"robots.count=24", "layout.type=clustered", "errors.detection_miss_rate=0.5"},
      {"robots.count=24", "layout.type=clustered", "grid.count_ticks=3", "evaluation.ticks=2000"}};
  for (const auto& sets : worlds) {
    const WorldSpec w = DefaultGridWorld(sets);
    for (const Genome& g : genomes) {
      for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        GridSim run(w, g, EvaluationSeeds{seed, seed + 10});
        GridSim step(w, g, EvaluationSeeds{seed, seed + 10});
        GridSim mixed(w, g, EvaluationSeeds{seed, seed + 10});
        run.Run();
        while (step.tick() < step.ticks()) step.Step();
        for (int t = 0; t < 101; ++t) mixed.Step();
        mixed.Run();
        const EvaluationResult a = run.Result(), b = step.Result(), c = mixed.Result();
        EXPECT_EQ(run.tick(), step.tick());
        EXPECT_EQ(a.collected, b.collected);
        EXPECT_EQ(c.collected, b.collected);
        ASSERT_EQ(a.metrics.size(), b.metrics.size());
        for (std::size_t m = 0; m < a.metrics.size(); ++m) {
          EXPECT_EQ(a.metrics[m].value, b.metrics[m].value) << a.metrics[m].name << " seed " << seed;
          EXPECT_EQ(c.metrics[m].value, b.metrics[m].value) << c.metrics[m].name << " seed " << seed;
        }
      }
    }
  }
}

}  // namespace
}  // namespace formica::grid
