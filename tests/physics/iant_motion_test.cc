// The iAnt's motion and localisation (issue 15, docs/iant-world.md "Motion and
// localisation"): dead reckoning by time, the motor model (speed factor, imbalance,
// battery sag, tread slip in turns), the compass's deviation, resolution and the turn
// tolerance, the nest fix by the light's bearing and the ultrasonic range, the search
// step's length, each new noise source's seed, and the avoidance's two choices. Worlds: worlds/iant.yaml with a
// scripted controller, one or a few robots, seconds of simulated time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "physics/frames.h"
#include "physics/motors.h"
#include "physics/physics_sim.h"
#include "tests/test_worlds.h"

namespace formica::physics {
namespace {

using formica::testing::Script;
using formica::testing::ScriptedPlugin;

const std::string kIant = std::string(FORMICA_SOURCE_DIR) + "/worlds/iant.yaml";
constexpr double kDeg = std::numbers::pi / 180;
constexpr double kWheelRadius = 0.04;  // models/iant/iant.urdf
constexpr double kTrack = 0.21;        // models/iant/iant.urdf: wheel joints at y = +-0.105

// Every mechanism of worlds/iant.yaml off; a test turns on what it tests.
const std::vector<std::string> kAllOff = {
    "robot.motor.speed_sd=0",          "robot.motor.imbalance_sd=0",      "robot.motor.sag_per_h=0",
    "robot.motor.turn_efficiency=1",   "robot.motor.turn_sd=0",           "sensing.compass.sigma_deg=0",
    "sensing.compass.deviation1_sd_deg=0", "sensing.compass.deviation2_sd_deg=0", "sensing.compass.resolution_deg=0",
    "sensing.nest_fix.range_sigma_m=0", "sensing.nest_fix.bearing_sigma_deg=0", "sensing.range.sigma_m=0"};

std::vector<std::string> Concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

Vec2 Xy(const Eigen::Isometry3d& X) { return Vec2(X.translation().x(), X.translation().y()); }

// worlds/iant.yaml driven by a test's script.
struct ScriptedIant {
  Script script;
  Registry registry = BuiltinRegistry();
  WorldSpec world;
  explicit ScriptedIant(int robots, const std::vector<std::string>& sets = {}) {
    registry.Add(std::make_unique<ScriptedPlugin>(&script));
    std::vector<ConfigOverride> o;
    for (const std::string& s :
         Concat(Concat({"robots.controller=test.scripted", "robots.count=" + std::to_string(robots)}, kAllOff), sets)) {
      o.push_back(ConfigOverride::Parse(s));
    }
    world = LoadWorldFile(kIant, o, registry);
  }
  std::unique_ptr<PhysicsSim> Sim(std::uint64_t seed = 1) {
    return std::make_unique<PhysicsSim>(world, Genome{}, EvaluationSeeds{seed, seed + 1}, Layout{},
                                        std::vector<Vec2>{Vec2(4.5, 4.5)});  // one tag out of the way
  }
};

// The end of an arc from `p0` at heading `yaw0`: length `s`, curvature `k` (1/m).
Vec2 ArcEnd(Vec2 p0, double yaw0, double s, double k) {
  if (std::fabs(k) < 1e-12) return p0 + s * Vec2(std::cos(yaw0), std::sin(yaw0));
  const double yaw1 = yaw0 + k * s;
  return p0 + Vec2(std::sin(yaw1) - std::sin(yaw0), std::cos(yaw0) - std::cos(yaw1)) / k;
}

// Robot i's start in the drive tests: spread along y, heading +x.
Vec2 StartOf(int i) { return Vec2(-3.5, -3.0 + 1.2 * i); }

// Drives every robot straight ("full duty", the iAnt's assumed 16.3 cm/s; robot i's
// sides at (1 -+ b_i / 2) of it if `b` is given) for `periods`; returns each robot's
// true heading after every period.
std::vector<std::vector<double>> DriveStraight(PhysicsSim& sim, int periods, const std::vector<double>& b = {}) {
  const double w = 0.163 / kWheelRadius;
  std::vector<std::vector<double>> yaws(static_cast<std::size_t>(sim.robot_count()));
  for (int i = 0; i < sim.robot_count(); ++i) {
    sim.Place(i, StartOf(i).x(), StartOf(i).y(), 0.0);
    const double bi = b.empty() ? 0.0 : b[static_cast<std::size_t>(i)];
    sim.Script(i, w * (1 - 0.5 * bi), w * (1 + 0.5 * bi));
    yaws[static_cast<std::size_t>(i)].push_back(Yaw(sim.RootPose(i)));
  }
  for (int k = 0; k < periods; ++k) {
    sim.Step();
    for (int i = 0; i < sim.robot_count(); ++i) yaws[static_cast<std::size_t>(i)].push_back(Yaw(sim.RootPose(i)));
  }
  return yaws;
}

// Tests that a dead-reckoned straight drive ends where the robot's speed factor f and
// imbalance b predict. The truth: the arc of length f x D0 and curvature
// k0 + g x b / track, where D0 and k0 are what the same command drives with the motor
// model off (its spin-up, the wheels' contact and their slight curve) and g is the
// chassis's turning response to a known imbalance with the model off (the caster's drag
// and the cylinder wheels' contact make it turn less than the kinematic b / track:
// about 0.8). Tolerances: the distance from the start within 2.5% (the chassis's speed is
// not quite proportional to its wheels': the motors spin up for longer to a higher
// speed); the end within 6 cm and the heading within 0.07 rad on a 1.6 m drive, since the
// chassis's own slight curve is not repeatable from run to run (its cylinder wheels'
// contact wobbles the heading by a few hundredths of a radian: physics_test's straight
// drive) and the turning response is not quite linear in b. At this seed the worst robot
// is off by 2.1%, 4.9 cm and 0.041 rad; the speed factors alone open 5-25 cm and an
// unmodelled b = 0.05 about 0.2 rad. These are not bounds for every draw: over seeds 1-10
// the worst robots reach 3.4%, 8.3 cm and, at seed 4, 0.26 rad. The estimate: the commanded
// length (drive time at the assumed speed, no encoders) along the compass's headings
// (here the truth's), to rounding.
TEST(IantMotion, ADeadReckonedStraightDriveEndsWhereItsSpeedFactorAndImbalancePredict) {
  const int n = 6, periods = 100;  // 10 s
  const double commanded = 0.163 * periods / 10.0;
  ScriptedIant base(n);
  auto sim0 = base.Sim();
  const auto yaw0 = DriveStraight(*sim0, periods);
  const double b_known = 0.05;
  auto sim_g = base.Sim();
  const auto yaw_g = DriveStraight(*sim_g, periods, std::vector<double>(n, b_known));
  double g = 0;
  for (int i = 0; i < n; ++i) {
    g += (yaw_g[static_cast<std::size_t>(i)].back() - yaw0[static_cast<std::size_t>(i)].back()) /
         (b_known / kTrack * commanded) / n;
  }
  EXPECT_GT(g, 0.5);
  EXPECT_LT(g, 1.05);

  ScriptedIant p(n, {"robot.motor.speed_sd=0.1", "robot.motor.imbalance_sd=0.05"});
  auto sim = p.Sim();
  const auto yaws = DriveStraight(*sim, periods);
  double largest_error = 0;
  for (int i = 0; i < n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const Vec2 moved0 = Xy(sim0->RootPose(i)) - StartOf(i);
    const double d0 = moved0.norm();
    const double k0 = yaw0[u].back() / d0;
    const MotorState& m = sim->motor(i);
    const double k = k0 + g * m.imbalance / kTrack;
    const Vec2 truth = Xy(sim->RootPose(i));
    const Vec2 predicted = ArcEnd(StartOf(i), 0.0, m.speed_factor * d0, k);
    EXPECT_NEAR((truth - StartOf(i)).norm(), (predicted - StartOf(i)).norm(), 0.025 * d0) << i;
    EXPECT_LT((truth - predicted).norm(), 0.06) << "robot " << i << " f " << m.speed_factor << " b " << m.imbalance;
    EXPECT_NEAR(yaws[u].back(), k * m.speed_factor * d0, 0.07) << i;
    // Dead reckoning: each period's commanded 1.63 cm along the mean of its compass readings.
    Vec2 est = StartOf(i);
    for (int t = 0; t < periods; ++t) {
      const double mid = yaws[u][static_cast<std::size_t>(t)] +
                         0.5 * WrapAngle(yaws[u][static_cast<std::size_t>(t) + 1] - yaws[u][static_cast<std::size_t>(t)]);
      est += commanded / periods * Vec2(std::cos(mid), std::sin(mid));
    }
    EXPECT_LT((sim->estimate(i).p_W - est).norm(), 1e-6) << i;
    largest_error = std::max(largest_error, (sim->estimate(i).p_W - truth).norm());
  }
  EXPECT_GT(largest_error, 0.05);  // the speed factors open an error that the estimate does not see
}

// Tests battery sag: 600 s into the run what reaches the motors is 1 - sag x t / 1 h of
// the command (sag 0.9/h: 85%), to rounding, and the robot then covers what a robot
// without the motor model covers under that lower command (within 1%: the chassis's
// speed is not quite proportional to its wheels', as the spin-up and the contact differ).
TEST(IantMotion, BatterySagSlowsARobotLinearlyInTime) {
  const double w = 0.163 / kWheelRadius;
  auto drive = [&](const std::vector<std::string>& sets, int idle_periods, double command, double* out_ratio) {
    ScriptedIant p(1, sets);
    auto sim = p.Sim();
    sim->Place(0, -3.0, 0.0, 0.0);
    sim->Script(0, 0.0, 0.0);
    for (int k = 0; k < idle_periods; ++k) sim->Step();
    sim->Script(0, command, command);
    const Vec2 from = Xy(sim->RootPose(0));
    for (int k = 0; k < 30; ++k) sim->Step();  // 3 s
    if (out_ratio) *out_ratio = sim->motor(0).out_left / sim->motor(0).cmd_left;
    return (Xy(sim->RootPose(0)) - from).norm();
  };
  double ratio = 0;
  const double late = drive({"robot.motor.sag_per_h=0.9"}, 6000, w, &ratio);
  // The last command went out at t = 602.9 s.
  EXPECT_NEAR(ratio, 1 - 0.9 * 602.9 / 3600, 1e-12);
  const double sagged = drive({}, 0, w * (1 - 0.9 * 601.5 / 3600), nullptr);
  EXPECT_NEAR(late / sagged, 1.0, 0.01);
  EXPECT_LT(late, 0.9 * drive({}, 0, w, nullptr));  // and slower than a fresh battery
}

// Tests tread slip: a turn in place achieves turn_efficiency of what the same command
// turns with slip off (0.6: 60%, within 5% of the turn); with per-turn variation each
// new turn draws its sides afresh, so two turns differ.
TEST(IantMotion, ATurnInPlaceAchievesItsTreadsShareOfTheCommandedTurn) {
  auto turn = [](const std::vector<std::string>& sets, int turns, std::vector<double>* each) {
    ScriptedIant p(1, sets);
    auto sim = p.Sim();
    sim->Place(0, 0.0, -2.0, 0.0);
    double total = 0;
    for (int t = 0; t < turns; ++t) {
      const double before = Yaw(sim->RootPose(0));
      sim->Script(0, -2.0, 2.0);
      for (int k = 0; k < 10; ++k) sim->Step();
      sim->Script(0, 0.0, 0.0);
      for (int k = 0; k < 5; ++k) sim->Step();
      const double turned = WrapAngle(Yaw(sim->RootPose(0)) - before);
      total += turned;
      if (each) each->push_back(turned);
    }
    return total;
  };
  const double full = turn({}, 1, nullptr);
  EXPECT_GT(full, 0.6);  // kinematically 0.76 rad
  EXPECT_NEAR(turn({"robot.motor.turn_efficiency=0.6"}, 1, nullptr) / full, 0.6, 0.05 * 0.6);
  std::vector<double> each;
  turn({"robot.motor.turn_efficiency=0.6", "robot.motor.turn_sd=0.2"}, 3, &each);
  ASSERT_EQ(each.size(), 3u);
  EXPECT_GT(std::fabs(each[0] - each[1]) + std::fabs(each[1] - each[2]), 0.01);
}

// Tests that the compass reading's deviation follows its heading curve: read at 36
// headings, reading - truth is the robot's a1 sin(h + phi1) + a2 sin(2h + phi2) within
// half the 0.1 degree resolution, the curve has its one- and two-cycle terms and no
// others (the higher harmonics of the 36 readings are below the resolution), and two
// robots have different curves.
TEST(IantMotion, TheCompassDeviationFollowsItsHeadingCurve) {
  ScriptedIant p(2, {"sensing.compass.deviation1_sd_deg=2", "sensing.compass.deviation2_sd_deg=1",
                     "sensing.compass.resolution_deg=0.1"});
  auto sim = p.Sim();
  const int k_n = 36;
  std::vector<std::vector<double>> dev(2);
  for (int i = 0; i < 2; ++i) {
    for (int k = 0; k < k_n; ++k) {
      const double h = WrapAngle(2 * std::numbers::pi * k / k_n);
      sim->Place(i, -1.0 + 2.0 * i, 1.0, h);
      const double truth = Yaw(sim->RootPose(i));
      const double d = WrapAngle(sim->CompassReading(i) - truth);
      EXPECT_NEAR(d, sim->CompassDeviation(i, truth), 0.05 * kDeg + 1e-9) << i << " " << k;
      // Quantised: a whole number of tenths of a degree.
      const double tenths = WrapAngle(truth + d) / (0.1 * kDeg);
      EXPECT_NEAR(tenths, std::round(tenths), 1e-6);
      dev[static_cast<std::size_t>(i)].push_back(d);
    }
  }
  for (int i = 0; i < 2; ++i) {
    double amp[6] = {0};
    for (int m = 1; m < 6; ++m) {
      double c = 0, s = 0;
      for (int k = 0; k < k_n; ++k) {
        const double h = 2 * std::numbers::pi * k / k_n;
        c += dev[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] * std::cos(m * h);
        s += dev[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] * std::sin(m * h);
      }
      amp[m] = 2 * std::hypot(c, s) / k_n;
    }
    EXPECT_GT(amp[1] + amp[2], 0.3 * kDeg) << i;  // a deviation of the drawn size (sd 2 and 1 degrees)
    for (int m = 3; m < 6; ++m) EXPECT_LT(amp[m], 0.05 * kDeg) << i << " harmonic " << m;
  }
  EXPECT_GT(std::fabs(dev[0][3] - dev[1][3]) + std::fabs(dev[0][20] - dev[1][20]), 0.1 * kDeg);
}

// Tests that a turn in place ends when the compass reads within robot.turn_tolerance_deg
// (1 degree) of the wanted heading: at every turn's end the heading estimate (the
// compass) is within 1 degree, while the true heading is off by the compass's deviation.
TEST(IantMotion, ATurnEndsWithinTheToleranceByTheCompass) {
  ScriptedIant p(1, {"sensing.compass.deviation1_sd_deg=4", "sensing.compass.deviation2_sd_deg=2",
                     "sensing.compass.resolution_deg=0.1", "sensing.compass.sigma_deg=0.3",
                     "robot.motor.turn_efficiency=0.8", "robot.motor.turn_sd=0.1"});
  p.script.search_step = [](int, const Observation&) {
    SearchAction a;
    a.turn = true;
    a.turn_rad = 1.3;
    a.move = false;
    return a;
  };
  auto sim = p.Sim(3);
  sim->Place(0, -1.0, -1.0, 0.0);
  sim->SendTo(0, Vec2(-1.0, -1.0));  // arrive at once and search there
  int ends = 0;
  double largest_true_off = 0;
  for (int k = 0; k < 300; ++k) {
    const bool turning = sim->executive(0).mode == PhysicsMode::kSearchTurn;
    const double est_yaw = sim->estimate(0).yaw;  // what this period's decision reads
    const double true_yaw = Yaw(sim->RootPose(0));
    sim->Step();
    if (turning && sim->executive(0).mode == PhysicsMode::kSearchMove) {
      ++ends;
      const double wanted = sim->executive(0).search.heading;
      EXPECT_LE(std::fabs(WrapAngle(est_yaw - wanted)), 1.0 * kDeg + 1e-12) << "turn " << ends;
      largest_true_off = std::max(largest_true_off, std::fabs(WrapAngle(true_yaw - wanted)));
      // The true heading is off by the deviation there (and the noise, 0.3 degrees).
      EXPECT_NEAR(WrapAngle(true_yaw - wanted), -sim->CompassDeviation(0, true_yaw), 1.0 * kDeg + 1.5 * kDeg) << ends;
    }
  }
  EXPECT_GE(ends, 5);
  EXPECT_GT(largest_true_off, 1.0 * kDeg);  // ended by the compass, not the truth
}

// Tests that the nest fix by the light's bearing and the ultrasonic range puts the
// estimate within the range sensor's noise of the truth: compass and bearing exact,
// the error lies along the bearing with the range's sd (0.05 m: 400 fixes give it
// within 15%) and none across it; beyond range_max_m (3 m) the estimate is kept.
TEST(IantMotion, TheNestFixPutsTheEstimateWithinTheRangeNoiseOfTheTruth) {
  ScriptedIant p(1, {"sensing.nest_fix.range_sigma_m=0.05"});
  auto sim = p.Sim();
  const Vec2 nest = sim->nest_W();
  sim->Place(0, nest.x() + 1.2, nest.y() - 0.7, 2.0);
  const Vec2 truth = Xy(sim->RootPose(0));
  const Vec2 along = (nest - truth).normalized();
  double sum = 0, sum_sq = 0, across = 0;
  const int fixes = 400;
  for (int k = 0; k < fixes; ++k) {
    sim->SetEstimate(0, truth + Vec2(0.6, -0.4), sim->CompassReading(0));
    sim->FixAtNest(0);
    const Vec2 e = sim->estimate(0).p_W - truth;
    const double a = e.dot(along);
    sum += a;
    sum_sq += a * a;
    across = std::max(across, std::fabs(e.x() * along.y() - e.y() * along.x()));
  }
  const double mean = sum / fixes, sd = std::sqrt(sum_sq / fixes - mean * mean);
  EXPECT_NEAR(sd, 0.05, 0.15 * 0.05);
  EXPECT_LT(std::fabs(mean), 4 * 0.05 / std::sqrt(fixes));
  EXPECT_LT(across, 1e-9);
  // Out of the ultrasound's range: no echo, the estimate is kept.
  sim->Place(0, nest.x() + 2.5, nest.y() + 2.0, 0.0);  // 3.2 m
  sim->SetEstimate(0, Vec2(1.0, 2.0), 0.0);
  sim->FixAtNest(0);
  EXPECT_EQ(sim->estimate(0).p_W, Vec2(1.0, 2.0));
}

// Tests robot.search_step_m and dead reckoning's step: a search step is 8.15 cm by the
// estimate (5 periods of the assumed 16.3 cm/s), the controller is told its period
// (0.5 s), and the travelled distance the executive counts is the commanded one.
TEST(IantMotion, SearchStepsAreTheirLengthByDriveTime) {
  ScriptedIant p(1, {"robot.motor.speed_sd=0.2"});
  double period = 0;
  std::vector<Vec2> at;
  p.script.made = [&](const TeamContext& c) { period = c.search_step_period_s; };
  p.script.search_step = [&](int, const Observation& o) {
    at.push_back(o.p_WR_est);
    return SearchAction{false, false, 0, true};
  };
  auto sim = p.Sim(5);
  EXPECT_NEAR(period, 0.5, 1e-12);
  sim->Place(0, -1.0, -1.0, 0.0);
  sim->SendTo(0, Vec2(-1.0, -1.0));
  for (int k = 0; k < 60; ++k) sim->Step();
  ASSERT_GE(at.size(), 8u);
  for (std::size_t k = 2; k < at.size(); ++k) EXPECT_NEAR((at[k] - at[k - 1]).norm(), 0.0815, 1e-4) << k;  // 6 periods: 0.0978
}

// Drives robot 0 straight, then turns it in place, and fixes robot 1 at the nest.
struct Probe {
  Vec2 p_true, p_est;
  double yaw_true = 0, yaw_est = 0;
  Vec2 fix;
  bool operator==(const Probe& o) const {
    return p_true == o.p_true && p_est == o.p_est && yaw_true == o.yaw_true && yaw_est == o.yaw_est && fix == o.fix;
  }
};
Probe RunProbe(const std::vector<std::string>& sets, std::uint64_t seed) {
  ScriptedIant p(2, sets);
  auto sim = p.Sim(seed);
  sim->Place(0, -3.0, -3.0, 0.5);
  const Vec2 nest = sim->nest_W();
  sim->Place(1, nest.x() + 1.0, nest.y() + 0.5, 1.0);
  sim->Script(0, 4.0, 4.0);
  sim->Script(1, 0.0, 0.0);
  for (int k = 0; k < 15; ++k) sim->Step();
  sim->Script(0, -3.0, 3.0);
  for (int k = 0; k < 8; ++k) sim->Step();
  sim->Script(0, 3.0, -3.0);
  for (int k = 0; k < 8; ++k) sim->Step();
  Probe out;
  out.p_true = Xy(sim->RootPose(0));
  out.yaw_true = Yaw(sim->RootPose(0));
  out.p_est = sim->estimate(0).p_W;
  out.yaw_est = sim->estimate(0).yaw;
  sim->FixAtNest(1);
  out.fix = sim->estimate(1).p_W;
  return out;
}

// Tests that each new noise source follows its seed: on alone, the same seed gives the
// same run, another seed another, and the source changes the run.
TEST(IantMotion, EachNewNoiseSourceFollowsItsSeed) {
  const Probe off1 = RunProbe({}, 1), off2 = RunProbe({}, 2);
  EXPECT_TRUE(off1 == off2);  // everything off: the seed changes nothing here
  for (const char* set :
       {"robot.motor.speed_sd=0.05", "robot.motor.imbalance_sd=0.05", "robot.motor.turn_sd=0.2",
        "sensing.compass.deviation1_sd_deg=2", "sensing.compass.deviation2_sd_deg=2",
        "sensing.nest_fix.range_sigma_m=0.02", "sensing.nest_fix.bearing_sigma_deg=2"}) {
    const std::vector<std::string> sets = {set, "robot.motor.turn_efficiency=0.8"};
    const Probe a = RunProbe(sets, 1), a2 = RunProbe(sets, 1), b = RunProbe(sets, 2);
    EXPECT_TRUE(a == a2) << set << ": the same seed must repeat";
    EXPECT_FALSE(a == b) << set << ": another seed must change it";
    EXPECT_FALSE(a == RunProbe({"robot.motor.turn_efficiency=0.8"}, 1)) << set << ": the source must have an effect";
  }
}

// Tests robot.obstacles_past_goal: a target 0.2 m inside the fence lies within the
// avoidance distance (0.45 m) of it. Turning from every obstacle (avoid, the default),
// the robot never gets there in 40 s; ignoring one farther than the goal, it arrives
// in the time the 1.8 m take at 16.3 cm/s (11 s) and a little more.
TEST(IantAvoidance, ATargetNearTheFenceIsReachedOnlyIfObstaclesPastTheGoalAreIgnored) {
  for (const bool ignore : {false, true}) {
    ScriptedIant p(1, {std::string("robot.obstacles_past_goal=") + (ignore ? "ignore" : "avoid")});
    double arrived_s = -1;
    p.script.arrived = [&](int, const Observation& o) {
      if (arrived_s < 0) arrived_s = o.time_s;
    };
    p.script.search_step = [&](int, const Observation&) { return SearchAction{false, false, 0, false}; };
    auto sim = p.Sim();
    sim->Place(0, 3.0, 0.3, 0.0);
    sim->SendTo(0, Vec2(4.8, 0.3));
    for (int k = 0; k < 400 && arrived_s < 0; ++k) sim->Step();
    if (ignore) {
      EXPECT_GT(arrived_s, 0) << "the robot must reach the target";
      EXPECT_LT(arrived_s, 15.0);
      EXPECT_NEAR(Xy(sim->RootPose(0)).x(), 4.8, 0.06);
    } else {
      EXPECT_LT(arrived_s, 0) << "turning from the fence, the robot must not reach a target inside its avoidance distance";
      EXPECT_GT(sim->metrics().avoid_periods, 20);
    }
  }
}

// Tests robot.search_after_avoid: robot 0 searches straight towards robot 1, parked
// 1.2 m ahead. Resuming (the default), every step after the avoidance turns is still
// along +x, so it keeps coming back to avoid; adopting, the search goes on along the
// heading the turn left (at least 30 degrees off +x: the range's side rays at +-30
// degrees must clear 0.45 m), and it avoids for far fewer periods. On the reference
// physics profile: on the fast one the resuming robot slides past the parked one after
// fewer returns (12 avoid periods against 28; the adopting one 5 against 6), a matter of
// the two chassis' contact, not of the choice tested here.
TEST(IantAvoidance, ASearchAdoptsTheHeadingAnAvoidanceTurnLeftOnlyWhenAskedTo) {
  long avoided[2] = {0, 0};
  for (const bool adopt : {false, true}) {
    ScriptedIant p(2, {std::string("robot.search_after_avoid=") + (adopt ? "adopt" : "resume"), "physics.profile=reference"});
    std::vector<double> headings;
    bool first = true;
    p.script.search_step = [&](int i, const Observation& o) {
      if (i != 0) return SearchAction{false, false, 0, false};
      if (first) {  // face +x, then step straight on
        first = false;
        return SearchAction{false, true, -o.heading_est_rad, true};
      }
      headings.push_back(o.heading_est_rad);
      return SearchAction{false, false, 0, true};
    };
    auto sim = p.Sim();
    sim->Place(0, -1.0, 1.0, 0.0);
    sim->Place(1, 0.2, 1.0, 0.0);
    sim->Script(1, 0.0, 0.0);
    sim->SendTo(0, Vec2(-1.0, 1.0));
    for (int k = 0; k < 300; ++k) sim->Step();
    ASSERT_GT(headings.size(), 10u);
    double off_max = 0;
    for (double h : headings) off_max = std::max(off_max, std::fabs(WrapAngle(h)));
    if (adopt) {
      EXPECT_GT(off_max, 30 * kDeg) << "the search must go on along the heading the avoidance left";
    } else {
      EXPECT_LT(off_max, 1e-9) << "resuming, the search heading must stay +x";
    }
    avoided[adopt ? 1 : 0] = sim->metrics().avoid_periods;
  }
  EXPECT_GT(avoided[0], 0);
  EXPECT_GT(avoided[1], 0);
  EXPECT_LT(avoided[1] * 3, avoided[0]);
}

}  // namespace
}  // namespace formica::physics
