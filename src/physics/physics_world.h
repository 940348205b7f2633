#pragma once
/// @file
/// The Bullet world of one physics evaluation (docs/model.md §6). It owns every Bullet object:
/// the dynamics world, the floor, the fence, the tags as bodies and the robots' bodies
/// and hinges, and the gripper's hold on a carried tag. It steps the world, unwraps the
/// wheels' joint angles each step, counts contact onsets (robot-robot, robot-fence),
/// turns tags between static and dynamic, marks tags read where they lie (read
/// collection), and checks that the state is sane. Sensors read
/// it and the executive commands its wheel motors; nothing else includes Bullet's
/// dynamics headers.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <LinearMath/btVector3.h>

#include "core/engine.h"
#include "physics/physics_spec.h"
#include "physics/robot_builder.h"
#include "render/scene.h"

class btBroadphaseInterface;
class btCollisionDispatcher;
class btDefaultCollisionConfiguration;
class btSequentialImpulseConstraintSolver;
class btDiscreteDynamicsWorld;
class btRigidBody;
class btTypedConstraint;
class btCollisionShape;

namespace formica::physics {

struct PhysicsMetrics;
struct PhaseTimes;

/// One tag: its body and state.
struct PhysicsTag {
  btRigidBody* body = nullptr;
  Vec2 p_W{0, 0};      ///< where it lies (valid while on the floor and not delivered)
  bool available = true;  ///< on the floor, outside the nest, not carried
  bool carried = false;
  bool delivered = false;
  bool dynamic = false;   ///< a dynamic body (carried or not yet at rest); else static
  bool read = false;      ///< read collection: counted at its first read; it stays where it lies
};

/// One robot's bodies, its wheels' joint angles and the tag its gripper holds.
struct WorldRobot {
  RobotBodies bodies;
  double raw_angle[2] = {0, 0};    ///< hinge angles at the last physics step, rad
  double wheel_angle[2] = {0, 0};  ///< unwrapped joint angles, rad (left, right)
  bool carrying = false;
  int tag = -1;                    ///< the tag carried (-1: none)
  btTypedConstraint* carry = nullptr;
  double wheel_speed[2] = {0, 0};  ///< surface wheels: the motors' speeds, rad/s (URDF sign)
};

class PhysicsWorld {
 public:
  /// Builds the floor, the fence, a tag at each of `tag_points` (W, metres) and a robot
  /// at each of `starts`. Contact onsets are counted into `metrics`.
  PhysicsWorld(const WorldSpec& world, const PhysicsSpec& spec, const RobotPlan& plan,
               const std::vector<Vec2>& tag_points, const std::vector<StartPose>& starts, PhysicsMetrics& metrics);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  /// One physics step: Bullet's step, the wheels' joint angles, contact onsets.
  void Step();
  /// Adds the time spent in Bullet's collision detection and its constraint solver
  /// to `times` from now on (nullptr: stops).
  void set_times(PhaseTimes* times);
  /// Physics steps taken.
  long steps() const { return step_; }
  /// Turns tags that have come to rest static again.
  void Freeze();
  /// Why the world is no longer sane at `time_s` (a blow-up, a flipped robot, a robot out
  /// of the arena, a tag through the floor), or "" while it is.
  std::string Health(double time_s) const;

  int robot_count() const { return static_cast<int>(robots_.size()); }
  const WorldRobot& robot(int i) const { return robots_[static_cast<std::size_t>(i)]; }
  std::vector<PhysicsTag>& tags() { return tags_; }
  const std::vector<PhysicsTag>& tags() const { return tags_; }
  Vec2 nest_W() const { return nest_W_; }

  /// Ground-truth pose of robot i's root link in W.
  Eigen::Isometry3d RootPose(int i) const;
  /// Ground truth of the carry point and the camera of robot i in W.
  Eigen::Isometry3d CarryPose(int i) const;
  Eigen::Isometry3d CameraPose(int i) const;
  /// Ground truth of robot i's chassis velocity in W: its angular velocity (rad/s) and
  /// the velocity (m/s) of the body point now at W's origin (a point p moves at v + w x p).
  void ChassisTwist(int i, Eigen::Vector3d& w_W, Eigen::Vector3d& v_W) const;
  /// True if robot i's carry point lies in the nest.
  bool InNest(int i) const;
  /// Every robot body's pose and every tag's, for the renderer.
  render::SceneState Snapshot() const;

  /// Moves robot i's root (and a carried tag) to `X_WR`, at rest; the wheels' angles
  /// count from zero again.
  void Place(int i, const Eigen::Isometry3d& X_WR);
  /// Sets robot i's wheel motors to these joint speeds, rad/s (URDF sign).
  void SetWheelSpeeds(int i, double left_rad_s, double right_rad_s);
  /// The gripper of robot i takes tag k to its carry point / lets go of its tag.
  void Attach(int i, int k);
  void Release(int i);
  /// Read collection: tag k has been read for the first time (counted); it stays on the
  /// floor as it lies, seen by detectors as before, never moved nor attached.
  void MarkRead(int k);

  /// The closest hit of a ray from `from` to `to` (W) on a robot or the fence, robot
  /// `self`'s own bodies ignored: true and the fraction of the way, or false.
  bool RayTest(const btVector3& from, const btVector3& to, int self, double& fraction) const;

 private:
  void SetTagDynamic(int k, bool dynamic);
  // Surface wheels: sets each wheel contact's friction directions, its target slip-free
  // motion (the wheel's surface speed) and the wheels' friction, before the solver runs.
  void DriveSurfaceWheels();
  friend class TimedWorld;

  const WorldSpec& world_;
  const PhysicsSpec& spec_;
  const RobotPlan& plan_;
  PhysicsMetrics& metrics_;
  Vec2 nest_W_;
  int steps_per_period_ = 6;

  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> dynamics_;
  ShapeStore shapes_;
  std::unique_ptr<btCollisionShape> tag_shape_, floor_shape_, plane_shape_, fence_x_shape_, fence_y_shape_;

  std::vector<WorldRobot> robots_;
  std::vector<PhysicsTag> tags_;
  std::vector<int> loose_;        // dynamic tags that are not carried or not yet at rest
  long step_ = 0;                 // physics steps taken
  std::vector<long> last_touch_;  // step of each robot pair's (and robot-fence) last contact
};

}  // namespace formica::physics
