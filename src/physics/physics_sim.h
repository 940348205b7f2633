#pragma once
/// @file
/// One evaluation in the physics world (docs/model.md §6): a fresh Bullet world with the
/// floor, the fence, the tags of one layout and the robots, driven by the same
/// controller plug-in as the grid. Each control period runs in three phases:
/// commands -> physics steps -> sensors, scoring and decisions.

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/engine.h"
#include "core/random.h"
#include "physics/physics_spec.h"
#include "physics/robot_builder.h"
#include "render/camera.h"
#include "render/image.h"
#include "render/scene.h"

namespace formica::render {
class Renderer;
}
namespace formica::vision {
class TagDetector;
}

class btBroadphaseInterface;
class btCollisionDispatcher;
class btDefaultCollisionConfiguration;
class btSequentialImpulseConstraintSolver;
class btDiscreteDynamicsWorld;
class btRigidBody;
class btTypedConstraint;
class btCollisionShape;

namespace formica::physics {

/// What the physics engine derives from a world once: the configuration, the
/// robot model and its body plan (immutable, shared by every evaluation).
struct PhysicsData final : EngineData {
  PhysicsSpec spec;
  RobotModel model;
  RobotPlan plan;
  std::shared_ptr<const render::SceneDesc> scene;  ///< what the renderer draws (meshes loaded at load time)
};

/// The physics world's data of a loaded world (throws if it is not a physics world).
const PhysicsData& PhysicsDataOf(const WorldSpec& world);

/// What a physics robot is doing.
enum class PhysicsMode : std::uint8_t {
  kDeparting,    ///< travelling to the trip's target
  kSearchTurn,   ///< turning in place to the search heading
  kSearchMove,   ///< driving one search step
  kApproaching,  ///< driving to a seen tag
  kCounting,     ///< turning once in place, counting tags around a pickup
  kReturning,    ///< travelling to the nest
  kScripted,     ///< under a test's direct wheel commands
};

/// One robot's control and sensing state.
struct PhysicsRobot {
  RobotBodies bodies;
  PhysicsMode mode = PhysicsMode::kDeparting;
  TripKind trip = TripKind::kUninformed;
  Vec2 target_W{0, 0};       ///< travel target, estimated frame
  // The pose estimate (odometry + compass), never ground truth unless localisation is perfect.
  Vec2 p_est{0, 0};
  double yaw_est = 0;
  double compass_bias = 0;
  double raw_angle[2] = {0, 0};      ///< hinge angles at the last physics step, rad
  double wheel_angle[2] = {0, 0};    ///< unwrapped joint angles, rad (left, right)
  double dyaw_est = 0;       ///< change of the heading estimate at the last update
  double avoid_hold_s = 0;   ///< time left driving straight after an avoidance turn
  bool began = false;        ///< the first trip has been asked for
  double encoder_angle[2] = {0, 0};  ///< angles at the last odometry update
  double travelled = 0;      ///< metres since the last travel step decision
  double step_travelled = 0; ///< metres of the current search step
  double search_heading = 0; ///< rad, estimated frame
  // Approach and pickup.
  int tag = -1;              ///< tag being approached or carried
  Vec2 tag_est{0, 0};
  double approach_s = 0;
  bool carrying = false;
  btTypedConstraint* carry = nullptr;
  Vec2 found_est{0, 0};
  Vec2 found_true{0, 0};       ///< where the carried tag truly was taken (calibration)
  Vec2 last_find_true{0, 0};   ///< the last delivered find's true place
  bool has_find = false;
  // Neighbour count.
  double counted_turn = 0;
  std::vector<int> counted;
  int neighbours = 0;
  // Tags in the footprint (by geometry) at the last camera frame: each pass through the
  // view draws the injected miss once (`keep`) and notes whether the detector saw it.
  struct InView {
    int tag;
    bool keep;
    bool detected;
    bool whole = false;  ///< the tag's black square lay wholly inside the image in some frame of the pass
    bool counted_whole = false;
  };
  std::vector<InView> in_view;
  // Neighbour count: tags that passed through the view while turning (by geometry).
  std::vector<int> counted_true;
  // Scripted wheel speeds (tests), rad/s.
  double script_left = 0, script_right = 0;
};

/// One tag: its body and state.
struct PhysicsTag {
  btRigidBody* body = nullptr;
  Vec2 p_W{0, 0};      ///< where it lies (valid while on the floor and not delivered)
  bool available = true;  ///< on the floor, outside the nest, not carried
  bool carried = false;
  bool delivered = false;
  bool dynamic = false;   ///< a dynamic body (carried or not yet at rest); else static
};

/// CPU time spent in each phase of an evaluation (for benchmarks; never part of results).
struct PhaseTimes {
  double physics_s = 0, sensing_s = 0, control_s = 0;
  double render_s = 0, detect_s = 0;  ///< camera detector: parts of sensing_s
};

/// A tag a robot's detector reports, and where it measured it in the robot's frame.
struct Sighting {
  int tag = -1;
  Vec2 p_R{0, 0};
};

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
  EvaluationResult Result() const;

  double time_s() const { return static_cast<double>(period_) / spec_.control_rate_hz; }
  long periods() const { return periods_; }
  bool failed() const { return !failure_.empty(); }
  int collected() const { return collected_; }
  const PhaseTimes& times() const { return times_; }
  /// Called after every physics step with the simulated time, for read-only watchers
  /// (the video renderer takes frames at its own rate); it must not change the world.
  void set_step_observer(std::function<void(double time_s)> observer) { step_observer_ = std::move(observer); }
  void set_timing(bool on) { timing_ = on; }

