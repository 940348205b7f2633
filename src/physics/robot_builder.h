#pragma once
/// @file
/// Turns a RobotModel into a plan of rigid bodies (computed once per world) and
/// builds one robot's Bullet bodies and hinges from it (once per robot per
/// evaluation). Links joined by fixed joints are merged into one body whose mass
/// and inertia are those written in the file; each continuous or revolute joint
/// becomes a hinge with a velocity- and torque-limited motor.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/world_spec.h"
#include "physics/physics_spec.h"
#include "physics/robot_model.h"

class btCollisionShape;
class btDiscreteDynamicsWorld;
class btHingeConstraint;
class btRigidBody;

namespace formica::physics {

/// One rigid body of the plan: a link and the links fixed to it.
struct BodyPlan {
  std::string link;                 ///< the body's own link (root, or child of a moving joint)
  std::vector<std::string> merged;  ///< links fixed to it (itself included)
  Eigen::Isometry3d X_RG = Eigen::Isometry3d::Identity();  ///< link frame G in the model root R
  Eigen::Isometry3d X_GB = Eigen::Isometry3d::Identity();  ///< body frame B (COM, principal axes) in G
  double mass = 0;
  Eigen::Vector3d inertia_diag{0, 0, 0};  ///< principal moments, kg m^2
  struct Collision {
    Shape shape;
    Eigen::Isometry3d X_BS;  ///< shape in the body frame
  };
  std::vector<Collision> collisions;
  int parent = -1;           ///< parent body index (-1 for the root)
  const Joint* joint = nullptr;  ///< the joint to the parent (nullptr for the root)
};

/// The prepared robot: bodies, the drive and what the controller's conversions need.
struct RobotPlan {
  std::vector<BodyPlan> bodies;  ///< bodies[0] is the root (chassis)
  int left_wheel = -1, right_wheel = -1;  ///< body indices of the driven wheels (hinged wheels)
  /// Surface wheels (physics.wheels: surface): the wheels' collision shapes in the root
  /// body's list and their joint axes in its body frame.
  int left_wheel_shape = -1, right_wheel_shape = -1;
  Eigen::Vector3d left_axis_B{0, 1, 0}, right_axis_B{0, 1, 0};
  double wheel_radius_m = 0;   ///< from the wheels' collision shapes
  double track_m = 0;          ///< distance between the wheel joints
  double left_max_speed = 0, right_max_speed = 0;    ///< rad/s (URDF <limit velocity>)
  double left_max_torque = 0, right_max_torque = 0;  ///< N m (URDF <limit effort>)
  double spawn_height_m = 0;   ///< root frame height when the lowest collision touches the floor
  Eigen::Isometry3d X_RCamera = Eigen::Isometry3d::Identity();  ///< camera link in root
  Eigen::Isometry3d X_RCarry = Eigen::Isometry3d::Identity();   ///< carry point in root
  double front_x_m = 0;        ///< forward-most collision point of the chassis, root frame
  double sensor_height_m = 0;  ///< height above the root frame of the range rays
  double radius_m = 0;         ///< radius of the robot's footprint about the root origin
};

/// Plans the bodies of `model` for the joints and links named in `spec`. Throws
/// ConfigErrors (located at the model file) for what the physics cannot build:
/// unsupported joint types, missing named joints or links, wheels without a round
/// collision, a moving body without mass.
RobotPlan PlanRobot(const RobotModel& model, const PhysicsSpec& spec);

/// Where a robot starts: its root on the floor at (x, y), heading `yaw`.
struct StartPose {
  double x = 0, y = 0, yaw = 0;
};

/// The robots' start poses: rings around the nest disc (centre `nest_W`), facing
/// outwards, 2 r + 0.1 m apart along each ring and between rings, for robots whose
/// footprint radius is `robot_radius_m`.
std::vector<StartPose> StartPoses(const Vec2& nest_W, double nest_radius_m, double robot_radius_m, int robots);

/// The physics world's bounds on its arena and team: a side of at most
/// kMaxPhysicsArenaM metres, at most kMaxPhysicsRobots robots.
inline constexpr double kMaxPhysicsArenaM = 200;
inline constexpr int kMaxPhysicsRobots = 1000;

/// Checks at load what the start of an evaluation needs: the arena and team within
/// the bounds above, the nest disc inside the fence, and every robot's footprint (at
/// StartPoses) inside the fence and clear of the others. Throws ConfigErrors naming
/// the keys (located in `root`) for every problem.
void CheckStart(const WorldSpec& world, const ConfigNode& root, const PhysicsSpec& spec, const RobotPlan& plan);

/// Collision filter groups. kGroupRobotFloor is the plane the robots meet where
/// physics.robot_floor is `plane` (the floor's box then meets tags only).
enum CollisionGroup : int {
  kGroupFloor = 1, kGroupFence = 2, kGroupRobot = 4, kGroupTag = 8, kGroupSensor = 16, kGroupRobotFloor = 32
};

/// What a robot's bodies collide with: the floor's box or the robots' plane, the fence,
/// other robots and the range sensors' rays.
int RobotCollisionMask(const PhysicsSpec& spec);

/// One robot's Bullet objects, owned by the evaluation's world.
struct RobotBodies {
  std::vector<btRigidBody*> bodies;  ///< in plan order
  btHingeConstraint* left = nullptr;
  btHingeConstraint* right = nullptr;
};

/// Owns the shapes made for the robots of one evaluation.
struct ShapeStore {
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
};

/// Builds one robot with its root at `X_WR` (the floor is z = 0) into `world`.
/// `user_index` marks its bodies (the robot's number) for contact bookkeeping.
RobotBodies BuildRobot(const RobotPlan& plan, const PhysicsSpec& spec, const Eigen::Isometry3d& X_WR,
                       int user_index, btDiscreteDynamicsWorld& world, ShapeStore& store);

}  // namespace formica::physics
