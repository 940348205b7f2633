// The physics world: driving, odometry, footprint detection, carrying, whole
// evaluations, determinism, noise streams, failures and world-file errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>

#include "core/params.h"
#include "ga/evaluator.h"
#include <btBulletDynamicsCommon.h>

#include "physics/frames.h"
#include "physics/physics_engine.h"
#include "physics/physics_sim.h"
#include "tests/test_worlds.h"

namespace formica::physics {
namespace {

using formica::testing::Script;
using formica::testing::ScriptedPlugin;
using formica::testing::TestRegistry;

const std::string kWorld = std::string(FORMICA_SOURCE_DIR) + "/worlds/paper-physics.yaml";

// Every noise source off (the emergent errors of the bodies remain).
const std::vector<std::string> kNoiseOff = {
    "sensing.encoder.slip_sigma=0", "sensing.encoder.ticks_per_rev=0", "sensing.compass.sigma_deg=0",
    "sensing.compass.bias_sigma_deg=0", "sensing.range.sigma_m=0"};

WorldSpec LoadPhysicsWorld(const std::vector<std::string>& sets, Registry& registry = TestRegistry()) {
  std::vector<ConfigOverride> o;
  for (const std::string& s : sets) o.push_back(ConfigOverride::Parse(s));
  return LoadWorldFile(kWorld, o, registry);
}

std::vector<std::string> Concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

Genome ExampleGenome(const WorldSpec& w) {
  return LoadGenomeFile(std::string(FORMICA_SOURCE_DIR) + "/worlds/params/example.yaml",
                        w.controller->parameters(), w.controller_id);
}

// A physics world driven by a test's script.
struct ScriptedPhysics {
  Script script;
  Registry registry = BuiltinRegistry();
  WorldSpec world;
  explicit ScriptedPhysics(int robots, const std::vector<std::string>& sets = kNoiseOff) {
    registry.Add(std::make_unique<ScriptedPlugin>(&script));
    world = LoadPhysicsWorld(Concat({"robots.controller=test.scripted", "robots.count=" + std::to_string(robots)}, sets),
                             registry);
  }
  std::unique_ptr<PhysicsSim> Sim(const std::vector<Vec2>& tags = {}, std::uint64_t seed = 1) {
    std::vector<Vec2> at = tags;
    if (at.empty()) at.push_back(Vec2(4.5, 4.5));  // one tag out of the way
    return std::make_unique<PhysicsSim>(world, Genome{}, EvaluationSeeds{seed, seed + 1}, Layout{}, at);
  }
};

Vec2 Xy(const Eigen::Isometry3d& X) { return Vec2(X.translation().x(), X.translation().y()); }

// The robot models the behaviour tests run in (issue 16): the reference (hinged wheels
// on the floor's box at 60 Hz), the plane floor (physics.robot_floor), the fast
// configuration (surface wheels on the plane at 30 Hz; physics.wheels) and its 20 Hz
// variant (contact error reduction 0.8: with 0.2 robots meeting at 20 Hz ride up).
struct BodyConfig {
  std::string name;
  std::vector<std::string> sets;
};
const std::vector<BodyConfig> kBodyConfigs = {
    {"reference", {"physics.wheels=hinged", "physics.robot_floor=box", "physics.time_step_s=0.016666666666666666"}},
    {"plane", {"physics.wheels=hinged", "physics.robot_floor=plane", "physics.time_step_s=0.016666666666666666"}},
    {"surface30", {"physics.wheels=surface", "physics.robot_floor=plane", "physics.time_step_s=0.03333333333333333"}},
    {"surface20",
     {"physics.wheels=surface", "physics.robot_floor=plane", "physics.time_step_s=0.05", "physics.contact_erp=0.8"}},
};
class Bodies : public ::testing::TestWithParam<BodyConfig> {
 protected:
  std::vector<std::string> NoiseOff() const { return Concat(kNoiseOff, GetParam().sets); }
};
std::string BodyConfigName(const ::testing::TestParamInfo<BodyConfig>& info) { return info.param.name; }

TEST_P(Bodies, PhysicsDrive_EqualWheelSpeedsDriveStraightAndOdometryAgrees) {
  ScriptedPhysics p(1, NoiseOff());
  auto sim = p.Sim();
  sim->Place(0, -3.0, -1.0, 0.3);
  sim->Script(0, 5.0, 5.0);  // 5 rad/s * 0.04 m = 0.2 m/s
  for (int k = 0; k < 60; ++k) sim->Step();  // 6 s
  const Eigen::Isometry3d X = sim->RootPose(0);
  const Vec2 moved = Xy(X) - Vec2(-3.0, -1.0);
  // Straight: the heading has not changed and the path lies along it. Tolerances:
  // the cylinder wheels' contact points jitter, which wobbles the heading by a few
  // hundredths of a radian (seen: 0.28-0.34 over such runs), so 0.05 rad and 2.5% of
  // the distance sideways.
  EXPECT_NEAR(Yaw(X), 0.3, 0.05);
  const Vec2 along(std::cos(0.3), std::sin(0.3));
  EXPECT_NEAR(moved.x() * along.y() - moved.y() * along.x(), 0.0, 0.025 * moved.norm());
  // Forward, at about the commanded speed: less while the motors spin up, a little
  // more where the wheels' contact lies below their centres (seen: +1.3%).
  EXPECT_GT(moved.dot(along), 0.9 * 6 * 0.2);
  EXPECT_LT(moved.dot(along), 1.03 * 6 * 0.2);
  // Noise off: odometry agrees with the ground truth within 1% of the distance
  // (what remains is wheel slip and the caster's drag, both emergent).
  EXPECT_LT((sim->estimate(0).p_W - Xy(X)).norm(), 0.01 * moved.norm());
}

TEST_P(Bodies, PhysicsDrive_UnequalWheelSpeedsTurnTowardTheSlowerWheel) {
  ScriptedPhysics p(1, NoiseOff());
  auto sim = p.Sim();
  sim->Place(0, 0.0, -2.0, 0.0);
  sim->Script(0, 2.0, 5.0);  // right wheel faster: turns left (counter-clockwise)
  for (int k = 0; k < 10; ++k) sim->Step();
  EXPECT_GT(Yaw(sim->RootPose(0)), 0.2);
}

TEST_P(Bodies, PhysicsDrive_ARobotToldToReachAPointGetsThere) {
  ScriptedPhysics p(1, NoiseOff());
  bool arrived = false;
  p.script.arrived = [&](int, const Observation&) { arrived = true; };
  p.script.search_step = [](int, const Observation&) { return SearchAction{true, false, 0}; };
  auto sim = p.Sim();
  sim->Place(0, -1.0, -1.0, 2.5);  // facing away from the goal
  const Vec2 goal(2.0, 1.5);
  sim->SendTo(0, goal);
  Vec2 at(0, 0);
  for (int k = 0; k < 400 && !arrived; ++k) {
    sim->Step();
    at = Xy(sim->RootPose(0));
  }
  ASSERT_TRUE(arrived) << "not arrived after 40 s";
  // Arrival is declared within half a cell of the goal by the estimate; with noise
  // off the estimate is within 1% of the 4.3 m driven, plus one control period of motion.
  EXPECT_LT((at - goal).norm(), 0.5 * 10.0 / 90 + 0.05 + 0.05);
}

// Tests that a wheel slips where the floor cannot take its push: a robot driven into
// the fence for 3 s stops there (its front, 0.1 m ahead of its root, reaches the fence
// after 0.15 m) while its wheels turn on, so the odometry runs ahead of the truth
// (seen: the encoders count 0.35 m of the commanded 0.6 with hinged wheels, whose motors
// stall against the floor's friction, 0.6 m with surface wheels); it stays upright.
TEST_P(Bodies, PhysicsDrive_WheelsDrivenIntoTheFenceSlipAndTheOdometryRunsAhead) {
  ScriptedPhysics p(1, NoiseOff());
  auto sim = p.Sim();
  sim->Place(0, 4.75, 0.0, 0.0);  // facing the fence at x = 5 m
  sim->Script(0, 5.0, 5.0);       // 0.2 m/s
  for (int k = 0; k < 30; ++k) sim->Step();
  ASSERT_TRUE(sim->Result().ok) << sim->Result().failure;
  const double moved = sim->RootPose(0).translation().x() - 4.75;
  const double counted = sim->estimate(0).p_W.x() - 4.75;
  EXPECT_LT(moved, 0.2);    // held by the fence
  EXPECT_GT(counted - moved, 0.15);  // the wheels turned on, slipping
  EXPECT_GT(sim->RootPose(0).linear()(2, 2), 0.95);  // not reared up or flipped
}

// Tests a turn alone (move = false) in the physics world: the robot turns in place by
// the controller's angle, its observed heading follows the turns, no search step is
// counted, and the team is told the edge margin (the robot's radius plus 0.05 m).
TEST_P(Bodies, PhysicsSearch_ATurnAloneTurnsInPlaceAndTheHeadingIsObserved) {
  ScriptedPhysics p(1, NoiseOff());
  std::vector<double> headings, yaws;
  double margin = -1;
  p.script.made = [&](const TeamContext& c) { margin = c.search_edge_margin_m; };
  PhysicsSim* at = nullptr;
  p.script.search_step = [&](int, const Observation& o) {
    headings.push_back(o.heading_est_rad);
    yaws.push_back(at->estimate(0).yaw);
    SearchAction a;
    a.turn = true;
    a.turn_rad = std::numbers::pi / 2;
    a.move = false;
    return a;
  };
  auto sim = p.Sim();
  at = sim.get();
  EXPECT_GT(margin, 0.05);
  EXPECT_LT(margin, 0.5);
  sim->Place(0, -1.0, -1.0, 0.0);
  sim->SendTo(0, Vec2(-1.0, -1.0));  // arrive at once and search there
  const Vec2 start = Xy(sim->RootPose(0));
  for (int k = 0; k < 300; ++k) sim->Step();  // 30 s
  ASSERT_GE(headings.size(), 5u);
  for (std::size_t k = 1; k < headings.size(); ++k) {
    EXPECT_NEAR(WrapAngle(headings[k] - headings[k - 1]), std::numbers::pi / 2, 1e-9) << k;
    // Each turn was done before the next decision: within the executive's 0.05 rad plus
    // the coast after it stops the wheels (over seeds 1-12 at most 0.087 rad with hinged
    // wheels on either floor, 0.035 with surface wheels).
    EXPECT_LT(std::fabs(WrapAngle(yaws[k] - headings[k])), 0.1) << k;
  }
  EXPECT_LT((Xy(sim->RootPose(0)) - start).norm(), 0.5 * 10.0 / 90);  // no step of a cell (0.11 m) taken
  EXPECT_EQ(sim->Result().metric("search_steps"), 0);
}

// Tests the view docs/plugins.md states for controller authors: in the paper's world
// the footprint is about 0.24 m across and 0.18 m along, centred 0.24 m ahead.
TEST(PhysicsFootprint, TheViewIsAboutTwoCellsAcross) {
  ScriptedPhysics p(1);
  auto sim = p.Sim();
  sim->Place(0, 0.0, 0.0, 0.0);  // facing +x
  const std::vector<Vec2> corners = sim->Footprint(0);
  ASSERT_EQ(corners.size(), 4u);
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const Vec2& c : corners) {
    x0 = std::min(x0, c.x()), x1 = std::max(x1, c.x());
    y0 = std::min(y0, c.y()), y1 = std::max(y1, c.y());
  }
  EXPECT_NEAR(y1 - y0, 0.24, 0.01);
  EXPECT_NEAR(x1 - x0, 0.18, 0.01);
  EXPECT_NEAR(0.5 * (x0 + x1), 0.24, 0.01);
}

TEST(PhysicsFootprint, ATagInsideTheFootprintIsSeenAndOneOutsideIsNot) {
  ScriptedPhysics p(1);
  // Robot at the origin facing +x: the camera is cx = 0.24 m ahead, 0.20 m up, looking down;
  // its footprint is 2 h tan(31 deg) = 0.240 m across and 0.180 m along (4:3 image).
  const double cx = 0.24;
  const double hw = 0.20 * std::tan(31.0 * std::numbers::pi / 180), hl = hw * 120 / 160;
  std::vector<Vec2> tags = {{cx, 0.0},            // centre: in
                            {cx + hl - 0.01, 0},  // near the far edge: in
                            {cx + hl + 0.01, 0},  // beyond it: out
                            {cx, hw - 0.01},      // near the left edge: in
                            {cx, -hw - 0.01},     // beyond the right edge: out
                            {-0.10, 0.0}};        // behind the robot: out
  auto sim = p.Sim(tags);
  sim->Place(0, 0.0, 0.0, 0.0);
  const std::vector<Vec2> q = sim->Footprint(0);
  ASSERT_EQ(q.size(), 4u);
  EXPECT_EQ(sim->TagsInFootprint(0), (std::vector<int>{0, 1, 3}));
  // Turned a quarter: the footprint turns with the robot.
  sim->Place(0, -0.10, -cx, std::numbers::pi / 2);
  EXPECT_EQ(sim->TagsInFootprint(0), (std::vector<int>{5}));  // (-0.10, 0) is now cx ahead
}

TEST(PhysicsFootprint, TheMeasuredDetectionMissRateRecoversTheFootprintsMissRate) {
  // 300 tags 0.4 m apart; the robot's camera is put over each in turn, then over bare
  // floor: 300 passes through the view, each missed with probability 0.3.
  ScriptedPhysics p(1, Concat(kNoiseOff, {"sensing.footprint.miss_rate=0.3"}));
  std::vector<Vec2> tags;
  for (int a = 0; a < 20; ++a) {
    for (int b = 0; b < 15; ++b) tags.emplace_back(-3.8 + 0.4 * a, -3.0 + 0.4 * b);
  }
  auto sim = p.Sim(tags, 9);
  for (const Vec2& t : tags) {
    sim->Place(0, t.x() - 0.24, t.y(), 0.0);  // the camera 0.24 m ahead of the axle
    sim->Sightings(0);
    sim->Place(0, t.x() - 0.24, t.y() + 0.2, 0.0);  // between tags: the pass ends
    sim->Sightings(0);
  }
  const EvaluationResult r = sim->Result();
  const double passes = r.metric("tag_passes"), seen = r.metric("tag_detections");
  EXPECT_EQ(passes, 300);
  // Binomial: sd = sqrt(0.3 * 0.7 / 300) = 0.026; 3 sd.
  EXPECT_NEAR(1 - seen / passes, 0.3, 0.08);
}

TEST_P(Bodies, PhysicsCarry_ACarriedTagMovesWithTheRobotAndLiesInTheNestAfterRelease) {
  ScriptedPhysics p(1, NoiseOff());
  auto sim = p.Sim({Vec2(-1.85, 0.0)});
  sim->Place(0, -2.0, 0.0, 0.0);  // carry point 0.15 ahead: over the tag
  sim->Attach(0, 0);
  sim->Script(0, 5.0, 5.0);
  for (int k = 0; k < 30; ++k) sim->Step();
  const btRigidBody* tag = sim->tags()[0].body;
  const Eigen::Vector3d carry = sim->CarryPose(0).translation();
  const btVector3 t = tag->getCenterOfMassPosition();
  EXPECT_GT(t.x(), -1.85 + 0.5);  // it travelled
  EXPECT_LT((Eigen::Vector3d(t.x(), t.y(), t.z()) - carry).norm(), 0.01);
  // Drive into the nest and let go: the tag falls and lies flat inside the disc.
  const Vec2 nest = sim->nest_W();
  sim->Place(0, nest.x() - 0.15, nest.y(), 0.0);
  sim->Script(0, 0.0, 0.0);
  sim->Step();
  ASSERT_TRUE(sim->InNest(0));
  sim->Release(0);
  for (int k = 0; k < 30; ++k) sim->Step();
  const btVector3 rest = tag->getCenterOfMassPosition();
  EXPECT_TRUE(sim->tags()[0].delivered);
  EXPECT_LT((Vec2(rest.x(), rest.y()) - nest).norm(), 0.25);
  EXPECT_NEAR(rest.z(), 0.0025, 0.001);  // lying flat on the floor
}

TEST_P(Bodies, PhysicsEvaluation_AShortEvaluationCollectsResources) {
  const WorldSpec w = LoadPhysicsWorld(Concat({"evaluation.duration_s=300"}, GetParam().sets));
  PhysicsSim sim(w, ExampleGenome(w), EvaluationSeeds{11, 12});
  sim.Run();
  const EvaluationResult r = sim.Result();
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_GT(r.collected, 0);
  EXPECT_GE(r.metric("pickups"), r.collected);
  EXPECT_GT(r.metric("search_steps"), 0);
  EXPECT_GT(r.metric("tag_passes"), 0);
  // Every robot's control periods are accounted to one mode: 6 robots x 300 s.
  double in_modes = 0;
  for (const char* m : {"travelling", "searching", "returning", "approaching", "counting"}) {
    EXPECT_GE(r.metric(std::string("robot_s_") + m), 0) << m;
    in_modes += r.metric(std::string("robot_s_") + m);
  }
  EXPECT_NEAR(in_modes, 6 * 300.0, 1e-9);
  EXPECT_GT(r.metric("robot_s_counting"), 0);  // a full turn after each of its pickups
  // Every delivered tag lies in the nest.
  int delivered = 0;
  for (const PhysicsTag& t : sim.tags()) {
    if (!t.delivered) continue;
    ++delivered;
    const btVector3 p = t.body->getCenterOfMassPosition();
    EXPECT_LT((Vec2(p.x(), p.y()) - sim.nest_W()).norm(), 0.25 + 0.05);
  }
  EXPECT_EQ(delivered, r.collected);
}

std::vector<EvaluationResult> RunBatch(const WorldSpec& w, int threads) {
  std::vector<ga::EvaluationTask> tasks;
  for (std::uint64_t k = 0; k < 4; ++k) tasks.push_back({0, SeedsForReplicate(5, k)});
  ga::ThreadEvaluator ev(threads);
  return ev.EvaluateAll(w, {ExampleGenome(w)}, tasks);
}

void ExpectIdentical(const std::vector<EvaluationResult>& a, const std::vector<EvaluationResult>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].collected, b[k].collected);
    EXPECT_EQ(a[k].ok, b[k].ok);
    ASSERT_EQ(a[k].metrics.size(), b[k].metrics.size());
    for (std::size_t m = 0; m < a[k].metrics.size(); ++m) {
      // Bit-identical, not merely close.
      EXPECT_EQ(std::memcmp(&a[k].metrics[m].value, &b[k].metrics[m].value, sizeof(double)), 0)
          << a[k].metrics[m].name;
    }
  }
}

