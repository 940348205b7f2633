// One physics evaluation: its rooms, made in order, and the phases of each control
// period (see physics_sim.h).
#include "physics/physics_sim.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "physics/frames.h"
#include "physics/motors.h"
#include "physics/sensors/camera_detector.h"
#include "physics/sensors/compass.h"
#include "physics/sensors/footprint.h"
#include "physics/sensors/footprint_detector.h"
#include "physics/sensors/nest_fix.h"
#include "physics/sensors/range_sensor.h"
#include "physics/sensors/wheel_encoders.h"

namespace formica::physics {

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

PhysicsSim::PhysicsSim(const WorldSpec& world, const Genome& genome, const EvaluationSeeds& seeds)
    : PhysicsSim(world, genome, seeds, [&] {
        Rng layout_rng(seeds.layout);
        return DrawLayout(world, layout_rng);
      }()) {}

PhysicsSim::PhysicsSim(const WorldSpec& world, const Genome& genome, const EvaluationSeeds& seeds,
                       const Layout& layout, const std::vector<Vec2>& tags_at)
    : world_(world), data_(PhysicsDataOf(world)), spec_(data_.spec), plan_(data_.plan) {
  steps_per_period_ = static_cast<int>(std::lround(1.0 / (spec_.control_rate_hz * spec_.time_step_s)));
  periods_ = std::lround(world.duration_s * spec_.control_rate_hz);
  const int n = world.robots;
  const std::uint64_t seed = seeds.behaviour;

  // The Bullet world: tags at the layout's cells (or the given points), robots round the nest.
  std::vector<Vec2> points = tags_at;
  if (points.empty()) {
    for (const Cell& c : layout.resources) points.push_back(world.arena.CellToWorld(c));
  }
  const std::vector<StartPose> starts = StartPoses(world.arena.CellToWorld(world.arena.nest), spec_.nest_radius_m, plan_.radius_m, n);
  physics_ = std::make_unique<PhysicsWorld>(world, spec_, plan_, points, starts, metrics_);
  motors_ = std::make_unique<Motors>(spec_, plan_, *physics_, seed, n);

  // The sensors.
  view_ = std::make_unique<FootprintGeometry>(world, spec_, *physics_);
  ResourceDetector* detector = nullptr;
  if (spec_.detector == Detector::kCamera) {
    camera_ = std::make_unique<CameraDetector>(spec_, plan_, *data_.scene, *physics_, *view_, seed, metrics_);
    detector = camera_.get();
  } else {
    footprint_ = MakeFootprintDetector(spec_, *physics_);
    detector = footprint_.get();
  }
  sensing_ = std::make_unique<TagSensing>(world, *physics_, *view_, *detector, seed, n, metrics_);
  encoders_ = std::make_unique<WheelEncoders>(spec_, plan_, *physics_, seed, n);
  compass_ = std::make_unique<Compass>(spec_, *physics_, seed, n);
  nest_fix_ = std::make_unique<NestFix>(spec_, *physics_, seed, n);
  localiser_ = MakeLocaliser(spec_, *physics_, *compass_, *nest_fix_, n);
  for (int i = 0; i < n; ++i) {
    const StartPose& s = starts[static_cast<std::size_t>(i)];
    localiser_->Reset(i, Vec2(s.x, s.y), s.yaw);
  }
  range_ = std::make_unique<RangeSensor>(spec_, plan_, *physics_, seed, n);

  // The controller and the executive that carries out its intents.
  TeamContext ctx;
  ctx.robots = world.robots;
  ctx.arena = world.arena;
  ctx.search_step_period_s = Executive::SearchStepM(world, spec_) / spec_.search_speed_m_s;
  ctx.seed = DeriveSeed(seed, StreamTag::kController);
  ctx.search_edge_margin_m = Executive::EdgeMarginM(plan_);
  ctx.settings = world.settings;
  team_ = world.controller->MakeTeam(genome, ctx);
  if (!team_) throw std::runtime_error("controller '" + world.controller_id + "' made no team (MakeTeam returned null)");
  executive_ = std::make_unique<Executive>(world, spec_, plan_, *physics_, *motors_, *localiser_, *range_, *sensing_,
                                           *team_, metrics_, period_, seed);
}

PhysicsSim::~PhysicsSim() = default;

void PhysicsSim::set_timing(bool on) {
  timing_ = on;
  if (camera_) camera_->set_timing(on ? &times_ : nullptr);
  physics_->set_times(on ? &times_ : nullptr);
}

render::CameraView PhysicsSim::CameraView(int i) const { return DownCameraView(spec_, *physics_, i); }
std::vector<Vec2> PhysicsSim::Footprint(int i) const { return view_->Footprint(i); }
std::vector<int> PhysicsSim::TagsInFootprint(int i) const { return view_->TagsInFootprint(i); }
std::vector<Sighting> PhysicsSim::Sightings(int i) { return sensing_->Sightings(i, period_, Wanted::kAny); }
std::array<double, 3> PhysicsSim::RangeReadings(int i) { return range_->Readings(i); }

const render::Image& PhysicsSim::last_frame() const {
  static const render::Image kNone;
  return camera_ ? camera_->last_frame() : kNone;
}

std::vector<int> PhysicsSim::Detect(int i) {
  std::vector<int> out;
  for (const Sighting& s : Sightings(i)) out.push_back(s.tag);
  return out;
}

void PhysicsSim::SetEstimate(int i, Vec2 p_W, double yaw) { localiser_->Reset(i, p_W, yaw); }
void PhysicsSim::FixAtNest(int i) { localiser_->AtNest(i); }
double PhysicsSim::CompassReading(int i) { return compass_->Reading(i); }
double PhysicsSim::CompassDeviation(int i, double yaw) const { return compass_->Deviation(i, yaw); }
const MotorState& PhysicsSim::motor(int i) const { return motors_->state(i); }

void PhysicsSim::Place(int i, double x, double y, double yaw) {
  physics_->Place(i, PlanarPose(x, y, plan_.spawn_height_m, yaw));
  localiser_->Reset(i, Vec2(x, y), yaw);
  encoders_->Reset(i);
}

void PhysicsSim::PhysicsSteps() {
  const double dt = spec_.time_step_s;
  for (int s = 0; s < steps_per_period_; ++s) {
    physics_->Step();
    if (step_observer_) step_observer_(static_cast<double>(physics_->steps()) * dt);
  }
}

void PhysicsSim::Sense(int i) {
  // The distance the robot believes it drove moves the estimate and counts towards the
  // executive's steps: the wheel encoders', or (dead reckoning: no encoders) the
  // commanded forward speed times the period.
  PeriodMotion motion;
  motion.commanded_distance_m = motors_->CommandedDistance(i);
  const bool timed = spec_.localisation == Localisation::kDeadReckoning;
  if (!timed) motion.wheel_distance_m = encoders_->Read(i);
  localiser_->Update(i, motion);
  executive_->AddTravelled(i, timed ? motion.commanded_distance_m : motion.wheel_distance_m);
}

void PhysicsSim::Step() {
  if (failed() || period_ >= periods_) return;
  const int n = robot_count();
  auto t0 = timing_ ? Clock::now() : Clock::time_point();
  // Decisions and commands for this period (from the sensing at its start).
  for (int i = 0; i < n; ++i) executive_->Control(i);
  for (int i = 0; i < n; ++i) metrics_.CountMode(executive_->mode(i));  // this period's driving
  if (timing_) times_.control_s += Since(t0), t0 = Clock::now();
  PhysicsSteps();
  if (timing_) times_.physics_s += Since(t0), t0 = Clock::now();
  ++period_;
  physics_->Freeze();
  failure_ = physics_->Health(time_s());
  if (failed()) return;
  for (int i = 0; i < n; ++i) Sense(i);
  if (timing_) times_.sensing_s += Since(t0);
}

void PhysicsSim::Run() {
  while (!failed() && period_ < periods_) Step();
}

namespace {
const char* ModeName(PhysicsMode m) {
  switch (m) {
    case PhysicsMode::kDeparting: return "travel";
    case PhysicsMode::kSearchTurn: return "search_turn";
    case PhysicsMode::kSearchMove: return "search_move";
    case PhysicsMode::kApproaching: return "approach";
    case PhysicsMode::kCounting: return "count";
    case PhysicsMode::kReturning: return "return";
    case PhysicsMode::kScripted: return "scripted";
  }
  return "?";
}
}  // namespace

void PhysicsSim::TraceSamples(TraceLog& trace) const {
  const double t = time_s();
  for (int i = 0; i < robot_count(); ++i) {
    const Eigen::Isometry3d X = physics_->RootPose(i);
    const PoseEstimate& est = localiser_->estimate(i);
    const ExecutiveState& r = executive_->state(i);
    TraceSample s;
    s.t_s = t;
    s.robot = i;
    s.p_W = Vec2(X.translation().x(), X.translation().y());
    s.yaw = Yaw(X);
    s.p_W_est = est.p_W;
    s.yaw_est = est.yaw;
    s.mode = ModeName(r.mode);
    s.carrying = physics_->robot(i).carrying || r.find.holding_read;
    s.trip = r.travel.kind;
    s.target_W = r.travel.target_W;
    s.state = team_->TraceState(i);
    trace.samples.push_back(std::move(s));
  }
  trace.Marks(t, team_->TraceMarks());
}

void PhysicsSim::RunTraced(TraceLog& trace) {
  TraceWorld& w = trace.world;
  w.engine = world_.engine_id;
  w.arena_m = world_.arena.size_m;
  w.cells = world_.arena.cells;
  w.nest_W = physics_->nest_W();
  w.nest_radius_m = spec_.nest_radius_m;
  w.robots = robot_count();
  w.duration_s = static_cast<double>(periods_) / spec_.control_rate_hz;
  w.sample_period_s = 1.0 / spec_.control_rate_hz;
  trace.tags.clear();
  for (const PhysicsTag& t : physics_->tags()) trace.tags.push_back(TraceTag{t.p_W});
  trace.samples.reserve(trace.samples.size() + static_cast<std::size_t>(robot_count() * (periods_ - period_ + 1)));
  metrics_.trace = &trace;
  TraceSamples(trace);
  while (!failed() && period_ < periods_) {
    Step();
    TraceSamples(trace);
  }
  metrics_.trace = nullptr;
}

EvaluationResult PhysicsSim::Result() const {
  EvaluationResult res;
  res.collected = metrics_.collected;
  res.ok = !failed();
  res.failure = failure_;
  Metrics metrics = metrics_.List(spec_.control_rate_hz, time_s());
  team_->AppendMetrics(metrics);
  metrics_.AppendProfiles(metrics);  // after every earlier metric (issue 15)
  res.metrics = metrics;
  return res;
}

}  // namespace formica::physics
