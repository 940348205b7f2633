// Collection as the iAnt did it (issue 15): reading a tag where it lies (robot.collection:
// read), the neighbour count as a sweep of stops (robot.sweep), the drop point
// (robot.drop_radius_m), and the lab's error profiles pooled into `emergent`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include <btBulletDynamicsCommon.h>

#include "app/emergent.h"
#include "core/params.h"
#include "physics/frames.h"
#include "physics/metrics.h"
#include "physics/physics_sim.h"
#include "tests/test_worlds.h"

namespace formica::physics {
namespace {

using formica::testing::Script;
using formica::testing::ScriptedPlugin;

const std::string kWorld = std::string(FORMICA_SOURCE_DIR) + "/worlds/paper-physics.yaml";
constexpr double kDeg = std::numbers::pi / 180.0;

// Every noise source off (the emergent errors of the bodies remain).
const std::vector<std::string> kNoiseOff = {
    "sensing.encoder.slip_sigma=0", "sensing.encoder.ticks_per_rev=0", "sensing.compass.sigma_deg=0",
    "sensing.compass.bias_sigma_deg=0", "sensing.range.sigma_m=0"};

// A physics world driven by a test's script, with the given overrides on top of kNoiseOff.
struct ScriptedPhysics {
  Script script;
  Registry registry = BuiltinRegistry();
  WorldSpec world;
  ScriptedPhysics(int robots, const std::vector<std::string>& sets) {
    registry.Add(std::make_unique<ScriptedPlugin>(&script));
    std::vector<ConfigOverride> o;
    for (const std::string& s : kNoiseOff) o.push_back(ConfigOverride::Parse(s));
    o.push_back(ConfigOverride::Parse("robots.controller=test.scripted"));
    o.push_back(ConfigOverride::Parse("robots.count=" + std::to_string(robots)));
    for (const std::string& s : sets) o.push_back(ConfigOverride::Parse(s));
    world = LoadWorldFile(kWorld, o, registry);
  }
  std::unique_ptr<PhysicsSim> Sim(const std::vector<Vec2>& tags) {
    return std::make_unique<PhysicsSim>(world, Genome{}, EvaluationSeeds{1, 2}, Layout{}, tags);
  }
};

Vec2 Xy(const Eigen::Isometry3d& X) { return Vec2(X.translation().x(), X.translation().y()); }
Vec2 BodyXy(const PhysicsTag& t) {
  const btVector3 o = t.body->getCenterOfMassPosition();
  return Vec2(o.x(), o.y());
}

// Where a robot stands so that its down camera (0.24 m ahead of its root) looks at `tag`
// while it faces +x.
Vec2 BehindTag(const Vec2& tag) { return tag - Vec2(0.24, 0); }

// Tests that a read tag is counted once, at the read, stays where it lies (never
// attached, never dynamic) through the neighbour count and the report at the nest, and
// that a second robot reading it again ("old") counts nothing and goes on searching.
TEST(ReadCollection, ATagIsCountedOnceAndNeverMoves) {
  ScriptedPhysics p(2, {"robot.collection=read"});
  std::vector<int> picked(2, 0), carrying_visits(2, 0);
  p.script.picked_up = [&](int i, const Observation&, int) { ++picked[static_cast<std::size_t>(i)]; };
  p.script.at_nest = [&](int i, const Observation& o, const NestVisit& v) {
    if (v.carrying) ++carrying_visits[static_cast<std::size_t>(i)];
    return Trip{TripKind::kUninformed, o.p_WR_est};
  };
  const Vec2 tag(-2.0, 2.0);
  auto sim = p.Sim({tag, Vec2(4.5, 4.5)});
  const Vec2 at = BehindTag(tag);
  sim->Place(0, at.x(), at.y(), 0.0);
  sim->Place(1, 3.0, -3.0, 0.0);
  sim->Script(1, 0.0, 0.0);  // robot 1 waits
  auto unmoved = [&] {
    const PhysicsTag& t = sim->tags()[0];
    EXPECT_TRUE(t.available);
    EXPECT_FALSE(t.carried);
    EXPECT_FALSE(t.dynamic);
    EXPECT_EQ(t.p_W, tag);
    EXPECT_LT((BodyXy(t) - tag).norm(), 1e-12);
  };
  for (int k = 0; k < 10 && sim->collected() == 0; ++k) sim->Step();
  ASSERT_EQ(sim->collected(), 1);
  EXPECT_TRUE(sim->tags()[0].read);
  EXPECT_FALSE(sim->tags()[1].read);
  EXPECT_EQ(sim->executive(0).mode, PhysicsMode::kCounting);
  unmoved();
  // The count, the return and the report: still one, still there.
  for (int k = 0; k < 1200 && carrying_visits[0] == 0; ++k) sim->Step();
  ASSERT_EQ(carrying_visits[0], 1) << "robot 0 never reported its find";
  EXPECT_EQ(picked[0], 1);
  EXPECT_EQ(sim->collected(), 1);
  unmoved();
  // Robot 1 over the same tag: its detector reports it, it is "old", nothing happens.
  sim->Place(1, at.x(), at.y(), 0.0);
  const std::vector<int> seen = sim->Detect(1);
  ASSERT_NE(std::find(seen.begin(), seen.end(), 0), seen.end()) << "robot 1 does not see the tag";
  sim->SendTo(1, sim->estimate(1).p_W);  // arrives at once and searches from there
  for (int k = 0; k < 50; ++k) {
    sim->Step();
    EXPECT_NE(sim->executive(1).mode, PhysicsMode::kCounting);
  }
  EXPECT_EQ(picked[1], 0);
  EXPECT_EQ(sim->collected(), 1);
  const EvaluationResult r = sim->Result();
  EXPECT_EQ(r.collected, 1);
  EXPECT_EQ(r.metric("pickups"), 1);  // a read is the pickup of read collection
  unmoved();
}

// Tests that the neighbour count as a sweep turns 36 times by 10 degrees, stopping and
// looking at each stop, 360 degrees in all, and counts the tags in view at the stops, the
// read tag left out. Tolerance: each look's true heading within 0.12 rad of the start
// plus k x 10 degrees (the turn tolerance of 0.05 rad, and up to 0.06 rad the robot was
// measured to coast in the period after its stop command; stops do not add up, each
// aims at its own heading), and the turn of that stop period below 0.08 rad.
TEST(Sweep, TheNeighbourCountTurns36StopsOf10Degrees) {
  ScriptedPhysics p(1, {"robot.collection=read", "robot.sweep.steps=36", "robot.sweep.step_deg=10"});
  int counted = -1;
  p.script.picked_up = [&](int, const Observation&, int c) { counted = c; };
  const Vec2 tag(-2.0, 2.0);
  const Vec2 at = BehindTag(tag);
  // Three neighbours as far from the robot as its camera's view, at 90, 180 and 270
  // degrees; one tag never in view.
  std::vector<Vec2> tags = {tag, at + Vec2(0, 0.24), at + Vec2(-0.24, 0), at + Vec2(0, -0.24), at + Vec2(0, 1.5)};
  auto sim = p.Sim(tags);
  sim->Place(0, at.x(), at.y(), 0.0);
  // The sweep begins in the period of the read, from the heading at its start.
  double start = Yaw(sim->RootPose(0));
  for (int k = 0; k < 10 && sim->executive(0).mode != PhysicsMode::kCounting; ++k) {
    start = Yaw(sim->RootPose(0));
    sim->Step();
  }
  ASSERT_EQ(sim->executive(0).mode, PhysicsMode::kCounting);
  // The true heading turned since the sweep began, at each look (a period that starts
  // stopped looks before it commands anything), and how far it turned in the period
  // before each look (the stop).
  double last = Yaw(sim->RootPose(0)), turned = WrapAngle(last - start), before = 0;
  int stops = 0;
  std::vector<double> stop_yaw, stop_drift;
  while (sim->executive(0).mode == PhysicsMode::kCounting && sim->time_s() < 120) {
    const bool looks = sim->executive(0).count.sweep_stopped;
    const double at_look = turned;
    const double prev = before;
    sim->Step();
    const double y = Yaw(sim->RootPose(0));
    before = WrapAngle(y - last);
    turned += before;
    last = y;
    if (sim->executive(0).count.sweep_stops > stops || sim->executive(0).mode != PhysicsMode::kCounting) {
      ASSERT_TRUE(looks);
      stops = sim->executive(0).count.sweep_stops;
      stop_yaw.push_back(at_look);
      stop_drift.push_back(prev);
    }
  }
  ASSERT_NE(sim->executive(0).mode, PhysicsMode::kCounting) << "the sweep did not end";
  EXPECT_EQ(sim->executive(0).count.sweep_stops, 36);
  ASSERT_EQ(stop_yaw.size(), 36u);
  for (std::size_t k = 0; k < stop_yaw.size(); ++k) {
    EXPECT_NEAR(stop_yaw[k], static_cast<double>(k + 1) * 10 * kDeg, 0.12) << "stop " << k + 1;
    EXPECT_LT(std::fabs(stop_drift[k]), 0.08) << "stop " << k + 1 << " did not stop";
  }
  EXPECT_NEAR(stop_yaw.back(), 2 * std::numbers::pi, 0.12);
  EXPECT_EQ(counted, 3);
  const EvaluationResult r = sim->Result();
  EXPECT_EQ(r.metric("neighbours_true"), 3);
  EXPECT_EQ(r.metric("neighbours_counted"), 3);
  EXPECT_GT(r.metric("count_tag_passes"), 0);
}

// Tests that a gripped tag's neighbour count is the same sweep (grip and sweep combine).
TEST(Sweep, AGrippedTagIsCountedWithTheSweepToo) {
  ScriptedPhysics p(1, {"robot.sweep.steps=36", "robot.sweep.step_deg=10"});
  int picked = 0;
  p.script.picked_up = [&](int, const Observation&, int) { ++picked; };
  const Vec2 tag(-2.0, 2.0);
  const Vec2 at = BehindTag(tag);
  auto sim = p.Sim({tag});
  sim->Place(0, at.x(), at.y(), 0.0);
  for (int k = 0; k < 600 && picked == 0; ++k) sim->Step();
  ASSERT_EQ(picked, 1);
  EXPECT_TRUE(sim->tags()[0].carried);
  EXPECT_FALSE(sim->tags()[0].read);
  EXPECT_EQ(sim->executive(0).count.sweep_stops, 36);
}

// Tests that a read world with a sweep and a drop point gives the same bits for the same
// seeds (it adds no random stream) and differs for others.
TEST(ReadCollection, TheSameSeedsGiveTheSameEvaluation) {
  std::vector<ConfigOverride> o;
  for (const char* s : {"robot.collection=read", "robot.sweep.steps=36", "robot.drop_radius_m=0.68",
                        "evaluation.duration_s=60", "robots.count=3"}) {
    o.push_back(ConfigOverride::Parse(s));
  }
  Registry registry = BuiltinRegistry();
  const WorldSpec w = LoadWorldFile(kWorld, o, registry);
  const Genome g = LoadGenomeFile(std::string(FORMICA_SOURCE_DIR) + "/worlds/params/paper-evolved.yaml",
                                  w.controller->parameters(), w.controller_id);
  auto run = [&](std::uint64_t seed) {
    PhysicsSim sim(w, g, EvaluationSeeds{seed, seed + 1});
    sim.Run();
    return sim.Result();
  };
  const EvaluationResult a = run(3), b = run(3), c = run(4);
  ASSERT_TRUE(a.ok) << a.failure;
  EXPECT_GT(a.collected, 0);
  ASSERT_EQ(a.metrics.size(), b.metrics.size());
  for (std::size_t k = 0; k < a.metrics.size(); ++k) {
    EXPECT_EQ(std::memcmp(&a.metrics[k].value, &b.metrics[k].value, sizeof(double)), 0) << a.metrics[k].name;
  }
  EXPECT_NE(a.metric("search_steps"), c.metric("search_steps"));
}

// Tests that without robot.sweep the count is today's one continuous turn (no stops).
TEST(Sweep, WithoutASweepTheCountIsOneContinuousTurn) {
  ScriptedPhysics p(1, {"robot.collection=read"});
  const Vec2 tag(-2.0, 2.0);
  const Vec2 at = BehindTag(tag);
  auto sim = p.Sim({tag});
  sim->Place(0, at.x(), at.y(), 0.0);
  int counting = 0;
  for (int k = 0; k < 200; ++k) {
    sim->Step();
    counting += sim->executive(0).mode == PhysicsMode::kCounting;
  }
  EXPECT_GT(counting, 0);
  EXPECT_EQ(sim->executive(0).count.sweep_stops, 0);
}

// Tests that with a drop point a returning robot reports robot.drop_radius_m from the
// nest centre (within half a cell beyond it, the arrival tolerance, and 5 cm short of
// it for the last control period's drive) on its line to the nest, and never enters the nest.
TEST(DropPoint, TheRobotReportsAtTheDropPointOnItsLineToTheNest) {
  ScriptedPhysics p(1, {"robot.collection=read", "robot.drop_radius_m=0.68"});
  std::unique_ptr<PhysicsSim> sim;
  std::vector<Vec2> reports;
  bool at_nest_flag = false;
  p.script.at_nest = [&](int, const Observation& o, const NestVisit& v) {
    reports.push_back(Xy(sim->RootPose(0)));
    at_nest_flag = o.at_nest;
    EXPECT_TRUE(v.carrying);
    return Trip{TripKind::kUninformed, Vec2(-2.0, -2.0)};
  };
  const Vec2 tag(-2.0, 2.0);
  const Vec2 at = BehindTag(tag);
  sim = p.Sim({tag});
  sim->Place(0, at.x(), at.y(), 0.0);
  bool entered = false;
  for (int k = 0; k < 1500 && reports.empty(); ++k) {
    sim->Step();
    entered |= sim->InNest(0);
  }
  ASSERT_EQ(reports.size(), 1u) << "no report";
  EXPECT_FALSE(entered);
  EXPECT_TRUE(at_nest_flag);
  const Vec2 nest = sim->nest_W();
  const double d = (reports[0] - nest).norm();
  const double half_cell = 0.5 * 10.0 / 90;
  EXPECT_GE(d, 0.68 - 0.05);
  EXPECT_LE(d, 0.68 + half_cell + 0.01);
  // On the line from the nest to where the robot came from (the read), within 10 degrees.
  const Vec2 from = at - nest, to = reports[0] - nest;
  EXPECT_LT(std::fabs(WrapAngle(std::atan2(to.y(), to.x()) - std::atan2(from.y(), from.x()))), 10 * kDeg);
}

// Tests that a robot already inside the drop radius reports where it is.
TEST(DropPoint, ARobotInsideTheDropRadiusReportsAtOnce) {
  ScriptedPhysics p(1, {"robot.collection=read", "robot.drop_radius_m=2"});
  std::unique_ptr<PhysicsSim> sim;
  int reports = 0;
  p.script.begin = [&](int, const Observation& o) {
    (void)o;
    return Trip{TripKind::kUninformed, Vec2(1.0, 0.0)};
  };
  p.script.search_step = [&](int, const Observation&) {
    SearchAction a;
    a.give_up = true;
    return a;
  };
  p.script.at_nest = [&](int, const Observation&, const NestVisit& v) {
    ++reports;
    EXPECT_FALSE(v.carrying);
    return Trip{TripKind::kUninformed, Vec2(1.0, 0.0)};
  };
  sim = p.Sim({Vec2(4.5, 4.5)});
  sim->Place(0, 1.0, 0.0, 0.0);
  // Period 1: the trip out arrives at once and the search gives up; period 2: the report.
  sim->Step();
  EXPECT_EQ(reports, 0);
  sim->Step();
  EXPECT_EQ(reports, 1);
  EXPECT_LT((Xy(sim->RootPose(0)) - Vec2(1.0, 0.0)).norm(), 0.01);
}

// Sums a profile's events over its bins.
double ProfileEvents(const EvaluationResult& r, const std::string& name) {
  double n = 0;
  for (int k = 0; r.metrics.Find(name + "_bin" + std::to_string(k) + "_n"); ++k) n += r.metric(name + "_bin" + std::to_string(k) + "_n");
  return n;
}

// Tests that an informed trip's arrival is measured from the true place of the find its
// target was recorded for: robot 0 reads a tag, reports it and goes back by site fidelity
// (a return error: its own find), robot 1 is sent to the same recorded place by pheromone
// (a recruit error), and a trip to a place no delivery recorded is in neither. Each error is
// the robot's true position at its arrival minus the tag, in the tag's distance bin.
TEST(ReturnAndRecruitError, EachArrivalIsMeasuredFromItsTargetsTrueFind) {
  ScriptedPhysics p(2, {"robot.collection=read"});
  std::unique_ptr<PhysicsSim> sim;
  Vec2 est(0, 0);
  bool reported = false;
  std::vector<Vec2> arrivals[2];
  p.script.at_nest = [&](int i, const Observation& o, const NestVisit& v) {
    if (i == 0 && v.carrying) {
      est = v.found_W_est;
      reported = true;
      return Trip{TripKind::kSiteFidelity, v.found_W_est};
    }
    return Trip{TripKind::kUninformed, o.p_WR_est};
  };
  p.script.arrived = [&](int i, const Observation&) {
    if (reported) arrivals[i].push_back(Xy(sim->RootPose(i)));  // not the first trip's
  };
  p.script.search_step = [&](int, const Observation&) {
    SearchAction a;
    a.move = !reported;  // search for the tag, then stay where each trip ends
    return a;
  };
  const Vec2 tag(-2.0, 2.0);
  sim = p.Sim({tag, Vec2(4.5, 4.5)});
  const Vec2 at = BehindTag(tag);
  sim->Place(0, at.x(), at.y(), 0.0);
  sim->Place(1, 3.0, -3.0, 0.0);
  sim->Script(1, 0.0, 0.0);  // robot 1 waits
  for (int k = 0; k < 2000 && arrivals[0].empty(); ++k) sim->Step();
  ASSERT_TRUE(reported) << "robot 0 never reported its find";
  ASSERT_EQ(arrivals[0].size(), 1u) << "robot 0 never arrived back";
  // Robot 1: first to a place no delivery recorded, then by pheromone to robot 0's find.
  arrivals[1].clear();
  sim->Place(0, 4.0, 4.0, 0.0);  // out of robot 1's way, and held there
  sim->Script(0, 0.0, 0.0);
  sim->SendTo(1, Vec2(2.0, -2.0), TripKind::kSiteFidelity);
  for (int k = 0; k < 2000 && arrivals[1].empty(); ++k) sim->Step();
  ASSERT_EQ(arrivals[1].size(), 1u);
  sim->SendTo(1, est, TripKind::kPheromone);
  for (int k = 0; k < 3000 && arrivals[1].size() < 2; ++k) sim->Step();
  ASSERT_EQ(arrivals[1].size(), 2u) << "robot 1 never arrived at the find";

  const EvaluationResult r = sim->Result();
  EXPECT_EQ(ProfileEvents(r, "travel_error"), 3.0);
  const std::string bin = "_bin" + std::to_string(static_cast<int>(std::floor((tag - sim->nest_W()).norm())));
  for (const auto& [name, arrival] : {std::pair{"return_error", arrivals[0][0]}, std::pair{"recruit_error", arrivals[1][1]}}) {
    SCOPED_TRACE(name);
    const std::string b = std::string(name) + bin;
    EXPECT_EQ(ProfileEvents(r, name), 1.0);
    EXPECT_EQ(r.metric(b + "_n"), 1.0);
    EXPECT_NEAR(r.metric(b + "_sum_x_m"), arrival.x() - tag.x(), 1e-12);
    EXPECT_NEAR(r.metric(b + "_sum_y_m"), arrival.y() - tag.y(), 1e-12);
    EXPECT_NEAR(r.metric(b + "_sum_d_m"), (tag - sim->nest_W()).norm(), 1e-12);
  }
  // And emergent pools them, with the rms of the error's length.
  const nlohmann::json e = app::EmergentErrors({r});
  const nlohmann::json& ret = e["return_error"][static_cast<std::size_t>(std::floor((tag - sim->nest_W()).norm()))];
  EXPECT_NEAR(ret["rms_m"].get<double>(), (arrivals[0][0] - tag).norm(), 1e-12);
  EXPECT_TRUE(e["recruit_error"][0]["rms_m"].is_null());  // an empty bin
}

// Tests the bins that cover an arena from its nest: the farthest corner's distance, rounded up.
TEST(ErrorProfile, BinsCoverTheArenaFromTheNest) {
  EXPECT_EQ(ProfileBins(10.0, Vec2(0, 0)), 8);          // 7.07 m
  EXPECT_EQ(ProfileBins(10.0, Vec2(0.5 / 9, 0.5 / 9)), 8);  // 7.15 m: the paper worlds
  EXPECT_EQ(ProfileBins(2.0, Vec2(0, 0)), 2);
  EXPECT_EQ(ProfileBins(10.0, Vec2(4, 4)), 13);         // 12.73 m
}

// Hand-made tallies of an evaluation as its metric list (List, the controller's, the profiles).
EvaluationResult ResultOf(const PhysicsMetrics& m, bool ok = true) {
  EvaluationResult r;
  r.ok = ok;
  r.collected = m.collected;
  Metrics metrics = m.List(10.0, 60.0);
  metrics.push_back({"cpfa_something", 1.0});
  m.AppendProfiles(metrics);
  r.metrics = metrics;
  return r;
}

double Sd(const std::vector<double>& v) {
  double mean = 0, ss = 0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

// Tests that the profiles and probabilities of `emergent` pool evaluations exactly: per
// bin and axis the mean and sd of all errors together, the tag detection probability over
// search passes only (count passes kept apart), the neighbour detection probability, a
// failed evaluation left out; and that the profiles sit after every earlier metric.
TEST(ErrorProfile, EmergentPoolsTheBinsAndProbabilitiesExactly) {
  PhysicsMetrics a, b, bad;
  for (PhysicsMetrics* m : {&a, &b, &bad}) {
    m->localisation.bins.resize(3);
    m->travel.bins.resize(3);
  }
  a.localisation.Add(0.5, Vec2(0.1, -0.2));
  a.localisation.Add(0.9, Vec2(0.3, 0.0));
  a.localisation.Add(2.5, Vec2(1.0, 1.0));
  b.localisation.Add(0.2, Vec2(-0.1, 0.2));
  b.localisation.Add(9.0, Vec2(2.0, -1.0));  // beyond the last bin: the last bin
  b.travel.Add(1.5, Vec2(0.4, 0.6));
  a.tag_passes = 10, a.tag_detections = 7, a.count_tag_passes = 4, a.count_tag_detections = 3;
  b.tag_passes = 6, b.tag_detections = 2;
  a.neighbours_true = 6, a.neighbours_counted = 3, b.neighbours_true = 4, b.neighbours_counted = 1;
  bad.localisation.Add(0.1, Vec2(100, 100));
  bad.tag_passes = 1000;
  const std::vector<EvaluationResult> results = {ResultOf(a), ResultOf(b), ResultOf(bad, false)};
  // Every existing metric keeps its place; the new ones come after the controller's.
  const Metrics plain = a.List(10.0, 60.0);
  ASSERT_GT(results[0].metrics.size(), plain.size() + 1);
  for (std::size_t k = 0; k < plain.size(); ++k) EXPECT_EQ(results[0].metrics[k].name, plain[k].name);
  EXPECT_EQ(results[0].metrics[plain.size()].name, "cpfa_something");
  EXPECT_EQ(results[0].metrics[plain.size() + 1].name, "count_tag_passes");

  const nlohmann::json e = app::EmergentErrors(results);
  const nlohmann::json& loc = e["localisation_error"];
  ASSERT_EQ(loc.size(), 3u);
  EXPECT_EQ(loc[0]["from_m"], 0.0);
  EXPECT_EQ(loc[0]["to_m"], 1.0);
  EXPECT_EQ(loc[0]["n"], 3.0);
  EXPECT_NEAR(loc[0]["mean_x_m"].get<double>(), (0.1 + 0.3 - 0.1) / 3, 1e-12);
  EXPECT_NEAR(loc[0]["mean_y_m"].get<double>(), (-0.2 + 0.0 + 0.2) / 3, 1e-12);
  EXPECT_NEAR(loc[0]["sd_x_m"].get<double>(), Sd({0.1, 0.3, -0.1}), 1e-12);
  EXPECT_NEAR(loc[0]["sd_y_m"].get<double>(), Sd({-0.2, 0.0, 0.2}), 1e-12);
  EXPECT_EQ(loc[1]["n"], 0.0);
  EXPECT_TRUE(loc[1]["mean_x_m"].is_null());
  EXPECT_TRUE(loc[1]["sd_y_m"].is_null());
  EXPECT_EQ(loc[2]["from_m"], 2.0);
  EXPECT_EQ(loc[2]["n"], 2.0);
  EXPECT_NEAR(loc[2]["mean_x_m"].get<double>(), 1.5, 1e-12);
  EXPECT_NEAR(loc[2]["sd_y_m"].get<double>(), Sd({1.0, -1.0}), 1e-12);
  const nlohmann::json& travel = e["travel_error"];
  ASSERT_EQ(travel.size(), 3u);
  EXPECT_EQ(travel[1]["n"], 1.0);
  EXPECT_NEAR(travel[1]["mean_y_m"].get<double>(), 0.6, 1e-12);
  EXPECT_TRUE(travel[1]["sd_x_m"].is_null());  // one event has no sd
  // Search passes: (7 - 3 + 2) read of (10 - 4 + 6).
  EXPECT_NEAR(e["tag_detection_probability"].get<double>(), 6.0 / 12.0, 1e-12);
  EXPECT_NEAR(e["neighbour_detection_probability"].get<double>(), 4.0 / 10.0, 1e-12);
}

// Tests that each new key's bad values are refused naming the key.
TEST(CollectionKeys, BadValuesAreRefusedNamingTheKey) {
  Registry registry = BuiltinRegistry();
  auto refused = [&](const std::vector<std::string>& sets, const std::string& field, const std::string& text) {
    std::vector<ConfigOverride> o;
    for (const std::string& s : sets) o.push_back(ConfigOverride::Parse(s));
    try {
      LoadWorldFile(kWorld, o, registry);
      ADD_FAILURE() << "no error for " << sets.back();
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  refused({"robot.collection=pick"}, "robot.collection", "unknown collection 'pick'");
  refused({"robot.sweep.steps=-1"}, "robot.sweep.steps", "must be in [0, 3600]");
  refused({"robot.sweep.steps=2.5"}, "robot.sweep.steps", "");
  refused({"robot.sweep.step_deg=0"}, "robot.sweep.step_deg", "must be > 0");
  refused({"robot.sweep.step_deg=120"}, "robot.sweep.step_deg", "<= 90");
  refused({"robot.sweep.turns=3"}, "robot.sweep", "turns");
  refused({"robot.sweep=3"}, "robot.sweep", "");
  refused({"robot.drop_radius_m=-1"}, "robot.drop_radius_m", "must be >= 0");
  refused({"robot.drop_radius_m=0.68"}, "robot.drop_radius_m", "needs robot.collection: read");
  // And the good values load.
  std::vector<ConfigOverride> o;
  for (const char* s : {"robot.collection=read", "robot.sweep.steps=36", "robot.sweep.step_deg=10", "robot.drop_radius_m=0.68"}) {
    o.push_back(ConfigOverride::Parse(s));
  }
  EXPECT_NO_THROW(LoadWorldFile(kWorld, o, registry));
}

}  // namespace
}  // namespace formica::physics