TEST_P(Bodies, PhysicsEvaluation_TheSameSeedGivesAnIdenticalEvaluationTwiceAndOnAnyThreadCount) {
  const WorldSpec w = LoadPhysicsWorld(Concat({"evaluation.duration_s=60"}, GetParam().sets));
  const auto one = RunBatch(w, 1);
  ExpectIdentical(one, RunBatch(w, 1));
  ExpectIdentical(one, RunBatch(w, 2));
  // And different seeds give different runs.
  bool differ = false;
  for (std::size_t k = 1; k < one.size(); ++k) differ |= one[k].metric("search_steps") != one[0].metric("search_steps");
  EXPECT_TRUE(differ);
}

// Drives a scripted robot straight for 3 s and returns its estimate and readings.
struct NoiseProbe {
  Vec2 p_est;
  double yaw_est;
  std::array<double, 3> range;
  std::vector<int> detected;
  Vec2 target;
};
NoiseProbe Probe(const std::vector<std::string>& sets, std::uint64_t seed) {
  ScriptedPhysics p(2, Concat(kNoiseOff, sets));
  // 20 tags under robot 0's camera, for the detector's miss draws.
  std::vector<Vec2> tags;
  for (int a = 0; a < 5; ++a) {
    for (int b = 0; b < 4; ++b) tags.emplace_back(-2.06 + 0.03 * a, 1.91 + 0.06 * b);
  }
  auto sim = p.Sim(tags, seed);
  sim->Place(0, -2.24, 2.0, 0.0);  // its camera (0.24 m ahead) over the tags
  sim->Place(1, -1.8, 2.0, std::numbers::pi);  // facing robot 0, 0.3 m away: in range
  NoiseProbe out;
  out.detected = sim->Detect(0);
  out.range = sim->RangeReadings(1);
  sim->SendTo(1, Vec2(3, 3), TripKind::kPheromone);
  out.target = sim->executive(1).travel.target_W;
  sim->Script(0, 5.0, 5.0);
  sim->Script(1, 0.0, 0.0);
  for (int k = 0; k < 30; ++k) sim->Step();
  out.p_est = sim->estimate(0).p_W;
  out.yaw_est = sim->estimate(0).yaw;
  return out;
}

