// The Bullet world of one physics evaluation: building it, stepping it, contacts,
// carrying, poses and health (see physics_world.h).
#include "physics/physics_world.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include <btBulletDynamicsCommon.h>

#include "physics/frames.h"
#include "physics/metrics.h"
#include "physics/render_scene.h"
#include "physics/physics_keys.h"

namespace formica::physics {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2 * kPi;
constexpr int kFenceIndex = -2;
constexpr int kFloorIndex = -1;
constexpr int kTagIndex = -3;
// Bullet's hinge angle and motor velocity are those of the parent relative to the
// child about the joint axis; the URDF's joint position is the child's relative to
// the parent, so both change sign.
constexpr double kJointSign = -1.0;

double Wrap(double a) { return std::remainder(a, kTwoPi); }

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

// The dynamics world, adding the time of its collision detection and its constraint
// solver to a PhaseTimes where one is set (physics_bench's split), and driving the
// surface wheels' contacts before each solve (physics.wheels: surface).
class TimedWorld final : public btDiscreteDynamicsWorld {
 public:
  using btDiscreteDynamicsWorld::btDiscreteDynamicsWorld;
  PhaseTimes* times = nullptr;
  PhysicsWorld* surface_wheels = nullptr;  // set: its wheel contacts are driven before each solve
  void performDiscreteCollisionDetection() override {
    const Clock::time_point t0 = times ? Clock::now() : Clock::time_point();
    btDiscreteDynamicsWorld::performDiscreteCollisionDetection();
    if (times) times->collision_s += Since(t0);
  }

 protected:
  void solveConstraints(btContactSolverInfo& info) override {
    const Clock::time_point t0 = times ? Clock::now() : Clock::time_point();
    if (surface_wheels) surface_wheels->DriveSurfaceWheels();
    btDiscreteDynamicsWorld::solveConstraints(info);
    if (times) times->solver_s += Since(t0);
  }
};

namespace {

// Closest hit of a range ray that ignores the robot's own bodies.
struct RayHit : btCollisionWorld::ClosestRayResultCallback {
  RayHit(const btVector3& from, const btVector3& to, int self) : ClosestRayResultCallback(from, to), self_(self) {
    m_collisionFilterGroup = kGroupSensor;
    m_collisionFilterMask = kGroupRobot | kGroupFence;
  }
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    const auto* o = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    if (o->getUserIndex() == self_) return false;
    return ClosestRayResultCallback::needsCollision(proxy);
  }
  int self_;
};

}  // namespace

