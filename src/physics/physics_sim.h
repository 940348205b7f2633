#pragma once
/// @file
/// One evaluation in the physics world (docs/model.md §6), as the thin orchestrator of its
/// rooms: the Bullet world (physics_world.h), the motors and their model (motors.h), the
/// sensors (sensors/: localiser, wheel encoders, compass, nest fix, range sensor,
/// footprint geometry, the footprint and camera detectors behind one interface, tag
/// passes), the executive that turns the
/// controller's intents into wheel commands (executive.h) and the metrics (metrics.h).
/// Each control period runs in three phases: decisions and commands (the executive,
/// which polls the detector as it searches and counts) -> physics steps (the world;
/// then resting tags are frozen and its health checked) -> sensing (the encoders or,
/// dead reckoning, the commanded drive time; compass; localiser; read-only on the world). Owns the evaluation's clock, its parts
/// and the order in which they are made and run.

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/engine.h"
#include "core/random.h"
#include "physics/executive.h"
#include "physics/metrics.h"
#include "physics/physics_engine.h"
#include "physics/physics_spec.h"
#include "physics/physics_world.h"
#include "physics/robot_builder.h"
#include "physics/sensors/detector.h"
#include "physics/sensors/localiser.h"
#include "physics/sensors/tag_sensing.h"
#include "render/camera.h"
#include "render/image.h"
#include "render/scene.h"

namespace formica::physics {

class CameraDetector;
class Compass;
class FootprintGeometry;
class Motors;
class NestFix;
struct MotorState;
class RangeSensor;
class WheelEncoders;

class PhysicsSim {
 public:
  /// Builds the world at t = 0 with the layout drawn from the layout seed.
  PhysicsSim(const WorldSpec& world, const Genome& genome, const EvaluationSeeds& seeds);
  /// As above with a given layout; `tags_at` (metres, if not empty) places tags
  /// at those points instead of the layout's cells (tests).
  PhysicsSim(const WorldSpec& world, const Genome& genome, const EvaluationSeeds& seeds,
             const Layout& layout, const std::vector<Vec2>& tags_at = {});
  ~PhysicsSim();
  PhysicsSim(const PhysicsSim&) = delete;
  PhysicsSim& operator=(const PhysicsSim&) = delete;

  /// One control period: commands, physics steps, sensing and decisions.
  void Step();
  /// Runs to the end of the evaluation or its failure.
  void Run();
  /// Run, recording every robot at t = 0 and after each control period, and the events,
  /// into `trace` (core/trace.h): the result is Run()'s, bit for bit.
  void RunTraced(TraceLog& trace);
  EvaluationResult Result() const;

  double time_s() const { return static_cast<double>(period_) / spec_.control_rate_hz; }
  long periods() const { return periods_; }
  bool failed() const { return !failure_.empty(); }
  int collected() const { return metrics_.collected; }
  const PhysicsMetrics& metrics() const { return metrics_; }
  const PhaseTimes& times() const { return times_; }
  /// Called after every physics step with the simulated time, for read-only watchers
  /// (the video renderer takes frames at its own rate); it must not change the world.
  void set_step_observer(std::function<void(double time_s)> observer) { step_observer_ = std::move(observer); }
  void set_timing(bool on);

