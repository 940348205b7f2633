#include "physics/robot_builder.h"

#include <filesystem>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <btBulletDynamicsCommon.h>

#include "core/diagnostics.h"
#include "physics/frames.h"
#include "physics/physics_keys.h"
#include "core/data_dir.h"

namespace formica::physics {

namespace {

std::string At(const RobotModel& m, int line) {
  return line > 0 ? m.file + ":" + std::to_string(line) : m.file;
}

// Lowest z (in frame R) of a shape placed at X_RS.
double LowestZ(const Shape& s, const Eigen::Isometry3d& X_RS) {
  const Eigen::Vector3d c = X_RS.translation();
  const Eigen::Matrix3d R = X_RS.linear();
  switch (s.kind) {
    case Shape::Kind::kSphere: return c.z() - s.radius;
    case Shape::Kind::kCylinder: {
      const double az = std::fabs(R(2, 2));  // z component of the cylinder axis
      return c.z() - az * 0.5 * s.length - s.radius * std::sqrt(std::max(0.0, 1 - az * az));
    }
    case Shape::Kind::kBox: {
      const Eigen::Vector3d h = 0.5 * s.box_size;
      return c.z() - (std::fabs(R(2, 0)) * h.x() + std::fabs(R(2, 1)) * h.y() + std::fabs(R(2, 2)) * h.z());
    }
    case Shape::Kind::kMesh: break;
  }
  return c.z();
}

// Greatest extent of a shape along direction u (unit) in frame R.
double Extent(const Shape& s, const Eigen::Isometry3d& X_RS, const Eigen::Vector3d& u) {
  const double c = u.dot(X_RS.translation());
  const Eigen::Vector3d ul = X_RS.linear().transpose() * u;  // u in the shape frame
  switch (s.kind) {
    case Shape::Kind::kSphere: return c + s.radius;
    case Shape::Kind::kCylinder: {
      const double az = std::fabs(ul.z());
      return c + az * 0.5 * s.length + s.radius * std::sqrt(std::max(0.0, 1 - az * az));
    }
    case Shape::Kind::kBox: {
      const Eigen::Vector3d h = 0.5 * s.box_size;
      return c + std::fabs(ul.x()) * h.x() + std::fabs(ul.y()) * h.y() + std::fabs(ul.z()) * h.z();
    }
    case Shape::Kind::kMesh: break;
  }
  return c;
}

}  // namespace

namespace {

// Plans one robot from its model, stage by stage (PlanRobot): the moving bodies and the
// links merged into each, each body's mass properties and collision shapes, the drive, the
// camera and carry frames, and the geometry the controller and sensors use.
class RobotPlanner {
 public:
  RobotPlanner(const RobotModel& model, const PhysicsSpec& spec)
      : model_(model), spec_(spec), X_R_(model.LinkPoses()), surface_(spec.wheels == WheelModel::kSurface) {
    // Indexed once (the model's own lookups are linear scans: a walk of the tree through
    // them is quadratic in its size).
    for (const Link& l : model.links) link_of_.emplace(l.name, &l);
    for (const Joint& j : model.joints) {
      parent_joint_.emplace(j.child, &j);
      child_joints_[j.parent].push_back(&j);
    }
  }

  RobotPlan Plan() {
    AssignBodies();
    for (BodyPlan& b : plan_.bodies) {
      if (MassProperties(b)) Collisions(b);
    }
    Wheel(spec_.left_wheel_joint, plan_.left_wheel, plan_.left_max_speed, plan_.left_max_torque, "left_wheel_joint");
    Wheel(spec_.right_wheel_joint, plan_.right_wheel, plan_.right_max_speed, plan_.right_max_torque, "right_wheel_joint");
    Frames();
    if (surface_ && (plan_.bodies.size() != 1 || plan_.left_wheel_shape < 0 || plan_.right_wheel_shape < 0)) {
      problems_.Add(model_.file, "physics.wheels",
                    "surface wheels need a robot whose only moving joints are its two driven wheels, fixed to its root "
                    "link's body (this one has " + std::to_string(plan_.bodies.size()) + " moving bodies without them)");
    }
    problems_.ThrowIfAny();
    Track();
    Geometry();
    return plan_;
  }