PhysicsWorld::PhysicsWorld(const WorldSpec& world, const PhysicsSpec& spec, const RobotPlan& plan,
                           const std::vector<Vec2>& tag_points, const std::vector<StartPose>& starts,
                           PhysicsMetrics& metrics)
    : world_(world), spec_(spec), plan_(plan), metrics_(metrics), nest_W_(world.arena.CellToWorld(world.arena.nest)) {
  steps_per_period_ = static_cast<int>(std::lround(1.0 / (spec_.control_rate_hz * spec_.time_step_s)));
  config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
  dynamics_ = std::make_unique<TimedWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(), config_.get());
  dynamics_->setGravity(btVector3(0, 0, -spec_.gravity_m_s2));
  dynamics_->getSolverInfo().m_numIterations = spec_.solver_iterations;
  // Sleeping tags keep their bounds: only moving bodies need theirs updated.
  dynamics_->setForceUpdateAllAabbs(false);
  // Two friction directions per contact: with one, a cylinder wheel's contact
  // jitter turns the robot (measured: 0.14 rad of yaw drift in 6 s of straight driving
  // with equal wheel speeds, against 0.01 rad with two).
  dynamics_->getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  if (spec_.wheels == WheelModel::kSurface) {
    // Friction directions set per contact (the wheels'), the others' worked out each step.
    dynamics_->getSolverInfo().m_solverMode |= SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;
    static_cast<TimedWorld*>(dynamics_.get())->surface_wheels = this;
  }
  // Joint error correction: the chassis (1.9 kg) hangs on 0.1 kg wheels through
  // hinges, and Bullet's default 0.2 lets it sag 5 mm below its axles (measured);
  // 0.8 keeps it within 2 mm.
  dynamics_->getSolverInfo().m_erp = spec_.joint_erp;
  dynamics_->getSolverInfo().m_erp2 = spec_.contact_erp;

  const double half = 0.5 * world_.arena.size_m;
  auto add_static = [&](btCollisionShape* shape, const btVector3& at, int group, int index, double friction) {
    btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, shape);
    info.m_startWorldTransform.setIdentity();
    info.m_startWorldTransform.setOrigin(at);
    info.m_friction = friction;
    auto* b = new btRigidBody(info);
    b->setUserIndex(index);
    const int mask = group == kGroupFence ? -1 : group == kGroupRobotFloor ? kGroupRobot : (-1 & ~kGroupSensor);
    dynamics_->addRigidBody(b, group, mask);
  };
  // The floor: a thick box (a plane let thin falling tags through it). Where the robots
  // meet a plane instead (physics.robot_floor: its contacts skip the general convex test
  // of a cylinder against a box), the box meets tags only.
  floor_shape_ = std::make_unique<btBoxShape>(btVector3(half + 1, half + 1, 0.5));
  add_static(floor_shape_.get(), btVector3(0, 0, -0.5), kGroupFloor, kFloorIndex, spec_.floor_friction);
  if (spec_.robot_floor == RobotFloor::kPlane) {
    plane_shape_ = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0);
    add_static(plane_shape_.get(), btVector3(0, 0, 0), kGroupRobotFloor, kFloorIndex, spec_.floor_friction);
  }
  const double t = 0.05, h = 0.5 * spec_.fence_height_m;
  fence_x_shape_ = std::make_unique<btBoxShape>(btVector3(half + 2 * t, t, h));
  fence_y_shape_ = std::make_unique<btBoxShape>(btVector3(t, half + 2 * t, h));
  add_static(fence_x_shape_.get(), btVector3(0, half + t, h), kGroupFence, kFenceIndex, 0.3);
  add_static(fence_x_shape_.get(), btVector3(0, -half - t, h), kGroupFence, kFenceIndex, 0.3);
  add_static(fence_y_shape_.get(), btVector3(half + t, 0, h), kGroupFence, kFenceIndex, 0.3);
  add_static(fence_y_shape_.get(), btVector3(-half - t, 0, h), kGroupFence, kFenceIndex, 0.3);

  // Tags: thin boxes lying flat. Bullet integrates every dynamic body on every step,
  // asleep or not, so a tag at rest is a static body ("frozen"): it becomes dynamic
  // when a gripper takes it and static again once it has come to rest (Freeze).
  const TagSpec& ts = spec_.tag;
  tag_shape_ = std::make_unique<btBoxShape>(btVector3(0.5 * ts.size_m, 0.5 * ts.size_m, 0.5 * ts.thickness_m));
  tag_shape_->setMargin(ts.margin_m);
  for (std::size_t k = 0; k < tag_points.size(); ++k) {
    btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, tag_shape_.get());
    info.m_startWorldTransform.setIdentity();
    info.m_startWorldTransform.setOrigin(btVector3(tag_points[k].x(), tag_points[k].y(), 0.5 * ts.thickness_m));
    info.m_friction = ts.friction;
    auto* b = new btRigidBody(info);
    b->setUserIndex(kTagIndex);
    b->setUserIndex2(static_cast<int>(k));
    dynamics_->addRigidBody(b, kGroupTag, kGroupFloor | kGroupFence | kGroupTag);
    PhysicsTag tag;
    tag.body = b;
    tag.p_W = tag_points[k];
    tags_.push_back(tag);
  }

  // The robots, in order (each robot's number marks its bodies for the contacts).
  const int n = static_cast<int>(starts.size());
  robots_.resize(starts.size());
  for (int i = 0; i < n; ++i) {
    const StartPose& s = starts[static_cast<std::size_t>(i)];
    robots_[static_cast<std::size_t>(i)].bodies =
        BuildRobot(plan_, spec_, PlanarPose(s.x, s.y, plan_.spawn_height_m, s.yaw), i, *dynamics_, shapes_);
  }
  last_touch_.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(n + 1), -1000000);
}