TEST(PhysicsNoise, EveryNoiseSourceChangesWithTheSeedAndOnlyThen) {
  const NoiseProbe off1 = Probe({}, 1), off2 = Probe({}, 2);
  // All off: the seed changes nothing of these.
  EXPECT_EQ(off1.p_est, off2.p_est);
  EXPECT_EQ(off1.range, off2.range);
  EXPECT_EQ(off1.detected, off2.detected);
  EXPECT_EQ(off1.target, off2.target);
  EXPECT_EQ(off1.detected.size(), 20u);
  struct Case {
    std::string set;
    std::function<bool(const NoiseProbe&, const NoiseProbe&)> same;
  };
  const std::vector<Case> cases = {
      {"sensing.encoder.slip_sigma=0.05", [](const NoiseProbe& a, const NoiseProbe& b) { return a.p_est == b.p_est; }},
      {"sensing.compass.sigma_deg=3", [](const NoiseProbe& a, const NoiseProbe& b) { return a.yaw_est == b.yaw_est; }},
      {"sensing.compass.bias_sigma_deg=3", [](const NoiseProbe& a, const NoiseProbe& b) { return a.yaw_est == b.yaw_est; }},
      {"sensing.range.sigma_m=0.02", [](const NoiseProbe& a, const NoiseProbe& b) { return a.range == b.range; }},
      {"sensing.footprint.miss_rate=0.5", [](const NoiseProbe& a, const NoiseProbe& b) { return a.detected == b.detected; }},
      {"errors.detection_miss_rate=0.5", [](const NoiseProbe& a, const NoiseProbe& b) { return a.detected == b.detected; }},
      {"errors.positional_sigma_cells=2", [](const NoiseProbe& a, const NoiseProbe& b) { return a.target == b.target; }},
  };
  for (const Case& c : cases) {
    const NoiseProbe a = Probe({c.set}, 1), a2 = Probe({c.set}, 1), b = Probe({c.set}, 2);
    EXPECT_TRUE(c.same(a, a2)) << c.set << ": the same seed must repeat";
    EXPECT_FALSE(c.same(a, b)) << c.set << ": a different seed must change it";
    EXPECT_FALSE(c.same(a, off1)) << c.set << ": the source must have an effect";
  }
}