 private:
  const Link* FindLink(const std::string& name) const {
    const auto it = link_of_.find(name);
    return it == link_of_.end() ? nullptr : it->second;
  }

  // Each link belongs to the body of its nearest ancestor-or-self that is the root or the
  // child of a moving joint. Surface wheels are part of their parent's body: their joints
  // are built as fixed.
  void AssignBodies() {
    std::vector<std::string> order;  // links, parents before children
    order.push_back(model_.root_link);
    for (std::size_t k = 0; k < order.size(); ++k) {
      const auto kids = child_joints_.find(order[k]);
      if (kids == child_joints_.end()) continue;
      for (const Joint* j : kids->second) order.push_back(j->child);
    }
    auto as_fixed = [&](const Joint* j) {
      return j->type == Joint::Type::kFixed ||
             (surface_ && (j->name == spec_.left_wheel_joint || j->name == spec_.right_wheel_joint));
    };
    for (const std::string& link : order) {
      const auto pj = parent_joint_.find(link);
      const Joint* j = pj == parent_joint_.end() ? nullptr : pj->second;
      if (j == nullptr || !as_fixed(j)) {
        if (j != nullptr && j->type != Joint::Type::kContinuous && j->type != Joint::Type::kRevolute) {
          problems_.Add(At(model_, j->line), "joint[" + j->name + "]",
                        "the physics world builds fixed, continuous and revolute joints only");
          continue;
        }
        BodyPlan b;
        b.link = link;
        b.X_RG = X_R_.at(link);
        b.joint = j;
        if (j != nullptr) b.parent = body_of_.count(j->parent) ? body_of_[j->parent] : -1;
        body_of_[link] = static_cast<int>(plan_.bodies.size());
        plan_.bodies.push_back(b);
      } else {
        if (!body_of_.count(j->parent)) continue;  // below an unsupported joint
        body_of_[link] = body_of_[j->parent];
      }
      if (body_of_.count(link)) plan_.bodies[static_cast<std::size_t>(body_of_[link])].merged.push_back(link);
    }
  }