PhysicsWorld::~PhysicsWorld() {
  if (dynamics_) {
    for (int i = dynamics_->getNumConstraints() - 1; i >= 0; --i) {
      btTypedConstraint* c = dynamics_->getConstraint(i);
      dynamics_->removeConstraint(c);
      delete c;
    }
    for (int i = dynamics_->getNumCollisionObjects() - 1; i >= 0; --i) {
      btCollisionObject* o = dynamics_->getCollisionObjectArray()[i];
      dynamics_->removeCollisionObject(o);
      delete o;
    }
  }
  dynamics_.reset();
}

void PhysicsWorld::set_times(PhaseTimes* times) { static_cast<TimedWorld*>(dynamics_.get())->times = times; }

Eigen::Isometry3d PhysicsWorld::RootPose(int i) const {
  const btRigidBody* chassis = robots_[static_cast<std::size_t>(i)].bodies.bodies[0];
  return FromBt(chassis->getCenterOfMassTransform()) * plan_.bodies[0].X_GB.inverse();
}
Eigen::Isometry3d PhysicsWorld::CarryPose(int i) const { return RootPose(i) * plan_.X_RCarry; }
Eigen::Isometry3d PhysicsWorld::CameraPose(int i) const { return RootPose(i) * plan_.X_RCamera; }
void PhysicsWorld::ChassisTwist(int i, Eigen::Vector3d& w_W, Eigen::Vector3d& v_W) const {
  const btRigidBody* chassis = robots_[static_cast<std::size_t>(i)].bodies.bodies[0];
  const btVector3 w = chassis->getAngularVelocity(), v = chassis->getLinearVelocity();
  const btVector3 c = chassis->getCenterOfMassPosition();
  w_W = Eigen::Vector3d(w.x(), w.y(), w.z());
  v_W = Eigen::Vector3d(v.x(), v.y(), v.z()) - w_W.cross(Eigen::Vector3d(c.x(), c.y(), c.z()));
}

render::SceneState PhysicsWorld::Snapshot() const {
  render::SceneState state;
  state.robots.reserve(robots_.size());
  for (const WorldRobot& r : robots_) {
    std::vector<Eigen::Isometry3d> bodies;
    bodies.reserve(r.bodies.bodies.size());
    for (const btRigidBody* b : r.bodies.bodies) bodies.push_back(FromBt(b->getWorldTransform()));
    state.robots.push_back(std::move(bodies));
  }
  state.tags.reserve(tags_.size());
  for (std::size_t k = 0; k < tags_.size(); ++k) {
    state.tags.push_back({FromBt(tags_[k].body->getWorldTransform()), TagId(static_cast<int>(k))});
  }
  return state;
}

bool PhysicsWorld::InNest(int i) const {
  const Eigen::Vector3d c = CarryPose(i).translation();
  const double lim = spec_.nest_radius_m - 0.5 * spec_.tag.size_m;
  return (Vec2(c.x(), c.y()) - nest_W_).squaredNorm() <= lim * lim;
}

void PhysicsWorld::Place(int i, const Eigen::Isometry3d& X_WR) {
  WorldRobot& r = robots_[static_cast<std::size_t>(i)];
  for (std::size_t b = 0; b < r.bodies.bodies.size(); ++b) {
    btRigidBody* body = r.bodies.bodies[b];
    body->setCenterOfMassTransform(ToBt(X_WR * plan_.bodies[b].X_RG * plan_.bodies[b].X_GB));
    body->setLinearVelocity(btVector3(0, 0, 0));
    body->setAngularVelocity(btVector3(0, 0, 0));
  }
  if (r.carrying) {
    btRigidBody* tag = tags_[static_cast<std::size_t>(r.tag)].body;
    tag->setCenterOfMassTransform(ToBt(CarryPose(i)));
    tag->setLinearVelocity(btVector3(0, 0, 0));
    tag->setAngularVelocity(btVector3(0, 0, 0));
  }
  for (int w = 0; w < 2; ++w) {
    btHingeConstraint* hinge = w == 0 ? r.bodies.left : r.bodies.right;
    r.raw_angle[w] = hinge ? kJointSign * hinge->getHingeAngle() : 0;
    r.wheel_angle[w] = 0;
  }
}