// Tests that a robot stands level on its wheels and caster, at rest, driving and turning
// in place (each phase's first second left out: the motors spin up): its root stays
// within 5 mm of the height at which its wheels touch the floor and it tilts less than
// 3 degrees. The hinged chassis hangs on its axles and its wheels sink into the floor
// (seen on the floor's box at 60 Hz: at most 4.2 mm and 2.0 degrees, turning; the same
// on the plane); at a 30 Hz step it sagged 7-16 mm and tilted 5-8 degrees, which this
// test is there to catch.
TEST_P(Bodies, PhysicsStand_TheChassisStaysLevelAtItsHeightAtRestDrivingAndTurning) {
  ScriptedPhysics p(1, NoiseOff());
  auto sim = p.Sim();
  sim->Place(0, 0.0, -2.0, 0.0);
  const double spawn = sim->RootPose(0).translation().z();
  auto phase = [&](double left, double right, const char* what) {
    sim->Script(0, left, right);
    double low = 1e9, high = -1e9, tilt = 0;
    for (int k = 0; k < 40; ++k) {
      sim->Step();
      if (k < 10) continue;
      const Eigen::Isometry3d X = sim->RootPose(0);
      low = std::min(low, X.translation().z());
      high = std::max(high, X.translation().z());
      tilt = std::max(tilt, std::acos(std::min(1.0, X.linear()(2, 2))));
    }
    EXPECT_GT(low, spawn - 0.005) << what;
    EXPECT_LT(high, spawn + 0.005) << what;
    EXPECT_LT(tilt, 3.0 * std::numbers::pi / 180) << what;
  };
  phase(0, 0, "at rest");
  phase(5, 5, "driving at search speed");
  phase(-5, 5, "turning in place");
  phase(0, 0, "at rest again");
}