  // A body's mass properties from its links' inertials, as written; false (and a problem)
  // when it has no mass.
  bool MassProperties(BodyPlan& b) {
    const Eigen::Isometry3d X_GR = b.X_RG.inverse();
    double m = 0;
    Eigen::Vector3d mc = Eigen::Vector3d::Zero();
    for (const std::string& name : b.merged) {
      const Link* l = FindLink(name);
      if (!l->has_inertial) continue;
      const Eigen::Isometry3d X_GL = X_GR * X_R_.at(name);
      m += l->inertial.mass;
      mc += l->inertial.mass * (X_GL * l->inertial.p_LCom);
    }
    if (!(m > 0)) {
      const Link* l = FindLink(b.link);
      problems_.Add(At(model_, l->line), "link[" + b.link + "]",
                    "a moving body needs mass: give it (or a link fixed to it) an <inertial>");
      return false;
    }
    const Eigen::Vector3d com = mc / m;
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    for (const std::string& name : b.merged) {
      const Link* l = FindLink(name);
      if (!l->has_inertial) continue;
      const Eigen::Isometry3d X_GL = X_GR * X_R_.at(name);
      const Eigen::Matrix3d R = X_GL.linear();
      const Eigen::Vector3d d = X_GL * l->inertial.p_LCom - com;
      I += R * l->inertial.I_Com * R.transpose() +
           l->inertial.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
    // Principal axes: the body frame Bullet needs (a proper rotation).
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
    Eigen::Matrix3d axes = eig.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
    // Keep near-diagonal inertias on the link's own axes (no needless rotation).
    const double off = std::fabs(I(0, 1)) + std::fabs(I(0, 2)) + std::fabs(I(1, 2));
    Eigen::Vector3d diag = eig.eigenvalues();
    if (off <= 1e-12 * I.trace()) {
      axes = Eigen::Matrix3d::Identity();
      diag = I.diagonal();
    }
    b.mass = m;
    b.inertia_diag = diag.cwiseMax(1e-9);
    b.X_GB = Eigen::Isometry3d::Identity();
    b.X_GB.linear() = axes;
    b.X_GB.translation() = com;
    return true;
  }

  // A body's collision shapes in its frame (and, for surface wheels, which are the wheels').
  void Collisions(BodyPlan& b) {
    const Eigen::Isometry3d X_GR = b.X_RG.inverse();
    const Eigen::Isometry3d X_BG = b.X_GB.inverse();
    for (const std::string& name : b.merged) {
      const Link* l = FindLink(name);
      const Eigen::Isometry3d X_GL = X_GR * X_R_.at(name);
      for (const Shape& s : l->collisions) {
        if (s.kind == Shape::Kind::kMesh) {
          problems_.Add(At(model_, l->line), "link[" + name + "]/collision",
                        "collision meshes are not supported by the physics world; use "
                        "box, cylinder or sphere (meshes are for visuals)");
          continue;
        }
        // A surface wheel's round shape: where its link hangs on a driven wheel's joint.
        const auto pj = parent_joint_.find(name);
        if (surface_ && &b == &plan_.bodies[0] && pj != parent_joint_.end() &&
            (s.kind == Shape::Kind::kCylinder || s.kind == Shape::Kind::kSphere)) {
          for (auto [joint_name, shape] : {std::pair{&spec_.left_wheel_joint, &plan_.left_wheel_shape},
                                           std::pair{&spec_.right_wheel_joint, &plan_.right_wheel_shape}}) {
            if (pj->second->name == *joint_name && *shape < 0) *shape = static_cast<int>(b.collisions.size());
          }
        }
        b.collisions.push_back({s, X_BG * X_GL * s.X_LS});
      }
    }
  }

  // One driven wheel: its joint's body, limits and (surface wheels) axis, and its radius.
  void Wheel(const std::string& joint_name, int& index, double& max_speed, double& max_torque, const char* key) {
    const Joint* j = model_.FindJoint(joint_name);
    if (j == nullptr || (j->type != Joint::Type::kContinuous && j->type != Joint::Type::kRevolute)) {
      problems_.Add(model_.file, std::string("robot.") + key,
                    "'" + joint_name + "' is not a continuous or revolute joint of the model");
      return;
    }
    if (!j->has_limit || !(j->effort > 0) || !(j->velocity > 0)) {
      problems_.Add(At(model_, j->line), "joint[" + j->name + "]/limit",
                    "a driven wheel needs <limit effort> > 0 and <limit velocity> > 0");
    }
    index = body_of_.count(j->child) ? body_of_[j->child] : -1;
    if (surface_ && index >= 0) {
      const BodyPlan& b0 = plan_.bodies[static_cast<std::size_t>(index)];
      const Eigen::Isometry3d X_BR = (b0.X_RG * b0.X_GB).inverse();
      const Eigen::Vector3d axis_R = X_R_.at(j->child).linear() * j->axis;
      const bool left = key == std::string("left_wheel_joint");
      (left ? plan_.left_axis_B : plan_.right_axis_B) = (X_BR.linear() * axis_R).normalized();
    }
    max_speed = j->velocity;
    max_torque = j->effort;
    const Link* l = model_.FindLink(j->child);
    double r = 0;
    for (const Shape& s : l->collisions) {
      if (s.kind == Shape::Kind::kCylinder || s.kind == Shape::Kind::kSphere) r = std::max(r, s.radius);
    }
    if (!(r > 0)) {
      problems_.Add(At(model_, l->line), "link[" + l->name + "]/collision",
                    "a driven wheel needs a cylinder or sphere collision");
    }
    plan_.wheel_radius_m = std::max(plan_.wheel_radius_m, r);
  }

  // The camera's and the carry point's frames.
  void Frames() {
    for (auto [name, X, key] : {std::tuple{spec_.camera_link, &plan_.X_RCamera, "camera_link"},
                                std::tuple{spec_.carry_link, &plan_.X_RCarry, "carry_link"}}) {
      if (model_.FindLink(name) == nullptr) {
        problems_.Add(model_.file, std::string("robot.") + key, "the model has no link '" + name + "'");
      } else {
        *X = X_R_.at(name);
      }
    }
  }

  // The track: the left wheel to the left of the right one.
  void Track() {
    const Eigen::Vector3d pl = X_R_.at(model_.FindJoint(spec_.left_wheel_joint)->child).translation();
    const Eigen::Vector3d pr = X_R_.at(model_.FindJoint(spec_.right_wheel_joint)->child).translation();
    plan_.track_m = (pl - pr).norm();
    if (!(plan_.track_m > 0) || pl.y() <= pr.y()) {
      throw ConfigError(model_.file, "robot.left_wheel_joint",
                        "the left wheel must lie to the left (+y) of the right wheel in the root frame");
    }
  }

  // Geometry the controller and sensors use.
  void Geometry() {
    double low = INFINITY, front = -INFINITY, top = -INFINITY, radius = 0;
    for (const BodyPlan& b : plan_.bodies) {
      const Eigen::Isometry3d X_RB = b.X_RG * b.X_GB;
      for (const BodyPlan::Collision& c : b.collisions) {
        const Eigen::Isometry3d X_RS = X_RB * c.X_BS;
        low = std::min(low, LowestZ(c.shape, X_RS));
        for (int k = 0; k < 8; ++k) {
          const double a = k * 3.14159265358979323846 / 4;
          radius = std::max(radius, Extent(c.shape, X_RS, Eigen::Vector3d(std::cos(a), std::sin(a), 0)));
        }
        if (&b == &plan_.bodies[0]) {
          front = std::max(front, Extent(c.shape, X_RS, Eigen::Vector3d::UnitX()));
          top = std::max(top, Extent(c.shape, X_RS, Eigen::Vector3d::UnitZ()));
        }
      }
    }
    plan_.spawn_height_m = -low;
    plan_.front_x_m = front;
    plan_.sensor_height_m = 0.5 * (top + low);  // half-way up the chassis
    plan_.radius_m = radius;
  }

  const RobotModel& model_;
  const PhysicsSpec& spec_;
  const std::map<std::string, Eigen::Isometry3d> X_R_;  // link poses, joints at zero
  const bool surface_;
  std::map<std::string, const Link*> link_of_;
  std::map<std::string, const Joint*> parent_joint_;
  std::map<std::string, std::vector<const Joint*>> child_joints_;
  std::map<std::string, int> body_of_;
  Diagnostics problems_;
  RobotPlan plan_;
};

}  // namespace

RobotPlan PlanRobot(const RobotModel& model, const PhysicsSpec& spec) { return RobotPlanner(model, spec).Plan(); }

namespace {
btCollisionShape* MakeShape(const Shape& s, ShapeStore& store) {
  std::unique_ptr<btCollisionShape> shape;
  switch (s.kind) {
    case Shape::Kind::kBox: shape = std::make_unique<btBoxShape>(ToBt(Eigen::Vector3d(0.5 * s.box_size))); break;
    case Shape::Kind::kCylinder:
      shape = std::make_unique<btCylinderShapeZ>(btVector3(s.radius, s.radius, 0.5 * s.length));
      break;
    case Shape::Kind::kSphere: shape = std::make_unique<btSphereShape>(s.radius); break;
    case Shape::Kind::kMesh: break;
  }
  FORMICA_THROW_UNLESS(shape != nullptr, static_cast<int>(s.kind));
  // Small margins: Bullet's default 4 cm is as large as the parts themselves.
  if (s.kind != Shape::Kind::kSphere) shape->setMargin(0.002);
  store.shapes.push_back(std::move(shape));
  return store.shapes.back().get();
}

// A body's only shape without a compound around it, where its placement allows:
// centred on the body origin and turned by a signed axis permutation (a wheel's
// cylinder turned onto y, say). Compounds cost a second collision dispatch per pair.
btCollisionShape* DirectShape(const BodyPlan::Collision& c, ShapeStore& store) {
  if (c.X_BS.translation().norm() > 1e-12) return nullptr;
  const Eigen::Matrix3d R = c.X_BS.linear();
  const Eigen::Matrix3d A = R.cwiseAbs();
  if ((A - A.array().round().matrix()).cwiseAbs().maxCoeff() > 1e-12) return nullptr;  // not a permutation
  std::unique_ptr<btCollisionShape> shape;
  switch (c.shape.kind) {
    case Shape::Kind::kSphere: shape = std::make_unique<btSphereShape>(c.shape.radius); break;
    case Shape::Kind::kBox: shape = std::make_unique<btBoxShape>(ToBt(Eigen::Vector3d(A * (0.5 * c.shape.box_size)))); break;
    case Shape::Kind::kCylinder: {
      const double r = c.shape.radius, h = 0.5 * c.shape.length;
      const Eigen::Vector3d axis = A.col(2);  // the cylinder's z axis in the body frame
      if (axis.x() > 0.5) shape = std::make_unique<btCylinderShapeX>(btVector3(h, r, r));
      else if (axis.y() > 0.5) shape = std::make_unique<btCylinderShape>(btVector3(r, h, r));
      else shape = std::make_unique<btCylinderShapeZ>(btVector3(r, r, h));
      break;
    }
    case Shape::Kind::kMesh: return nullptr;
  }
  if (c.shape.kind != Shape::Kind::kSphere) shape->setMargin(0.002);
  store.shapes.push_back(std::move(shape));
  return store.shapes.back().get();
}

// A rotation taking z onto the unit vector a (hinge frames have their axis on z).
Eigen::Matrix3d ZOnto(const Eigen::Vector3d& a) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), a).toRotationMatrix();
}
}  // namespace