void PhysicsWorld::SetWheelSpeeds(int i, double left_rad_s, double right_rad_s) {
  WorldRobot& r = robots_[static_cast<std::size_t>(i)];
  if (spec_.wheels == WheelModel::kSurface) {
    r.wheel_speed[0] = left_rad_s;
    r.wheel_speed[1] = right_rad_s;
    return;
  }
  const double dt = spec_.time_step_s;
  r.bodies.left->enableAngularMotor(true, kJointSign * left_rad_s, plan_.left_max_torque * dt);
  r.bodies.right->enableAngularMotor(true, kJointSign * right_rad_s, plan_.right_max_torque * dt);
}

bool PhysicsWorld::RayTest(const btVector3& from, const btVector3& to, int self, double& fraction) const {
  RayHit hit(from, to, self);
  dynamics_->rayTest(from, to, hit);
  if (!hit.hasHit()) return false;
  fraction = hit.m_closestHitFraction;
  return true;
}

void PhysicsWorld::Step() {
  const double dt = spec_.time_step_s;
  const int n = static_cast<int>(robots_.size());
  dynamics_->stepSimulation(dt, 0, dt);
  // Wheel angles, unwrapped every step (a wheel turns far less than pi per step).
  for (WorldRobot& r : robots_) {
    for (int w = 0; w < 2; ++w) {
      if (spec_.wheels == WheelModel::kSurface) {  // the motor's own turning
        r.wheel_angle[w] += r.wheel_speed[w] * dt;
        continue;
      }
      const double a = kJointSign * (w == 0 ? r.bodies.left : r.bodies.right)->getHingeAngle();
      r.wheel_angle[w] += Wrap(a - r.raw_angle[w]);
      r.raw_angle[w] = a;
    }
  }
  // Contact onsets, robot-robot pairs and robot-fence: a pair that touches after
  // a full control period apart (contacts that flicker within one are one collision).
  ++step_;
  const int m = dispatcher_->getNumManifolds();
  for (int k = 0; k < m; ++k) {
    const btPersistentManifold* pm = dispatcher_->getManifoldByIndexInternal(k);
    if (pm->getNumContacts() == 0) continue;
    const int a = pm->getBody0()->getUserIndex(), b = pm->getBody1()->getUserIndex();
    std::size_t slot;
    if (a >= 0 && b >= 0 && a != b) {
      slot = static_cast<std::size_t>(std::min(a, b) * n + std::max(a, b));
    } else if ((a >= 0 && b == kFenceIndex) || (b >= 0 && a == kFenceIndex)) {
      slot = static_cast<std::size_t>(n * n + std::max(a, b));
    } else {
      continue;
    }
    if (step_ - last_touch_[slot] > steps_per_period_) {
      const bool robots = slot < static_cast<std::size_t>(n * n);
      (robots ? metrics_.robot_collisions : metrics_.fence_collisions)++;
      if (metrics_.trace) {
        const int r = a >= 0 ? a : b;
        const Eigen::Vector3d p = RootPose(r).translation();
        metrics_.trace->Event(static_cast<double>(step_) * spec_.time_step_s, r,
                              robots ? TraceEventKind::kRobotCollision : TraceEventKind::kFenceCollision,
                              Vec2(p.x(), p.y()), Vec2(NAN, NAN), -1, NAN, robots ? (r == a ? b : a) : -1);
      }
    }
    last_touch_[slot] = step_;
  }
}