  // Inspection and arrangement (tests).
  int robot_count() const { return static_cast<int>(robots_.size()); }
  PhysicsRobot& robot(int i) { return robots_[static_cast<std::size_t>(i)]; }
  std::vector<PhysicsTag>& tags() { return tags_; }
  /// Ground-truth pose of robot i's root link in W.
  Eigen::Isometry3d RootPose(int i) const;
  /// Ground truth of the carry point and the camera of robot i in W.
  Eigen::Isometry3d CarryPose(int i) const;
  Eigen::Isometry3d CameraPose(int i) const;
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
  /// The camera's last image of robot i (camera detector; empty before its first frame).
  const render::Image& last_frame() const { return frame_; }
  /// The range sensor's three readings (left, centre, right), metres, with noise.
  std::array<double, 3> RangeReadings(int i);
  /// Puts robot i under direct wheel commands (rad/s) for tests.
  void Script(int i, double left_rad_s, double right_rad_s);
  /// Moves robot i's root to a floor pose (tests; before the first step).
  void Place(int i, double x, double y, double yaw);
  /// Sends robot i to a point (estimated frame) as a trip of the given kind.
  void SendTo(int i, Vec2 target_W, TripKind kind = TripKind::kSiteFidelity);
  /// Attaches tag k to robot i's carry point / releases it (tests and the controller).
  void Attach(int i, int k);
  void Release(int i);
  /// True if robot i's carry point lies in the nest.
  bool InNest(int i) const;
  Vec2 nest_W() const { return nest_W_; }
  /// The world's render scene and its state now: every robot body's pose and every tag's.
  const render::SceneDesc& scene() const { return *data_.scene; }
  render::SceneState Snapshot() const;
  TeamController& team() { return *team_; }

 private:
  void BuildWorld(const Layout& layout, const std::vector<Vec2>& tags_at);
  void PhysicsSteps();
  void Sense(int i);
  void Control(int i);
  void Drive(int i, double v, double omega);
  void SteerTo(int i, Vec2 goal_W, double speed);
  void BeginSearchStep(int i);
  void StartTrip(int i, const Trip& trip);
  void Deliver(int i);
  bool Avoid(int i);
  void CheckHealth();
  void SetTagDynamic(int k, bool dynamic);
  void Freeze();
  Observation Observe(int i) const;
  double CompassReading(int i);
  std::vector<Sighting> CameraSightings(int i, std::vector<int>& decoded);
  bool MayBeInView(int i) const;
  bool WholeInView(int i, int k) const;
  int MatchTag(int id, Vec2 p_W) const;
  double ArenaHalfInner() const;

  const WorldSpec& world_;
  const PhysicsData& data_;
  const PhysicsSpec& spec_;
  const RobotPlan& plan_;
  double cell_m_;
  Vec2 nest_W_;
  int steps_per_period_ = 6;
  long period_ = 0, periods_ = 0;

  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> dynamics_;
  ShapeStore shapes_;
  std::unique_ptr<btCollisionShape> tag_shape_, floor_shape_, fence_x_shape_, fence_y_shape_;

  std::vector<PhysicsRobot> robots_;
  std::vector<PhysicsTag> tags_;
  // Bucket grid of available tags for the footprint detector.
  double bucket_m_ = 0.5;
  int buckets_ = 0;
  std::vector<std::vector<int>> bucket_tags_;
  std::vector<int> loose_;  // dynamic tags that are not carried or not yet at rest

  std::vector<Rng> motion_, encoder_, compass_, range_, detector_, noise_;
  std::unique_ptr<TeamController> team_;
  // Camera detector: this evaluation's renderer and tag detector (made on its thread).
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<vision::TagDetector> tag_detector_;
  render::Image frame_;
  int camera_every_ = 1;           // control periods per camera frame
  std::uint64_t image_seed_ = 0;   // image noise: one stream per robot and frame
  long frames_rendered_ = 0, frames_gated_ = 0, tags_decoded_ = 0, decoded_unusable_ = 0, tag_passes_whole_ = 0, tag_detections_whole_ = 0;
  long neighbour_counts_ = 0, neighbours_true_ = 0, neighbours_counted_ = 0;

  std::string failure_;
  int collected_ = 0;
  long pickups_ = 0, approach_failures_ = 0, travel_steps_ = 0, search_steps_ = 0, redraws_ = 0,
       tag_passes_ = 0, tag_detections_ = 0, robot_collisions_ = 0, fence_collisions_ = 0,
       avoid_periods_ = 0;
  std::array<long, 7> mode_periods_{};  // robot control periods spent in each PhysicsMode
  double pickup_err_sum_ = 0, pickup_err_sq_ = 0, arrival_err_sum_ = 0, arrival_err_sq_ = 0;
  long arrivals_ = 0, returns_ = 0;
  double return_err_sq_ = 0;
  long step_ = 0;                 // physics steps taken
  std::vector<long> last_touch_;  // step of each robot pair's (and robot-fence) last contact
  bool timing_ = false;
  PhaseTimes times_;
  std::function<void(double)> step_observer_;
};

/// The physics engine, id "physics".
class PhysicsEngine final : public Engine {
 public:
  PhysicsEngine();
  std::string id() const override { return "physics"; }
  std::string description() const override;
  std::vector<std::string> WorldSections() const override { return {"physics", "robot", "sensing", "render"}; }
  std::vector<KeyDoc> keys() const override { return PhysicsKeys(); }
  std::vector<ConfigError> Validate(const WorldSpec& world) const override;
  std::shared_ptr<const EngineData> Prepare(const WorldSpec& world, const ConfigNode& root) const override;
  EvaluationResult Evaluate(const WorldSpec& world, const Genome& genome,
                            const EvaluationSeeds& seeds) const override;
};

}  // namespace formica::physics