int RobotCollisionMask(const PhysicsSpec& spec) {
  const int floor = spec.robot_floor == RobotFloor::kPlane ? kGroupRobotFloor : kGroupFloor;
  return floor | kGroupFence | kGroupRobot | kGroupSensor;
}

RobotBodies BuildRobot(const RobotPlan& plan, const PhysicsSpec& spec, const Eigen::Isometry3d& X_WR,
                       int user_index, btDiscreteDynamicsWorld& world, ShapeStore& store) {
  RobotBodies out;
  for (std::size_t i = 0; i < plan.bodies.size(); ++i) {
    const BodyPlan& b = plan.bodies[i];
    btCollisionShape* shape = b.collisions.size() == 1 ? DirectShape(b.collisions[0], store) : nullptr;
    if (shape == nullptr) {
      auto compound = std::make_unique<btCompoundShape>(false, static_cast<int>(b.collisions.size()));
      for (const BodyPlan::Collision& c : b.collisions) compound->addChildShape(ToBt(c.X_BS), MakeShape(c.shape, store));
      shape = compound.get();
      store.shapes.push_back(std::move(compound));
    }
    const btVector3 inertia = ToBt(b.inertia_diag);
    btRigidBody::btRigidBodyConstructionInfo info(b.mass, nullptr, shape, inertia);
    info.m_startWorldTransform = ToBt(X_WR * b.X_RG * b.X_GB);
    const bool is_wheel = spec.wheels == WheelModel::kHinged &&
                          (static_cast<int>(i) == plan.left_wheel || static_cast<int>(i) == plan.right_wheel);
    info.m_friction = is_wheel ? spec.wheel_friction : spec.body_friction;
    info.m_restitution = 0;
    auto* body = new btRigidBody(info);
    body->setActivationState(DISABLE_DEACTIVATION);
    body->setUserIndex(user_index);
    world.addRigidBody(body, kGroupRobot, RobotCollisionMask(spec));
    out.bodies.push_back(body);
  }
  for (std::size_t i = 1; i < plan.bodies.size(); ++i) {
    const BodyPlan& b = plan.bodies[i];
    const BodyPlan& p = plan.bodies[static_cast<std::size_t>(b.parent)];
    const Eigen::Matrix3d Q = ZOnto(b.joint->axis);
    // The joint frame J is the child link frame G at zero position.
    Eigen::Isometry3d X_GJ = Eigen::Isometry3d::Identity();
    X_GJ.linear() = Q;
    const Eigen::Isometry3d X_PJ = p.X_RG.inverse() * b.X_RG * X_GJ;  // in the parent's link frame
    const btTransform in_a = ToBt(p.X_GB.inverse() * X_PJ);
    const btTransform in_b = ToBt(b.X_GB.inverse() * X_GJ);
    auto* hinge = new btHingeConstraint(*out.bodies[static_cast<std::size_t>(b.parent)], *out.bodies[i], in_a, in_b);
    if (b.joint->type == Joint::Type::kRevolute) hinge->setLimit(b.joint->lower, b.joint->upper);
    world.addConstraint(hinge, true);
    if (static_cast<int>(i) == plan.left_wheel) out.left = hinge;
    if (static_cast<int>(i) == plan.right_wheel) out.right = hinge;
  }
  return out;
}