void PhysicsWorld::DriveSurfaceWheels() {
  const double mu = spec_.wheel_friction * spec_.floor_friction;
  const int m = dispatcher_->getNumManifolds();
  for (int k = 0; k < m; ++k) {
    btPersistentManifold* pm = dispatcher_->getManifoldByIndexInternal(k);
    const int a = pm->getBody0()->getUserIndex(), b = pm->getBody1()->getUserIndex();
    const bool robot_a = a >= 0 && b == kFloorIndex, robot_b = b >= 0 && a == kFloorIndex;
    for (int c = 0; c < pm->getNumContacts(); ++c) {
      btManifoldPoint& cp = pm->getContactPoint(c);
      cp.m_contactPointFlags &= ~BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
      if (!robot_a && !robot_b) continue;
      const WorldRobot& r = robots_[static_cast<std::size_t>(robot_a ? a : b)];
      const int part = robot_a ? cp.m_index0 : cp.m_index1;
      const int w = part == plan_.left_wheel_shape ? 0 : part == plan_.right_wheel_shape ? 1 : -1;
      if (w < 0) continue;
      // The chassis' point over the contact moves at the wheel's surface speed along
      // the wheel's heading (axis x up), and not along its axis, unless it slips.
      const btRigidBody* chassis = r.bodies.bodies[0];
      const btTransform& X_WB = chassis->getCenterOfMassTransform();
      const btVector3 up = robot_a ? cp.m_normalWorldOnB : -cp.m_normalWorldOnB;
      const btVector3 axis = X_WB.getBasis() * ToBt(w == 0 ? plan_.left_axis_B : plan_.right_axis_B);
      btVector3 ahead = axis.cross(up);
      if (ahead.length2() < 1e-12) continue;  // a wheel on its side: plain friction
      ahead.normalize();
      const btVector3 side = ahead.cross(cp.m_normalWorldOnB).normalized();
      cp.m_lateralFrictionDir1 = ahead;
      cp.m_lateralFrictionDir2 = side;
      // The target: the chassis' point over the contact moves at the rim's rolling
      // speed along the heading and not at all along the axis (a rigid wheel that does
      // not slip: its point on the floor stands still, and the chassis' point there moves
      // by the wheel's turning about its hub, r x speed, at every point of the tread; the
      // tread's points disagree while the chassis yaws, and friction settles it: scrub).
      // Relative velocity A - B along each direction: + for the robot as A.
      cp.m_contactMotion1 = (robot_a ? 1 : -1) * r.wheel_speed[w] * plan_.wheel_radius_m;
      cp.m_contactMotion2 = 0;
      cp.m_combinedFriction = mu;
      cp.m_contactPointFlags |= BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
    }
  }
}

void PhysicsWorld::Attach(int i, int k) {
  WorldRobot& r = robots_[static_cast<std::size_t>(i)];
  PhysicsTag& t = tags_[static_cast<std::size_t>(k)];
  FORMICA_THROW_UNLESS(!r.carrying && t.available, i, k);
  // The gripper lifts the tag to the carry point and holds it there.
  btRigidBody* chassis = r.bodies.bodies[0];
  const Eigen::Isometry3d X_WCarry = CarryPose(i);
  SetTagDynamic(k, true);
  t.body->setCenterOfMassTransform(ToBt(X_WCarry));
  t.body->setLinearVelocity(chassis->getLinearVelocity());
  t.body->setAngularVelocity(btVector3(0, 0, 0));
  t.body->forceActivationState(DISABLE_DEACTIVATION);
  const Eigen::Isometry3d X_BW = FromBt(chassis->getCenterOfMassTransform()).inverse();
  // Held in the gripper it touches nothing (dragged through the nest's pile of
  // delivered tags it would keep the pile awake and scatter it).
  // Re-added so the broadphase forgets its pairs (a mask changed in place keeps them).
  dynamics_->removeRigidBody(t.body);
  dynamics_->addRigidBody(t.body, kGroupTag, 0);
  auto* c = new btFixedConstraint(*chassis, *t.body, ToBt(X_BW * X_WCarry), btTransform::getIdentity());
  dynamics_->addConstraint(c, true);
  r.carry = c;
  r.carrying = true;
  r.tag = k;
  t.available = false;
  t.carried = true;
}