INSTANTIATE_TEST_SUITE_P(Physics, Bodies, ::testing::ValuesIn(kBodyConfigs), BodyConfigName);

TEST(PhysicsFailure, ARobotLeavingTheArenaFailsTheEvaluationWithAReason) {
  ScriptedPhysics p(1);
  auto sim = p.Sim();
  sim->Place(0, 5.7, 0.0, 0.0);  // beyond the fence
  sim->Script(0, 0.0, 0.0);
  sim->Run();
  const EvaluationResult r = sim->Result();
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("robot 0"), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("left the arena"), std::string::npos) << r.failure;
  EXPECT_LT(sim->time_s(), 1.0);  // stopped at once, not run to the end
}

void ExpectWorldError(const std::vector<std::string>& sets, const std::string& field, const std::string& text) {
  try {
    LoadPhysicsWorld(sets);
    ADD_FAILURE() << "no error for " << sets.front();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(PhysicsWorldFile, BadValuesAreRefusedNamingTheField) {
  ExpectWorldError({"sensing.detector=camera", "sensing.camera.rate_hz=3"}, "sensing.camera.rate_hz", "must divide");
  ExpectWorldError({"sensing.camera.decimate=0.5"}, "sensing.camera.decimate", "must be >=");
  ExpectWorldError({"sensing.camera.gating=maybe"}, "sensing.camera.gating", "");
  ExpectWorldError({"robot.collection=read", "robot.old_tags=skip"}, "robot.old_tags", "unknown old_tags 'skip' (known: decode, pass_over)");
  ExpectWorldError({"robot.old_tags=pass_over"}, "robot.old_tags", "needs robot.collection: read");
  // A camera too small for the detector once decimated (it crashed apriltag) is refused.
  ExpectWorldError({"sensing.detector=camera", "sensing.camera.height=7"}, "sensing.camera.height",
                   "a 7 px height is too small for the tag detector at decimate 2: it needs at least 8 px");
  ExpectWorldError({"sensing.detector=camera", "sensing.camera.decimate=8", "sensing.camera.width=31"},
                   "sensing.camera.width", "at decimate 8: it needs at least 32 px (4 x the decimation)");
  // Settings within their ranges that cannot work together.
  ExpectWorldError({"sensing.range.avoid_distance_m=3", "sensing.range.max_m=3"}, "sensing.range.avoid_distance_m",
                   "must be below sensing.range.max_m (3 m)");
  ExpectWorldError({"sensing.range.max_m=0.2"}, "sensing.range.max_m", "must be below sensing.range.max_m (0.2 m)");
  ExpectWorldError({"sensing.encoder.ticks_per_rev=1e-300"}, "sensing.encoder.ticks_per_rev", "at least 1 per revolution");
  // A sub-section written as anything but a mapping is refused, not read as its defaults.
  ExpectWorldError({"sensing.nest_fix=light_range"}, "sensing.nest_fix", "expected a mapping of keys");
  ExpectWorldError({"robot.motor=[1, 2]"}, "robot.motor", "expected a mapping of keys");
  ExpectWorldError({"sensing.camera=[]"}, "sensing.camera", "expected a mapping of keys");
  ExpectWorldError({"physics.tag=5"}, "physics.tag", "expected a mapping of keys");
  ExpectWorldError({"sensing.compass=~"}, "sensing.compass", "expected a mapping of keys");
  ExpectWorldError({"sensing.detector=sonar"}, "sensing.detector", "unknown detector");
  ExpectWorldError({"physics.time_step_s=0.03"}, "physics.time_step_s", "whole number");
  ExpectWorldError({"physics.time_step_s=-1"}, "physics.time_step_s", "must be >");
  ExpectWorldError({"robot.model=nowhere.urdf"}, "robot.model", "does not exist");
  ExpectWorldError({"robot.travel_speed_m_s=2"}, "robot.travel_speed_m_s", "velocity limit");
  ExpectWorldError({"robot.left_wheel_joint=caster_joint"}, "robot.left_wheel_joint", "not a continuous");
  ExpectWorldError({"robot.camera_link=eye"}, "robot.camera_link", "no link 'eye'");
  ExpectWorldError({"sensing.footprint.miss_rate=1"}, "sensing.footprint.miss_rate", "< 1");
  ExpectWorldError({"physics.gravity=1"}, "physics", "gravity");
  ExpectWorldError({"physics.robot_floor=ice"}, "physics.robot_floor", "unknown robot_floor 'ice' (known: box, plane)");
  ExpectWorldError({"physics.wheels=tracks"}, "physics.wheels", "unknown wheels 'tracks' (known: hinged, surface)");
  ExpectWorldError({"physics.profile=quick"}, "physics.profile", "unknown profile 'quick' (known: reference, fast)");
  ExpectWorldError({"sensing.camera.whole_tags=true"}, "sensing.camera.whole_tags", "applies only with sensing.detector: camera");
  ExpectWorldError({"physics.profile=fast", "physics.time_step_s=0.03"}, "physics.time_step_s", "whole number");
}

// Tests that physics.profile names the simulation's defaults (reference: hinged wheels on
// the box at 60 Hz; fast: surface wheels on the plane at 30 Hz) and that a key given
// beside it overrides its value, whatever the world file says.
TEST(PhysicsWorldFile, AProfileSetsTheDefaultsAndKeysBesideItWin) {
  const auto spec = [](const std::vector<std::string>& sets) { return PhysicsDataOf(LoadPhysicsWorld(sets)).spec; };
  const PhysicsSpec ref = spec({"physics.profile=reference"});
  EXPECT_EQ(ref.profile, PhysicsProfile::kReference);
  EXPECT_EQ(ref.wheels, WheelModel::kHinged);
  EXPECT_EQ(ref.robot_floor, RobotFloor::kBox);
  EXPECT_EQ(ref.time_step_s, 1.0 / 60.0);
  const PhysicsSpec fast = spec({"physics.profile=fast"});
  EXPECT_EQ(fast.profile, PhysicsProfile::kFast);
  EXPECT_EQ(fast.wheels, WheelModel::kSurface);
  EXPECT_EQ(fast.robot_floor, RobotFloor::kPlane);
  EXPECT_EQ(fast.time_step_s, 1.0 / 30.0);
  const PhysicsSpec mixed = spec({"physics.profile=fast", "physics.wheels=hinged", "physics.time_step_s=0.05"});
  EXPECT_EQ(mixed.wheels, WheelModel::kHinged);
  EXPECT_EQ(mixed.robot_floor, RobotFloor::kPlane);
  EXPECT_EQ(mixed.time_step_s, 0.05);
}

}  // namespace
}  // namespace formica::physics