std::vector<StartPose> StartPoses(const Vec2& nest_W, double nest_radius_m, double robot_radius_m, int robots) {
  constexpr double kPi = std::numbers::pi;
  constexpr double kTwoPi = 2 * kPi;
  std::vector<StartPose> out;
  out.reserve(static_cast<std::size_t>(std::max(robots, 0)));
  const double spacing = 2 * robot_radius_m + 0.1;
  int placed = 0;
  for (int ring = 0; placed < robots; ++ring) {
    const double radius = nest_radius_m + robot_radius_m + 0.05 + ring * spacing;
    const int fit = std::max(1, static_cast<int>(kTwoPi * radius / spacing));
    const int here = std::min(fit, robots - placed);
    for (int j = 0; j < here; ++j, ++placed) {
      const double a = kTwoPi * j / here + (ring % 2) * kPi / here;
      const Vec2 p = nest_W + radius * Vec2(std::cos(a), std::sin(a));
      out.push_back({p.x(), p.y(), a});
    }
  }
  return out;
}

void CheckStart(const WorldSpec& world, const ConfigNode& root, const PhysicsSpec& spec, const RobotPlan& plan) {
  Diagnostics problems;
  const double half = 0.5 * world.arena.size_m;
  if (world.arena.size_m > kMaxPhysicsArenaM) {
    problems.Add(LocationOf(root, "arena.size_m"), "arena.size_m",
                          "the physics world's arena is at most " + FormatDouble(kMaxPhysicsArenaM) + " m a side (got " +
                              FormatDouble(world.arena.size_m) + ")");
  }
  if (world.robots > kMaxPhysicsRobots) {
    problems.Add(LocationOf(root, "robots.count"), "robots.count",
                          "the physics world runs at most " + std::to_string(kMaxPhysicsRobots) + " robots (got " +
                              std::to_string(world.robots) + ")");
  }
  problems.ThrowIfAny();

  const Vec2 nest = world.arena.CellToWorld(world.arena.nest);
  const double reach = std::max(std::fabs(nest.x()), std::fabs(nest.y())) + spec.nest_radius_m;
  if (reach > half) {
    // Blamed on the radius where a nest of the default radius would fit at that cell.
    const bool radius = std::max(std::fabs(nest.x()), std::fabs(nest.y())) + PhysicsSpec().nest_radius_m <= half;
    const std::string key = radius ? "physics.nest_radius_m" : "nest.cell";
    problems.Add(LocationOf(root, key), key,
                          "the nest disc (radius " + FormatDouble(spec.nest_radius_m) + " m at (" + FormatDouble(nest.x()) +
                              ", " + FormatDouble(nest.y()) + ") m) reaches " + FormatDouble(reach) +
                              " m from the centre, beyond the fence at " + FormatDouble(half) + " m (nest.cell and physics.nest_radius_m)");
  }
  const double r = plan.radius_m;
  const std::vector<StartPose> poses = StartPoses(nest, spec.nest_radius_m, r, world.robots);
  for (std::size_t i = 0; i < poses.size() && problems.empty(); ++i) {
    const double out = std::max(std::fabs(poses[i].x), std::fabs(poses[i].y)) + r;
    if (out > half) {
      problems.Add(LocationOf(root, "robots.count"), "robots.count",
                            std::to_string(world.robots) + " robots do not fit around the nest: robot " +
                                std::to_string(i) + " would start at (" + FormatDouble(poses[i].x) + ", " +
                                FormatDouble(poses[i].y) + ") m, its footprint (radius " + FormatDouble(r) +
                                " m) beyond the fence at " + FormatDouble(half) + " m (see also nest.cell, arena.size_m)");
    }
  }
  // Every pair (at most 1000 robots: half a million pairs, once per world).
  for (std::size_t i = 0; i < poses.size() && problems.empty(); ++i) {
    for (std::size_t j = i + 1; j < poses.size(); ++j) {
      const double d = std::hypot(poses[i].x - poses[j].x, poses[i].y - poses[j].y);
      if (d < 2 * r) {
        problems.Add(LocationOf(root, "robots.count"), "robots.count",
                              "robots " + std::to_string(i) + " and " + std::to_string(j) + " would start " +
                                  FormatDouble(d) + " m apart, closer than two footprint radii (" +
                                  FormatDouble(2 * r) + " m)");
        break;
      }
    }
  }
  problems.ThrowIfAny();
}