void PhysicsWorld::SetTagDynamic(int k, bool dynamic) {
  PhysicsTag& t = tags_[static_cast<std::size_t>(k)];
  if (t.dynamic == dynamic) return;
  // A body changes between the static and dynamic lists only by leaving the world.
  dynamics_->removeRigidBody(t.body);
  if (dynamic) {
    btVector3 inertia;
    tag_shape_->calculateLocalInertia(spec_.tag.mass_kg, inertia);
    t.body->setMassProps(spec_.tag.mass_kg, inertia);
    t.body->setSleepingThresholds(0.01, 0.1);  // m/s, rad/s: at rest, not merely slow
    t.body->setCollisionFlags(t.body->getCollisionFlags() & ~btCollisionObject::CF_STATIC_OBJECT);
  } else {
    t.body->setMassProps(0, btVector3(0, 0, 0));
    t.body->setCollisionFlags(t.body->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
    t.body->setLinearVelocity(btVector3(0, 0, 0));
    t.body->setAngularVelocity(btVector3(0, 0, 0));
  }
  t.body->updateInertiaTensor();
  dynamics_->addRigidBody(t.body, kGroupTag, kGroupFloor | kGroupFence | kGroupTag);
  t.dynamic = dynamic;
  if (dynamic) {
    loose_.push_back(k);
  } else {
    loose_.erase(std::remove(loose_.begin(), loose_.end(), k), loose_.end());
  }
}

void PhysicsWorld::Freeze() {
  for (std::size_t j = loose_.size(); j-- > 0;) {
    const int k = loose_[j];
    const PhysicsTag& t = tags_[static_cast<std::size_t>(k)];
    // At rest for half a second (Bullet's island sleeping can wait for ever on a pile
    // that touches a moving body), or asleep: static again.
    if (!t.carried && (t.body->getActivationState() == ISLAND_SLEEPING || t.body->getDeactivationTime() >= 0.5)) {
      SetTagDynamic(k, false);
    }
  }
}

void PhysicsWorld::Release(int i) {
  WorldRobot& r = robots_[static_cast<std::size_t>(i)];
  if (!r.carrying) return;
  dynamics_->removeConstraint(r.carry);
  delete r.carry;
  r.carry = nullptr;
  PhysicsTag& t = tags_[static_cast<std::size_t>(r.tag)];
  t.carried = false;
  t.delivered = InNest(i);
  // Re-added with its full mask: changing the mask in place would not make the
  // broadphase pair it with the floor it already overlaps, and it fell through
  // (seen: 7 of 60 evaluations failed so, a tag in free fall for one control period).
  dynamics_->removeRigidBody(t.body);
  dynamics_->addRigidBody(t.body, kGroupTag, kGroupFloor | kGroupFence | kGroupTag);
  t.body->setDeactivationTime(0);
  // The gripper lets go of it flat, just above the floor, where it is held.
  const Eigen::Isometry3d X_WT = FromBt(t.body->getCenterOfMassTransform());
  t.body->setCenterOfMassTransform(ToBt(PlanarPose(X_WT.translation().x(), X_WT.translation().y(),
                                                   std::max(X_WT.translation().z(), 0.5 * spec_.tag.thickness_m + 0.002),
                                                   Yaw(X_WT))));
  t.body->setLinearVelocity(btVector3(0, 0, 0));
  t.body->setAngularVelocity(btVector3(0, 0, 0));
  t.body->forceActivationState(ACTIVE_TAG);
  t.body->activate(true);
  if (!t.delivered) {
    // Dropped outside the nest: a resource again once it lies where it fell (tests only).
    const btVector3 o = t.body->getCenterOfMassPosition();
    t.p_W = Vec2(o.x(), o.y());
    t.available = true;
  }
  r.carrying = false;
  r.tag = -1;
}

void PhysicsWorld::MarkRead(int k) {
  PhysicsTag& t = tags_[static_cast<std::size_t>(k)];
  FORMICA_THROW_UNLESS(t.available && !t.read, k);
  t.read = true;  // nothing else changes: the body stays static where it lies
}

std::string PhysicsWorld::Health(double time_s) const {
  const double half = 0.5 * world_.arena.size_m;
  for (int i = 0; i < robot_count(); ++i) {
    const Eigen::Isometry3d X = RootPose(i);
    const Eigen::Vector3d p = X.translation();
    const btVector3 v = robots_[static_cast<std::size_t>(i)].bodies.bodies[0]->getLinearVelocity();
    const std::string who = "robot " + std::to_string(i) + " at t = " + FormatDouble(time_s) + " s";
    if (!p.allFinite() || !std::isfinite(v.x()) || !std::isfinite(v.y()) || !std::isfinite(v.z())) {
      return who + ": non-finite state (physics blow-up)";
    } else if (X.linear()(2, 2) < 0.5) {
      return who + ": flipped over (up axis z = " + FormatDouble(X.linear()(2, 2)) + ")";
    } else if (std::fabs(p.x()) > half + 0.5 || std::fabs(p.y()) > half + 0.5 || p.z() < -0.5) {
      return who + ": left the arena at (" + FormatDouble(p.x()) + ", " + FormatDouble(p.y()) + ", " +
             FormatDouble(p.z()) + ")";
    }
  }
  for (int k : loose_) {
    const btVector3 p = tags_[static_cast<std::size_t>(k)].body->getCenterOfMassPosition();
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()) || p.z() < -0.05) {
      return "tag " + std::to_string(k) + " at t = " + FormatDouble(time_s) + " s: fell through the floor (z = " +
             FormatDouble(p.z()) + ")";
    }
  }
  return "";
}