  // Inspection and arrangement (tests).
  int robot_count() const { return physics_->robot_count(); }
  /// Robot i's pose estimate and its executive's state.
  const PoseEstimate& estimate(int i) const { return localiser_->estimate(i); }
  const ExecutiveState& executive(int i) const { return executive_->state(i); }
  std::vector<PhysicsTag>& tags() { return physics_->tags(); }
  /// Ground-truth pose of robot i's root link in W.
  Eigen::Isometry3d RootPose(int i) const { return physics_->RootPose(i); }
  /// Ground truth of the carry point and the camera of robot i in W.
  Eigen::Isometry3d CarryPose(int i) const { return physics_->CarryPose(i); }
  Eigen::Isometry3d CameraPose(int i) const { return physics_->CameraPose(i); }
  /// Robot i's down camera: its pose and the world's intrinsics.
  render::CameraView CameraView(int i) const;
  /// The camera's ground footprint (4 corners in W; empty if it does not see the floor).
  std::vector<Vec2> Footprint(int i) const;
  /// Tags whose centre lies in robot i's footprint (available ones only).
  std::vector<int> TagsInFootprint(int i) const;
  /// The detector's answer this frame: tags seen (each pass through the view draws the
  /// injected miss once). Footprint: every tag whose centre lies in the footprint;
  /// camera: the tags the rendered image's detector decoded. Consumes detector draws.
  std::vector<Sighting> Sightings(int i);
  std::vector<int> Detect(int i);  ///< the tags of Sightings(i)
  /// The tags in robot i's view in its current pass, and whether its detector has sensed each.
  const std::vector<InView>& SensedNow(int i) const { return sensing_->in_view(i); }
  /// The camera's last image of robot i (camera detector; empty before its first frame).
  const render::Image& last_frame() const;
  /// The range sensor's three readings (left, centre, right), metres, with noise.
  std::array<double, 3> RangeReadings(int i);
  /// Puts robot i under direct wheel commands (rad/s) for tests.
  void Script(int i, double left_rad_s, double right_rad_s) { executive_->Script(i, left_rad_s, right_rad_s); }
  /// Sets robot i's pose estimate (tests), leaving the robot where it is.
  void SetEstimate(int i, Vec2 p_W, double yaw);
  /// Robot i's nest fix now, wherever it is (tests).
  void FixAtNest(int i);
  /// Robot i's compass reading now (consumes its noise draw) and its deviation curve.
  double CompassReading(int i);
  double CompassDeviation(int i, double yaw) const;
  /// Robot i's motor model and last command.
  const MotorState& motor(int i) const;
  /// Moves robot i's root to a floor pose (tests; before the first step).
  void Place(int i, double x, double y, double yaw);
  /// Sends robot i to a point (estimated frame) as a trip of the given kind.
  void SendTo(int i, Vec2 target_W, TripKind kind = TripKind::kSiteFidelity) { executive_->SendTo(i, target_W, kind); }
  /// Attaches tag k to robot i's carry point / releases it (tests and the controller).
  void Attach(int i, int k) { physics_->Attach(i, k); }
  void Release(int i) { physics_->Release(i); }
  /// True if robot i's carry point lies in the nest.
  bool InNest(int i) const { return physics_->InNest(i); }
  Vec2 nest_W() const { return physics_->nest_W(); }
  /// The world's render scene and its state now: every robot body's pose and every tag's.
  const render::SceneDesc& scene() const { return *data_.scene; }
  render::SceneState Snapshot() const { return physics_->Snapshot(); }
  TeamController& team() { return *team_; }

 private:
  void PhysicsSteps();
  void TraceSamples(TraceLog& trace) const;
  void Sense(int i);

  const WorldSpec& world_;
  const PhysicsData& data_;
  const PhysicsSpec& spec_;
  const RobotPlan& plan_;
  int steps_per_period_ = 6;
  long period_ = 0, periods_ = 0;

  PhysicsMetrics metrics_;
  // The rooms, in the order they are made (each refers to those before it).
  std::unique_ptr<PhysicsWorld> physics_;
  std::unique_ptr<Motors> motors_;  // where the executive's wheel commands reach the world
  std::unique_ptr<FootprintGeometry> view_;
  std::unique_ptr<CameraDetector> camera_;  // the camera detector, if the world's detector is the camera
  std::unique_ptr<ResourceDetector> footprint_;     // else the footprint detector
  std::unique_ptr<TagSensing> sensing_;
  std::unique_ptr<WheelEncoders> encoders_;
  std::unique_ptr<Compass> compass_;
  std::unique_ptr<NestFix> nest_fix_;
  std::unique_ptr<Localiser> localiser_;
  std::unique_ptr<RangeSensor> range_;
  std::unique_ptr<TeamController> team_;
  std::unique_ptr<Executive> executive_;

  std::string failure_;
  PhaseTimes times_;
  bool timing_ = false;
  std::function<void(double)> step_observer_;
};

}  // namespace formica::physics
