#pragma once
/// @file
/// A robot model read from URDF: plain value types, validated, with every path
/// resolved. Nothing here knows Bullet; src/physics/robot_builder turns a model
/// into bodies and src/render draws its visuals.

#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace formica::physics {

/// A geometric primitive or mesh, placed in its link's frame.
struct Shape {
  enum class Kind { kBox, kCylinder, kSphere, kMesh };
  Kind kind = Kind::kBox;
  Eigen::Vector3d box_size{0, 0, 0};  ///< full extents, m (kBox)
  double radius = 0;                  ///< m (kCylinder, kSphere)
  double length = 0;                  ///< m, along the shape's z axis (kCylinder)
  std::string mesh_file;              ///< absolute path after resolution (kMesh)
  Eigen::Vector3d mesh_scale{1, 1, 1};
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();  ///< shape S in link frame L
  int line = 0;                       ///< line of the shape's element (<mesh>, <box>...) in the file
};

/// A visual: a shape and its material.
struct Visual {
  Shape shape;
  std::string material;                 ///< material name ("" if none)
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1};  ///< colour (the material's, else grey)
  std::string texture_file;             ///< absolute path, "" if none
};

/// Mass properties of a link, in the link frame.
struct Inertial {
  double mass = 0;                                   ///< kg, > 0
  Eigen::Vector3d p_LCom{0, 0, 0};                   ///< centre of mass in L, m
  Eigen::Matrix3d I_Com = Eigen::Matrix3d::Zero();   ///< inertia about the COM, axes of L, kg m^2
};

struct Link {
  std::string name;
  int line = 0;                 ///< line of the <link> element in the file
  bool has_inertial = false;    ///< a link without <inertial> is massless (only allowed on fixed joints)
  Inertial inertial;
  std::vector<Shape> collisions;
  std::vector<Visual> visuals;
};

struct Joint {
  enum class Type { kFixed, kContinuous, kRevolute, kPrismatic, kFloating, kPlanar };
  std::string name;
  int line = 0;
  Type type = Type::kFixed;
  std::string parent, child;
  Eigen::Isometry3d X_PC = Eigen::Isometry3d::Identity();  ///< child link frame C in parent link frame P
  Eigen::Vector3d axis{1, 0, 0};                           ///< unit, in the joint (= child) frame
  bool has_limit = false;
  double effort = 0;    ///< N m (revolute/continuous) or N, from <limit effort>
  double velocity = 0;  ///< rad/s or m/s, from <limit velocity>
  double lower = 0, upper = 0;
  double damping = 0, friction = 0;  ///< from <dynamics>
};

/// A whole robot: a tree of links joined by joints.
struct RobotModel {
  std::string file;       ///< the URDF it was read from
  std::string name;
  std::string root_link;  ///< the link with no parent joint
  std::vector<Link> links;
  std::vector<Joint> joints;

  const Link* FindLink(const std::string& name) const;
  const Joint* FindJoint(const std::string& name) const;
  /// The joint whose child is `link`, or nullptr for the root.
  const Joint* ParentJoint(const std::string& link) const;
  /// Pose of `link` in the root link's frame, composing every joint at its zero position.
  /// Throws std::out_of_range for an unknown link.
  Eigen::Isometry3d X_RootLink(const std::string& link) const;
  /// X_RootLink of every link reached from the root, in one walk of the tree (linear;
  /// calling X_RootLink per link is quadratic).
  std::map<std::string, Eigen::Isometry3d> LinkPoses() const;
};

/// Where `package://name/...` URIs are looked for: each directory in turn is tried
/// as the parent of `name`.
struct UrdfOptions {
  std::vector<std::string> package_paths;
};

/// The package paths every command uses for the URDF at `path` (validate and a run
/// alike): the folder above the file's own (so that models/iant/iant.urdf finds
/// package://iant/...), then the project's models/.
UrdfOptions DefaultUrdfOptions(const std::string& path);

/// What a URDF may hold (the simulation cannot represent more): at most kMaxUrdfLinks
/// links and as many joints; link masses in [kMinMassKg, kMaxMassKg]; principal
/// moments of inertia at most kMaxInertia; shape sizes in [kMinLengthM, kMaxLengthM];
/// every offset (origin) within kMaxLengthM of its parent frame; joint effort and
/// velocity limits, damping and friction at most kMaxJointLimit.
inline constexpr int kMaxUrdfLinks = 1000;
inline constexpr double kMinMassKg = 1e-4;
inline constexpr double kMaxMassKg = 1e4;
inline constexpr double kMaxInertia = 1e4;
inline constexpr double kMinLengthM = 1e-4;
inline constexpr double kMaxLengthM = 100;
inline constexpr double kMaxJointLimit = 1e4;

/// Reads and validates a URDF file. Reports every problem it finds at once: throws
/// ConfigErrors (or a single ConfigError) whose entries read `file:line: element: message`.
/// Never crashes on malformed input (deep nesting, bad numbers, missing attributes).
RobotModel LoadRobotModel(const std::string& path, const UrdfOptions& options = {});

}  // namespace formica::physics