void DeclareSimulationKeys(PhysicsSchema& s) {
  s.Choice("physics.profile", &PhysicsSpec::profile,
           {{"reference", PhysicsProfile::kReference}, {"fast", PhysicsProfile::kFast}},
           "the simulation's defaults: reference (physics.wheels: hinged, physics.robot_floor: box, physics.time_step_s: "
           "1/60) or fast (surface, plane, 1/30: 4-5x faster, paired fidelity in docs/physics-world.md); keys given "
           "beside it override it")
      .Then(ApplyProfile);
  s.Number("physics.time_step_s", &PhysicsSpec::time_step_s, "s", Interval::Closed(kMinTimeStepS, kMaxTimeStepS),
           "fixed physics time step");
  s.Integer("physics.solver_iterations", &PhysicsSpec::solver_iterations, "", 1, 1000,
            "sequential-impulse solver iterations");
  s.Choice("physics.wheels", &PhysicsSpec::wheels, {{"hinged", WheelModel::kHinged}, {"surface", WheelModel::kSurface}},
           "hinged: each driven wheel a rigid body on a motorised hinge (the reference); surface: the wheels are part "
           "of the chassis' rigid body and each wheel's floor contact drives it at the wheel's surface speed, slipping "
           "beyond its friction");
  s.Choice("physics.robot_floor", &PhysicsSpec::robot_floor, {{"box", RobotFloor::kBox}, {"plane", RobotFloor::kPlane}},
           "what the robots' wheels and casters meet: box (the floor's box, the reference) or plane (a plane at the "
           "box's top, a cheaper contact; tags keep the box)");
  s.Number("physics.joint_erp", &PhysicsSpec::joint_erp, "", Interval::OpenClosed(0, 1),
           "share of a joint's error corrected per step");
  s.Number("physics.contact_erp", &PhysicsSpec::contact_erp, "", Interval::OpenClosed(0, 1),
           "share of a contact's penetration corrected per step");
  s.Number("physics.gravity_m_s2", &PhysicsSpec::gravity_m_s2, "m/s^2", Interval::OpenClosed(0, 100), "gravity");
  s.Number("physics.nest_radius_m", &PhysicsSpec::nest_radius_m, "m", Interval::OpenClosed(0, 100),
           "radius of the nest disc at the nest cell's centre");
  s.Number("physics.fence_height_m", &PhysicsSpec::fence_height_m, "m", Interval::Closed(0.01, 10),
           "height of the arena fence");
  s.Number("physics.floor_friction", &PhysicsSpec::floor_friction, "", Interval::Closed(0, 10),
           "Coulomb friction of the floor");
  s.Number("physics.tag.size_m", [](PhysicsSpec& p) -> double& { return p.tag.size_m; }, "m", Interval::Closed(0.01, 1),
           "side of a square tag");
  s.Number("physics.tag.thickness_m", [](PhysicsSpec& p) -> double& { return p.tag.thickness_m; }, "m",
           Interval::Closed(0.001, 0.1), "thickness of a tag");
  s.Number("physics.tag.mass_kg", [](PhysicsSpec& p) -> double& { return p.tag.mass_kg; }, "kg",
           Interval::Closed(kMinMassKg, 10), "mass of a tag");
  s.Number("physics.tag.friction", [](PhysicsSpec& p) -> double& { return p.tag.friction; }, "", Interval::Closed(0, 10),
           "Coulomb friction of a tag");
  s.Number("physics.tag.margin_m", [](PhysicsSpec& p) -> double& { return p.tag.margin_m; }, "m",
           Interval::OpenClosed(0, 0.01), "Bullet collision margin of a tag (inside the box); below half its thickness");
}

}  // namespace formica::physics