namespace {
// robot.model: a path relative to the world file, or package://NAME/PATH, NAME/PATH in the
// model search path (core/data_dir.h). The file must exist.
std::string ResolveModelFile(const ConfigNode& m) {
  const std::string text = m.AsString();
  const std::string package = "package://";
  if (text.rfind(package, 0) == 0) {
    std::string tried;
    for (const std::string& d : ModelSearchPath()) {
      const std::filesystem::path p = std::filesystem::path(d) / text.substr(package.size());
      if (std::filesystem::is_regular_file(p)) return p.lexically_normal().string();
      tried += (tried.empty() ? "" : ", ") + p.string();
    }
    m.Fail("robot model '" + text + "' is in no folder of the model search path (FORMICA_MODEL_PATH, then the "
           "shipped models)" + (tried.empty() ? std::string(": the path is empty") : ": tried " + tried));
  }
  std::filesystem::path p = text;
  if (p.is_relative()) p = std::filesystem::path(m.file()).parent_path() / p;
  const std::string file = p.lexically_normal().string();
  if (!std::filesystem::is_regular_file(file)) m.Fail("robot model '" + file + "' does not exist");
  return file;
}
}  // namespace

void DeclareRobotModelKeys(PhysicsSchema& s) {
  s.Custom({"robot.model", KeyType::kPath, "", {}, {}, "required", {},
            "the robot's URDF, relative to the world file, or package://NAME/PATH in the model search path "
            "(FORMICA_MODEL_PATH, then the shipped models)",
            true},
           [](const ConfigNode& n, PhysicsSpec& p) { p.model_file = ResolveModelFile(n); });
  s.String("robot.left_wheel_joint", &PhysicsSpec::left_wheel_joint, "the left driven wheel's continuous joint");
  s.String("robot.right_wheel_joint", &PhysicsSpec::right_wheel_joint, "the right driven wheel's continuous joint");
  s.String("robot.camera_link", &PhysicsSpec::camera_link, "the down camera's link (+x is the optical axis)");
  s.String("robot.carry_link", &PhysicsSpec::carry_link, "where a carried tag is held");
  s.Number("robot.wheel_friction", &PhysicsSpec::wheel_friction, "", Interval::OpenClosed(0, 10),
           "Coulomb friction of the wheels");
  s.Number("robot.body_friction", &PhysicsSpec::body_friction, "", Interval::Closed(0, 10),
           "friction of the chassis and its passive caster");
}

}  // namespace formica::physics
