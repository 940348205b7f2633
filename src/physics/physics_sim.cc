#include "physics/physics_sim.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include <btBulletDynamicsCommon.h>

#include "physics/frames.h"
#include "physics/render_scene.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "vision/tag_detector.h"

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
// Heading error below which a turn in place is done, rad.
constexpr double kTurnDone = 0.05;
// Heading error above which a travelling robot stops and turns in place, rad.
constexpr double kTurnInPlace = 0.6;
// Time an avoiding robot drives straight once its way is clear, s.
constexpr double kAvoidHold = 1.0;

double Wrap(double a) { return std::remainder(a, kTwoPi); }

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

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

void NoProfileEnter(const char*) {}
void NoProfileLeave() {}

}  // namespace

const PhysicsData& PhysicsDataOf(const WorldSpec& world) {
  const auto* d = dynamic_cast<const PhysicsData*>(world.engine_data.get());
  FORMICA_THROW_UNLESS(d != nullptr, world.file, world.engine_id);
  return *d;
}

PhysicsSim::PhysicsSim(const WorldSpec& world, const Genome& genome, const EvaluationSeeds& seeds)
    : PhysicsSim(world, genome, seeds, [&] {
        Rng layout_rng(seeds.layout);
        return world.layout->Generate(world.arena, layout_rng);
      }()) {}

PhysicsSim::PhysicsSim(const WorldSpec& world, const Genome& genome, const EvaluationSeeds& seeds,
                       const Layout& layout, const std::vector<Vec2>& tags_at)
    : world_(world),
      data_(PhysicsDataOf(world)),
      spec_(data_.spec),
      plan_(data_.plan),
      cell_m_(world.arena.cell_m()),
      nest_W_(world.arena.CellToWorld(world.arena.nest)) {
  steps_per_period_ = static_cast<int>(std::lround(1.0 / (spec_.control_rate_hz * spec_.time_step_s)));
  periods_ = std::lround(world.duration_s * spec_.control_rate_hz);

  const std::size_t n = static_cast<std::size_t>(world.robots);
  for (std::size_t i = 0; i < n; ++i) {
    motion_.emplace_back(DeriveSeed(seeds.behaviour, StreamTag::kMotion, i));
    encoder_.emplace_back(DeriveSeed(seeds.behaviour, StreamTag::kEncoder, i));
    compass_.emplace_back(DeriveSeed(seeds.behaviour, StreamTag::kCompass, i));
    range_.emplace_back(DeriveSeed(seeds.behaviour, StreamTag::kRange, i));
    detector_.emplace_back(DeriveSeed(seeds.behaviour, StreamTag::kDetector, i));
    noise_.emplace_back(DeriveSeed(seeds.behaviour, StreamTag::kSensorNoise, i));
  }
  BuildWorld(layout, tags_at);
  if (spec_.detector == Detector::kCamera) {
    camera_every_ = static_cast<int>(std::lround(spec_.control_rate_hz / spec_.camera_rate_hz));
    image_seed_ = DeriveSeed(seeds.behaviour, StreamTag::kImage);
    renderer_ = std::make_unique<render::Renderer>(*data_.scene);
    vision::DetectorOptions options;
    options.decimate = spec_.camera_decimate;
    tag_detector_ = std::make_unique<vision::TagDetector>(options);
  }

  TeamContext ctx;
  ctx.robots = world.robots;
  ctx.arena = world.arena;
  ctx.search_step_period_s = cell_m_ / spec_.search_speed_m_s;
  ctx.seed = DeriveSeed(seeds.behaviour, StreamTag::kController);
  team_ = world.controller->MakeTeam(genome, ctx);
  for (std::size_t i = 0; i < n; ++i) {
    PhysicsRobot& r = robots_[i];
    r.search_heading = Wrap(motion_[i].Uniform(0.0, kTwoPi));
    r.compass_bias = spec_.compass_bias_sigma_rad > 0 ? compass_[i].Normal(0.0, spec_.compass_bias_sigma_rad) : 0.0;
  }
}

PhysicsSim::~PhysicsSim() {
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

double PhysicsSim::ArenaHalfInner() const {
  return 0.5 * world_.arena.size_m - plan_.radius_m - 0.05;
}

void PhysicsSim::BuildWorld(const Layout& layout, const std::vector<Vec2>& tags_at) {
  config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
  dynamics_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(), config_.get());
  dynamics_->setGravity(btVector3(0, 0, -spec_.gravity_m_s2));
  dynamics_->getSolverInfo().m_numIterations = spec_.solver_iterations;
  // Sleeping tags keep their bounds: only moving bodies need theirs updated.
  dynamics_->setForceUpdateAllAabbs(false);
  // Two friction directions per contact: with one, a cylinder wheel's contact
  // jitter turns the robot (measured: 0.14 rad of yaw drift in 6 s of straight driving
  // with equal wheel speeds, against 0.01 rad with two).
  dynamics_->getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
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
    dynamics_->addRigidBody(b, group, group == kGroupFence ? -1 : (-1 & ~kGroupSensor));
  };
  // The floor: a thick box (a plane let thin falling tags through it).
  floor_shape_ = std::make_unique<btBoxShape>(btVector3(half + 1, half + 1, 0.5));
  add_static(floor_shape_.get(), btVector3(0, 0, -0.5), kGroupFloor, kFloorIndex, spec_.floor_friction);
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
  std::vector<Vec2> points = tags_at;
  if (points.empty()) {
    for (const Cell& c : layout.resources) points.push_back(world_.arena.CellToWorld(c));
  }
  buckets_ = static_cast<int>(std::ceil(world_.arena.size_m / bucket_m_)) + 1;
  bucket_tags_.assign(static_cast<std::size_t>(buckets_) * static_cast<std::size_t>(buckets_), {});
  for (std::size_t k = 0; k < points.size(); ++k) {
    btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, tag_shape_.get());
    info.m_startWorldTransform.setIdentity();
    info.m_startWorldTransform.setOrigin(btVector3(points[k].x(), points[k].y(), 0.5 * ts.thickness_m));
    info.m_friction = ts.friction;
    auto* b = new btRigidBody(info);
    b->setUserIndex(kTagIndex);
    b->setUserIndex2(static_cast<int>(k));
    dynamics_->addRigidBody(b, kGroupTag, kGroupFloor | kGroupFence | kGroupTag);
    PhysicsTag tag;
    tag.body = b;
    tag.p_W = points[k];
    tags_.push_back(tag);
    const int bx = std::clamp(static_cast<int>((points[k].x() + half) / bucket_m_), 0, buckets_ - 1);
    const int by = std::clamp(static_cast<int>((points[k].y() + half) / bucket_m_), 0, buckets_ - 1);
    bucket_tags_[static_cast<std::size_t>(by * buckets_ + bx)].push_back(static_cast<int>(k));
  }

  // Robots on rings around the nest, facing outwards.
  const int n = world_.robots;
  robots_.resize(static_cast<std::size_t>(n));
  const double spacing = 2 * plan_.radius_m + 0.1;
  int placed = 0;
  for (int ring = 0; placed < n; ++ring) {
    const double radius = spec_.nest_radius_m + plan_.radius_m + 0.05 + ring * spacing;
    const int fit = std::max(1, static_cast<int>(kTwoPi * radius / spacing));
    const int here = std::min(fit, n - placed);
    for (int j = 0; j < here; ++j, ++placed) {
      const double a = kTwoPi * j / here + (ring % 2) * kPi / here;
      const Vec2 p = nest_W_ + radius * Vec2(std::cos(a), std::sin(a));
      PhysicsRobot& r = robots_[static_cast<std::size_t>(placed)];
      r.bodies = BuildRobot(plan_, spec_, PlanarPose(p.x(), p.y(), plan_.spawn_height_m, a), placed, *dynamics_, shapes_);
      r.p_est = p;
      r.yaw_est = Wrap(a);
    }
  }
  last_touch_.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(n + 1), -1000000);
}

Eigen::Isometry3d PhysicsSim::RootPose(int i) const {
  const btRigidBody* chassis = robots_[static_cast<std::size_t>(i)].bodies.bodies[0];
  return FromBt(chassis->getCenterOfMassTransform()) * plan_.bodies[0].X_GB.inverse();
}
Eigen::Isometry3d PhysicsSim::CarryPose(int i) const { return RootPose(i) * plan_.X_RCarry; }
render::SceneState PhysicsSim::Snapshot() const {
  render::SceneState state;
  state.robots.reserve(robots_.size());
  for (const PhysicsRobot& r : robots_) {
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

Eigen::Isometry3d PhysicsSim::CameraPose(int i) const { return RootPose(i) * plan_.X_RCamera; }

render::CameraView PhysicsSim::CameraView(int i) const {
  render::CameraView cam;
  cam.X_WC = CameraPose(i);
  cam.K = render::Intrinsics{spec_.camera_width, spec_.camera_height, spec_.camera_hfov_rad, 0.01, 50};
  return cam;
}

void PhysicsSim::Place(int i, double x, double y, double yaw) {
  PhysicsRobot& r = robots_[static_cast<std::size_t>(i)];
  const Eigen::Isometry3d X_WR = PlanarPose(x, y, plan_.spawn_height_m, yaw);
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
  r.p_est = Vec2(x, y);
  r.yaw_est = Wrap(yaw);
  for (int w = 0; w < 2; ++w) {
    btHingeConstraint* hinge = w == 0 ? r.bodies.left : r.bodies.right;
    r.raw_angle[w] = kJointSign * hinge->getHingeAngle();
    r.wheel_angle[w] = r.encoder_angle[w] = 0;
  }
}

void PhysicsSim::Script(int i, double left_rad_s, double right_rad_s) {
  PhysicsRobot& r = robots_[static_cast<std::size_t>(i)];
  r.mode = PhysicsMode::kScripted;
  r.began = true;
  r.script_left = left_rad_s;
  r.script_right = right_rad_s;
}

void PhysicsSim::SendTo(int i, Vec2 target_W, TripKind kind) {
  PhysicsRobot& r = robots_[static_cast<std::size_t>(i)];
  r.began = true;
  Trip trip;
  trip.kind = kind;
  trip.target_W = target_W;
  StartTrip(i, trip);
}

std::vector<Vec2> PhysicsSim::Footprint(int i) const {
  const Eigen::Isometry3d X_WC = CameraPose(i);
  const double th = std::tan(0.5 * spec_.camera_hfov_rad), tv = std::tan(0.5 * spec_.camera_vfov_rad());
  // Corner rays in the camera link frame: +x optical axis, +y image left, +z image up.
  const double sy[4] = {1, -1, -1, 1}, sz[4] = {1, 1, -1, -1};
  std::vector<Vec2> quad;
  const Eigen::Vector3d o = X_WC.translation();
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d d = X_WC.linear() * Eigen::Vector3d(1, sy[k] * th, sz[k] * tv);
    if (!(d.z() < -1e-9) || !(o.z() > 0)) return {};
    const double s = -o.z() / d.z();
    quad.emplace_back(o.x() + s * d.x(), o.y() + s * d.y());
  }
  return quad;
}

std::vector<int> PhysicsSim::TagsInFootprint(int i) const {
  const std::vector<Vec2> q = Footprint(i);
  std::vector<int> out;
  if (q.empty()) return out;
  double x0 = q[0].x(), x1 = x0, y0 = q[0].y(), y1 = y0;
  for (const Vec2& p : q) {
    x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
  }
  const double half = 0.5 * world_.arena.size_m;
  auto bucket = [&](double v) { return std::clamp(static_cast<int>((v + half) / bucket_m_), 0, buckets_ - 1); };
  for (int by = bucket(y0); by <= bucket(y1); ++by) {
    for (int bx = bucket(x0); bx <= bucket(x1); ++bx) {
      for (int k : bucket_tags_[static_cast<std::size_t>(by * buckets_ + bx)]) {
        const PhysicsTag& t = tags_[static_cast<std::size_t>(k)];
        if (!t.available) continue;
        // Inside the convex quadrilateral: on the same side of every edge.
        int pos = 0, neg = 0;
        for (int e = 0; e < 4; ++e) {
          const Vec2 a = q[static_cast<std::size_t>(e)], b = q[static_cast<std::size_t>((e + 1) % 4)];
          const double c = (b.x() - a.x()) * (t.p_W.y() - a.y()) - (b.y() - a.y()) * (t.p_W.x() - a.x());
          pos += c > 0;
          neg += c < 0;
        }
        if (pos == 0 || neg == 0) out.push_back(k);
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int> PhysicsSim::Detect(int i) {
  std::vector<int> out;
  for (const Sighting& s : Sightings(i)) out.push_back(s.tag);
  return out;
}

std::vector<Sighting> PhysicsSim::Sightings(int i) {
  PhysicsRobot& r = robots_[static_cast<std::size_t>(i)];
  const bool camera = spec_.detector == Detector::kCamera;
  // The camera takes a frame every camera_every_ control periods.
  if (camera && period_ % camera_every_ != 0) return {};
  std::vector<int> decoded;
  std::vector<Sighting> measured;
  if (camera) measured = CameraSightings(i, decoded);

  // Passes through the view by geometry. Per pass, the footprint detector draws its own
  // miss (sensing.footprint.miss_rate: part of the measured detection miss rate) and
  // either detector the injected one (errors.detection_miss_rate, on top).
  const double injected = world_.errors.detection_miss_rate;
  const Eigen::Isometry3d X_RW = RootPose(i).inverse();
  std::vector<PhysicsRobot::InView> now;
  std::vector<Sighting> seen;
  Rng& draws = detector_[static_cast<std::size_t>(i)];
  for (int k : TagsInFootprint(i)) {
    auto it = std::find_if(r.in_view.begin(), r.in_view.end(), [k](const auto& e) { return e.tag == k; });
    PhysicsRobot::InView e{k, true, false};
    bool footprint_sees = false;
    if (it != r.in_view.end()) {
      e = *it;  // still the same pass through the view
      footprint_sees = e.detected;
    } else {
      ++tag_passes_;
      if (!camera) footprint_sees = !(spec_.footprint_miss_rate > 0) || draws.Uniform() >= spec_.footprint_miss_rate;
      e.keep = !(injected > 0) || draws.Uniform() >= injected;
    }
    if (camera && !e.whole && WholeInView(i, k)) {
      e.whole = true;
      ++tag_passes_whole_;
    }
    const bool sensed = camera ? std::find(decoded.begin(), decoded.end(), k) != decoded.end() : footprint_sees;
    if (sensed && !e.detected) {
      e.detected = true;
      if (e.keep) ++tag_detections_;  // passes reported to the controller (detector and injected miss)
    }
    if (e.whole && e.detected && !e.counted_whole) {
      e.counted_whole = true;
      ++tag_detections_whole_;
    }
    now.push_back(e);
    if (!e.keep || !sensed) continue;
    if (camera) {
      for (const Sighting& m : measured) {
        if (m.tag == k) seen.push_back(m);
      }
    } else {
      const Vec2& p = tags_[static_cast<std::size_t>(k)].p_W;
      const Eigen::Vector3d p_R = X_RW * Eigen::Vector3d(p.x(), p.y(), 0);
      seen.push_back({k, Vec2(p_R.x(), p_R.y())});
    }
  }
  r.in_view = std::move(now);
  return seen;
}

bool PhysicsSim::MayBeInView(int i) const {
  // Any tag (on the floor, carried, delivered or falling) whose box could reach into the
  // view: its centre within the footprint's bounds grown by the tag's half-diagonal and
  // a margin for its height above the floor.
  const std::vector<Vec2> q = Footprint(i);
  if (q.empty()) return false;
  Vec2 lo = q[0], hi = q[0];
  for (const Vec2& p : q) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double m = 0.75 * spec_.tag.size_m + 0.03;
  lo -= Vec2(m, m);
  hi += Vec2(m, m);
  for (const PhysicsTag& t : tags_) {
    const btVector3& o = t.body->getWorldTransform().getOrigin();
    if (o.x() >= lo.x() && o.x() <= hi.x() && o.y() >= lo.y() && o.y() <= hi.y()) return true;
  }
  return false;
}

bool PhysicsSim::WholeInView(int i, int k) const {
  const render::CameraView cam = CameraView(i);
  const Eigen::Isometry3d X_WT = FromBt(tags_[static_cast<std::size_t>(k)].body->getWorldTransform());
  // The black square (8 of the image's 10 cells) is what the detector must see whole.
  const double h = 0.4 * spec_.tag.size_m, z = 0.5 * spec_.tag.thickness_m;
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(h, h, z), Eigen::Vector3d(-h, h, z), Eigen::Vector3d(-h, -h, z), Eigen::Vector3d(h, -h, z)}) {
    const auto uv = render::ProjectToPixel(cam, X_WT * c);
    if (!uv || uv->x() < 0 || uv->y() < 0 || uv->x() >= cam.K.width || uv->y() >= cam.K.height) return false;
  }
  return true;
}

int PhysicsSim::MatchTag(int id, Vec2 p_W) const {
  // The tag whose image the detector decoded: of those printed with `id`, the one
  // lying nearest the decoded position (ids repeat only beyond 587 tags).
  int best = -1;
  double best_d = 0.15;  // a decoded position is never this far from its tag
  for (std::size_t k = static_cast<std::size_t>(id); k < tags_.size(); k += kTag36h11Ids) {  // TagId(k) == id
    const btVector3& o = tags_[k].body->getWorldTransform().getOrigin();
    const double d = (Vec2(o.x(), o.y()) - p_W).norm();
    if (d < best_d) best_d = d, best = static_cast<int>(k);
  }
  return best;
}

std::vector<Sighting> PhysicsSim::CameraSightings(int i, std::vector<int>& decoded) {
  std::vector<Sighting> out;
  if (spec_.camera_gating && !MayBeInView(i)) {
    ++frames_gated_;
    return out;
  }
  using Clock = std::chrono::steady_clock;
  const auto t0 = timing_ ? Clock::now() : Clock::time_point{};
  const render::CameraView cam = CameraView(i);
  const Eigen::Isometry3d& X_WC = cam.X_WC;
  renderer_->Render(Snapshot(), cam, frame_, 1);
  ++frames_rendered_;
  if (spec_.camera_noise_sigma > 0) {
    // One stream per robot and frame, so skipping a frame (gating) moves no other draw.
    Rng noise(DeriveSeed(DeriveSeed(image_seed_, static_cast<std::uint64_t>(i)), static_cast<std::uint64_t>(period_)));
    for (std::uint8_t& px : frame_.pixels) {
      const double v = px + noise.Normal(0.0, spec_.camera_noise_sigma);
      px = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  }
  const auto t1 = timing_ ? Clock::now() : Clock::time_point{};
  const vision::PinholeIntrinsics K{cam.K.fx(), cam.K.fx(), cam.K.cx(), cam.K.cy()};
  // The tag's black square is 8 of its image's 10 cells across (tag36h11).
  const std::vector<vision::Detection> found =
      tag_detector_->Detect(frame_.pixels.data(), frame_.width, frame_.height, frame_.width, K, 0.8 * spec_.tag.size_m);
  for (const vision::Detection& d : found) {
    ++tags_decoded_;
    const Eigen::Vector3d p_C = render::R_CO() * d.p_OT;
    const Eigen::Vector3d p_W = X_WC * p_C;
    const int k = MatchTag(d.id, Vec2(p_W.x(), p_W.y()));
    if (k < 0 || !tags_[static_cast<std::size_t>(k)].available) {
      ++decoded_unusable_;  // a carried or delivered tag, or (never seen) a false positive
      continue;
    }
    // Where the robot measures it: through its camera's mount, never the ground truth.
    const Eigen::Vector3d p_R = plan_.X_RCamera * p_C;
    decoded.push_back(k);
    out.push_back({k, Vec2(p_R.x(), p_R.y())});
  }
  if (timing_) {
    const auto t2 = Clock::now();
    times_.render_s += std::chrono::duration<double>(t1 - t0).count();
    times_.detect_s += std::chrono::duration<double>(t2 - t1).count();
  }
  return out;
}

void PhysicsSim::Attach(int i, int k) {
  PhysicsRobot& r = robots_[static_cast<std::size_t>(i)];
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

void PhysicsSim::SetTagDynamic(int k, bool dynamic) {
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

void PhysicsSim::Freeze() {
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

void PhysicsSim::Release(int i) {
  PhysicsRobot& r = robots_[static_cast<std::size_t>(i)];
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

bool PhysicsSim::InNest(int i) const {
  const Eigen::Vector3d c = CarryPose(i).translation();
  const double lim = spec_.nest_radius_m - 0.5 * spec_.tag.size_m;
  return (Vec2(c.x(), c.y()) - nest_W_).squaredNorm() <= lim * lim;
}

Observation PhysicsSim::Observe(int i) const {
  const PhysicsRobot& r = robots_[static_cast<std::size_t>(i)];
  Observation o;
  o.time_s = time_s();
  o.p_WR_est = r.p_est;
  o.at_nest = InNest(i) || !r.began;
  return o;
}

void PhysicsSim::PhysicsSteps() {
  const double dt = spec_.time_step_s;
  const int n = static_cast<int>(robots_.size());
  for (int s = 0; s < steps_per_period_; ++s) {
    dynamics_->stepSimulation(dt, 0, dt);
    // Wheel angles, unwrapped every step (a wheel turns far less than pi per step).
    for (PhysicsRobot& r : robots_) {
      for (int w = 0; w < 2; ++w) {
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
        (slot < static_cast<std::size_t>(n * n) ? robot_collisions_ : fence_collisions_)++;
      }
      last_touch_[slot] = step_;
    }
    if (step_observer_) step_observer_(static_cast<double>(step_) * dt);
  }
}

double PhysicsSim::CompassReading(int i) {
  const double yaw = Yaw(RootPose(i));
  const PhysicsRobot& r = robots_[static_cast<std::size_t>(i)];
  double reading = yaw + r.compass_bias;
  if (spec_.compass_sigma_rad > 0) reading += compass_[static_cast<std::size_t>(i)].Normal(0.0, spec_.compass_sigma_rad);
  return Wrap(reading);
}

void PhysicsSim::Sense(int i) {
  PhysicsRobot& r = robots_[static_cast<std::size_t>(i)];
  // Wheel encoders: quantised angles, with seeded slip noise on each wheel's distance.
  double d[2];
  for (int w = 0; w < 2; ++w) {
    double a0 = r.encoder_angle[w], a1 = r.wheel_angle[w];
    if (spec_.encoder_ticks_per_rev > 0) {
      const double q = kTwoPi / spec_.encoder_ticks_per_rev;
      a0 = std::floor(a0 / q) * q;
      a1 = std::floor(a1 / q) * q;
    }
    d[w] = (a1 - a0) * plan_.wheel_radius_m;
    if (spec_.encoder_slip_sigma > 0) d[w] *= 1 + encoder_[static_cast<std::size_t>(i)].Normal(0.0, spec_.encoder_slip_sigma);
    r.encoder_angle[w] = r.wheel_angle[w];
  }
  const double dist = 0.5 * (d[0] + d[1]);
  if (spec_.localisation == Localisation::kPerfect) {
    const Eigen::Isometry3d X = RootPose(i);
    const double yaw = Yaw(X);
    r.dyaw_est = Wrap(yaw - r.yaw_est);
    r.p_est = Vec2(X.translation().x(), X.translation().y());
    r.yaw_est = yaw;
  } else {
    const double yaw = CompassReading(i);
    r.dyaw_est = Wrap(yaw - r.yaw_est);
    const double mid = r.yaw_est + 0.5 * r.dyaw_est;
    r.p_est += dist * Vec2(std::cos(mid), std::sin(mid));
    r.yaw_est = yaw;
  }
  r.travelled += std::fabs(dist);
  r.step_travelled += dist;
}

void PhysicsSim::Drive(int i, double v, double omega) {
  PhysicsRobot& r = robots_[static_cast<std::size_t>(i)];
  const double half_track = 0.5 * plan_.track_m;
  double wl = (v - omega * half_track) / plan_.wheel_radius_m;
  double wr = (v + omega * half_track) / plan_.wheel_radius_m;
  if (r.mode == PhysicsMode::kScripted) {
    wl = r.script_left;
    wr = r.script_right;
  }
  // Keep the ratio (the path's curvature) when a wheel would pass its limit.
  const double scale = std::max({1.0, std::fabs(wl) / plan_.left_max_speed, std::fabs(wr) / plan_.right_max_speed});
  const double dt = spec_.time_step_s;
  r.bodies.left->enableAngularMotor(true, kJointSign * wl / scale, plan_.left_max_torque * dt);
  r.bodies.right->enableAngularMotor(true, kJointSign * wr / scale, plan_.right_max_torque * dt);
}

void PhysicsSim::SteerTo(int i, Vec2 goal_W, double speed) {
  PhysicsRobot& r = robots_[static_cast<std::size_t>(i)];
  const Vec2 to = goal_W - r.p_est;
  const double err = Wrap(std::atan2(to.y(), to.x()) - r.yaw_est);
  if (std::fabs(err) > kTurnInPlace) {
    Drive(i, 0, std::copysign(spec_.turn_speed_rad_s, err));
    return;
  }
  const double v = std::min(speed, to.norm() * spec_.control_rate_hz);
  Drive(i, v, std::clamp(spec_.heading_gain * err, -spec_.turn_speed_rad_s, spec_.turn_speed_rad_s));
}

std::array<double, 3> PhysicsSim::RangeReadings(int i) {
  const Eigen::Isometry3d X = RootPose(i);
  // The rays start inside the robot's own chassis (its bodies are not hit) and readings
  // are measured from its front: a ray that started at the front would begin inside a
  // touching robot or fence and miss it (Bullet reports no hit from inside a convex
  // shape), and two robots would push each other head-on for ever, unseen.
  const double inset = std::min(0.1, plan_.front_x_m + 0.5 * plan_.radius_m);
  const Eigen::Vector3d from_R(plan_.front_x_m - inset, 0, plan_.sensor_height_m);
  const btVector3 from = ToBt(Eigen::Vector3d(X * from_R));
  const double length = spec_.range_max_m + inset;
  std::array<double, 3> reading;
  for (int k = 0; k < 3; ++k) {
    const double a = (1 - k) * 0.5 * spec_.range_fov_rad;  // left, centre, right
    const Eigen::Vector3d dir = X.linear() * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    const btVector3 to = from + ToBt(Eigen::Vector3d(length * dir));
    RayHit hit(from, to, i);
    dynamics_->rayTest(from, to, hit);
    reading[static_cast<std::size_t>(k)] =
        hit.hasHit() ? std::max(0.0, hit.m_closestHitFraction * length - inset) : spec_.range_max_m;
    if (spec_.range_sigma_m > 0) reading[static_cast<std::size_t>(k)] += range_[static_cast<std::size_t>(i)].Normal(0.0, spec_.range_sigma_m);
  }
  return reading;
}

bool PhysicsSim::Avoid(int i) {
  PhysicsRobot& r = robots_[static_cast<std::size_t>(i)];
  const std::array<double, 3> reading = RangeReadings(i);
  const double nearest = std::min({reading[0], reading[1], reading[2]});
  if (nearest >= spec_.avoid_distance_m) return false;
  ++avoid_periods_;
  // Turn in place away from the nearer side (right on a tie), then hold the new heading.
  const double dir = reading[0] < reading[2] ? -1.0 : (reading[2] < reading[0] ? 1.0 : -1.0);
  Drive(i, 0, dir * spec_.turn_speed_rad_s);
  r.avoid_hold_s = kAvoidHold;
  return true;
}

void PhysicsSim::StartTrip(int i, const Trip& trip) {
  PhysicsRobot& r = robots_[static_cast<std::size_t>(i)];
  r.trip = trip.kind;
  Vec2 target = trip.target_W;
  // Injected positional error on the way out: pheromone and site-fidelity targets only.
  const double sigma_m = world_.errors.positional_sigma_cells * cell_m_;
  if (trip.kind != TripKind::kUninformed && sigma_m > 0) {
    Rng& rng = noise_[static_cast<std::size_t>(i)];
    const double dx = rng.Normal(0.0, sigma_m);
    const double dy = rng.Normal(0.0, sigma_m);
    target += Vec2(dx, dy);
  }
  const double lim = ArenaHalfInner();
  r.target_W = Vec2(std::clamp(target.x(), -lim, lim), std::clamp(target.y(), -lim, lim));
  r.mode = PhysicsMode::kDeparting;
  r.travelled = 0;
}

void PhysicsSim::BeginSearchStep(int i) {
  PhysicsRobot& r = robots_[static_cast<std::size_t>(i)];
  const SearchAction a = team_->SearchStep(i, Observe(i));
  if (a.give_up) {
    r.mode = PhysicsMode::kReturning;
    r.in_view.clear();
    return;
  }
  if (a.turn) r.search_heading = Wrap(r.search_heading + a.turn_rad);
  // A step that would leave the arena: a fresh heading, as in the grid.
  const double lim = ArenaHalfInner();
  for (int tries = 0; tries < 64; ++tries) {
    const Vec2 dest = r.p_est + cell_m_ * Vec2(std::cos(r.search_heading), std::sin(r.search_heading));
    if (std::fabs(dest.x()) <= lim && std::fabs(dest.y()) <= lim) break;
    r.search_heading = Wrap(motion_[static_cast<std::size_t>(i)].Uniform(0.0, kTwoPi));
    ++redraws_;
  }
  r.step_travelled = 0;
  ++search_steps_;
  r.mode = std::fabs(Wrap(r.search_heading - r.yaw_est)) > kTurnDone ? PhysicsMode::kSearchTurn : PhysicsMode::kSearchMove;
}

void PhysicsSim::Deliver(int i) {
  PhysicsRobot& r = robots_[static_cast<std::size_t>(i)];
  NestVisit visit;
  visit.carrying = r.carrying;
  if (r.carrying) {
    Release(i);
    ++collected_;
    r.last_find_true = r.found_true;
    r.has_find = true;
    visit.neighbours = r.neighbours;
    Vec2 found = r.found_est;
    const double sigma_m = world_.errors.positional_sigma_cells * cell_m_;
    if (sigma_m > 0) {
      Rng& rng = noise_[static_cast<std::size_t>(i)];
      const double dx = rng.Normal(0.0, sigma_m);
      const double dy = rng.Normal(0.0, sigma_m);
      found += Vec2(dx, dy);
    }
    const double half = 0.5 * world_.arena.size_m;
    visit.found_W_est = Vec2(std::clamp(found.x(), -half, half), std::clamp(found.y(), -half, half));
  }
  // The nest's beacon fixes the position estimate.
  if (spec_.localisation == Localisation::kOdometry) {
    const Eigen::Vector3d p = RootPose(i).translation();
    r.p_est = Vec2(p.x(), p.y());
  }
  StartTrip(i, team_->AtNest(i, Observe(i), visit));
}

void PhysicsSim::Control(int i) {
  PhysicsRobot& r = robots_[static_cast<std::size_t>(i)];
  const double period = 1.0 / spec_.control_rate_hz;
  if (!r.began) {
    r.began = true;
    StartTrip(i, team_->Begin(i, Observe(i)));
  }
  auto travel = [&](Vec2 goal, double speed) {
    if (Avoid(i)) return;
    if (r.avoid_hold_s > 0) {
      r.avoid_hold_s -= period;
      Drive(i, speed, 0);
      return;
    }
    SteerTo(i, goal, speed);
  };
  switch (r.mode) {
    case PhysicsMode::kScripted: Drive(i, 0, 0); return;
    case PhysicsMode::kDeparting: {
      if ((r.target_W - r.p_est).norm() <= 0.5 * cell_m_) {
        if (r.trip != TripKind::kUninformed) {
          const Eigen::Vector3d p = RootPose(i).translation();
          const double e = (Vec2(p.x(), p.y()) - r.p_est).norm();
          arrival_err_sum_ += e;
          arrival_err_sq_ += e * e;
          ++arrivals_;
        }
        if (r.trip == TripKind::kSiteFidelity && r.has_find) {
          // The whole error of a return to one's own find, as the grid's σ models it (at the
          // recording and again on the way out): where the robot is against where it found.
          const Eigen::Vector3d p = RootPose(i).translation();
          return_err_sq_ += (Vec2(p.x(), p.y()) - r.last_find_true).squaredNorm();
          ++returns_;
        }
        team_->Arrived(i, Observe(i));
        BeginSearchStep(i);
        break;
      }
      bool gave_up = false;
      while (r.travelled >= cell_m_ && !gave_up) {
        r.travelled -= cell_m_;
        ++travel_steps_;
        gave_up = team_->GiveUpTravel(i, Observe(i));
      }
      if (gave_up) {
        BeginSearchStep(i);
        break;
      }
      travel(r.target_W, spec_.travel_speed_m_s);
      return;
    }
    case PhysicsMode::kReturning: {
      if (InNest(i)) {
        Deliver(i);
        Control(i);  // the new trip's first command
        return;
      }
      Vec2 goal = nest_W_;
      const Eigen::Isometry3d X = RootPose(i);
      const Vec2 p(X.translation().x(), X.translation().y());
      if ((p - nest_W_).norm() <= spec_.beacon_range_m) {
        // The beacon gives the nest's bearing relative to the robot, read in the compass frame.
        const double rot = r.yaw_est - Yaw(X);
        goal = r.p_est + Eigen::Rotation2Dd(rot) * (nest_W_ - p);
      }
      travel(goal, spec_.travel_speed_m_s);
      return;
    }
    default: break;
  }

  // Searching, approaching and counting.
  switch (r.mode) {
    case PhysicsMode::kSearchTurn:
    case PhysicsMode::kSearchMove: {
      if (r.mode == PhysicsMode::kSearchMove && r.step_travelled >= cell_m_) {
        BeginSearchStep(i);
        if (r.mode == PhysicsMode::kReturning) {
          Control(i);
          return;
        }
      }
      const std::vector<Sighting> seen = Sightings(i);
      if (!seen.empty()) {
        // Approach the seen tag nearest the gripper, at its position measured from the robot.
        const Vec2 carry_R(plan_.X_RCarry.translation().x(), plan_.X_RCarry.translation().y());
        Sighting best = seen[0];
        double best_d = INFINITY;
        for (const Sighting& k : seen) {
          const double dk = (k.p_R - carry_R).norm();
          if (dk < best_d) best_d = dk, best = k;
        }
        r.tag = best.tag;
        r.tag_est = r.p_est + Eigen::Rotation2Dd(r.yaw_est) * best.p_R;
        r.approach_s = 0;
        r.mode = PhysicsMode::kApproaching;
        r.in_view.clear();
        Control(i);
        return;
      }
      if (r.mode == PhysicsMode::kSearchTurn) {
        const double err = Wrap(r.search_heading - r.yaw_est);
        if (std::fabs(err) <= kTurnDone) {
          r.mode = PhysicsMode::kSearchMove;
        } else {
          Drive(i, 0, std::copysign(std::min(spec_.turn_speed_rad_s, std::fabs(err) * spec_.control_rate_hz), err));
          return;
        }
      }
      if (Avoid(i)) return;
      const double err = Wrap(r.search_heading - r.yaw_est);
      Drive(i, spec_.search_speed_m_s, std::clamp(spec_.heading_gain * err, -spec_.turn_speed_rad_s, spec_.turn_speed_rad_s));
      return;
    }
    case PhysicsMode::kApproaching: {
      PhysicsTag& t = tags_[static_cast<std::size_t>(r.tag)];
      const Eigen::Vector3d c = CarryPose(i).translation();
      if (t.available && (t.p_W - Vec2(c.x(), c.y())).norm() <= spec_.gripper_reach_m) {
        // Picked up: the emergent positional error is measured here.
        const Eigen::Vector3d p = RootPose(i).translation();
        const double e = (Vec2(p.x(), p.y()) - r.p_est).norm();
        pickup_err_sum_ += e;
        pickup_err_sq_ += e * e;
        ++pickups_;
        const Vec2 carry_R(plan_.X_RCarry.translation().x(), plan_.X_RCarry.translation().y());
        r.found_est = r.p_est + Eigen::Rotation2Dd(r.yaw_est) * carry_R;
        r.found_true = Vec2(c.x(), c.y());
        const int k = r.tag;
        r.tag = -1;
        Attach(i, k);
        r.mode = PhysicsMode::kCounting;
        r.counted_turn = 0;
        r.counted.clear();
        r.counted_true.clear();
        r.in_view.clear();
        Control(i);
        return;
      }
      r.approach_s += period;
      if (!t.available || r.approach_s > spec_.approach_timeout_s) {
        ++approach_failures_;
        r.tag = -1;
        r.mode = PhysicsMode::kSearchMove;
        Drive(i, 0, 0);
        return;
      }
      const Vec2 rel = r.tag_est - r.p_est;
      const double reach_x = plan_.X_RCarry.translation().x();
      if (rel.norm() < reach_x - 0.5 * spec_.gripper_reach_m) {
        // The tag is between the wheels and the gripper: back off first.
        Drive(i, -spec_.search_speed_m_s, 0);
        return;
      }
      const double err = Wrap(std::atan2(rel.y(), rel.x()) - r.yaw_est);
      if (std::fabs(err) > 0.3) {
        Drive(i, 0, std::copysign(std::min(spec_.turn_speed_rad_s, std::fabs(err) * spec_.control_rate_hz), err));
        return;
      }
      const double v = std::clamp((rel.norm() - reach_x) * spec_.control_rate_hz, 0.02, spec_.search_speed_m_s);
      Drive(i, v, std::clamp(spec_.heading_gain * err, -spec_.turn_speed_rad_s, spec_.turn_speed_rad_s));
      return;
    }
    case PhysicsMode::kCounting: {
      for (int k : Detect(i)) {
        if (std::find(r.counted.begin(), r.counted.end(), k) == r.counted.end()) r.counted.push_back(k);
      }
      for (const PhysicsRobot::InView& e : r.in_view) {
        if (std::find(r.counted_true.begin(), r.counted_true.end(), e.tag) == r.counted_true.end()) r.counted_true.push_back(e.tag);
      }
      r.counted_turn += std::fabs(r.dyaw_est);
      if (r.counted_turn >= kTwoPi) {
        r.neighbours = static_cast<int>(r.counted.size());
        ++neighbour_counts_;
        neighbours_true_ += static_cast<long>(r.counted_true.size());
        neighbours_counted_ += r.neighbours;
        r.in_view.clear();
        team_->PickedUp(i, Observe(i), r.neighbours);
        r.mode = PhysicsMode::kReturning;
        Control(i);
        return;
      }
      Drive(i, 0, spec_.turn_speed_rad_s);
      return;
    }
    default: return;
  }
}

void PhysicsSim::CheckHealth() {
  const double half = 0.5 * world_.arena.size_m;
  for (int i = 0; i < robot_count(); ++i) {
    const Eigen::Isometry3d X = RootPose(i);
    const Eigen::Vector3d p = X.translation();
    const btVector3 v = robots_[static_cast<std::size_t>(i)].bodies.bodies[0]->getLinearVelocity();
    const std::string who = "robot " + std::to_string(i) + " at t = " + FormatDouble(time_s()) + " s";
    if (!p.allFinite() || !std::isfinite(v.x()) || !std::isfinite(v.y()) || !std::isfinite(v.z())) {
      failure_ = who + ": non-finite state (physics blow-up)";
    } else if (X.linear()(2, 2) < 0.5) {
      failure_ = who + ": flipped over (up axis z = " + FormatDouble(X.linear()(2, 2)) + ")";
    } else if (std::fabs(p.x()) > half + 0.5 || std::fabs(p.y()) > half + 0.5 || p.z() < -0.5) {
      failure_ = who + ": left the arena at (" + FormatDouble(p.x()) + ", " + FormatDouble(p.y()) + ", " +
                 FormatDouble(p.z()) + ")";
    }
    if (!failure_.empty()) return;
  }
  for (int k : loose_) {
    const btVector3 p = tags_[static_cast<std::size_t>(k)].body->getCenterOfMassPosition();
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()) || p.z() < -0.05) {
      failure_ = "tag " + std::to_string(k) + " at t = " + FormatDouble(time_s()) + " s: fell through the floor (z = " +
                 FormatDouble(p.z()) + ")";
      return;
    }
  }
}

void PhysicsSim::Step() {
  if (failed() || period_ >= periods_) return;
  const int n = robot_count();
  auto t0 = timing_ ? Clock::now() : Clock::time_point();
  // Decisions and commands for this period (from the sensing at its start).
  for (int i = 0; i < n; ++i) Control(i);
  for (const PhysicsRobot& r : robots_) ++mode_periods_[static_cast<std::size_t>(r.mode)];  // this period's driving
  if (timing_) times_.control_s += Since(t0), t0 = Clock::now();
  PhysicsSteps();
  if (timing_) times_.physics_s += Since(t0), t0 = Clock::now();
  ++period_;
  Freeze();
  CheckHealth();
  if (failed()) return;
  for (int i = 0; i < n; ++i) Sense(i);
  if (timing_) times_.sensing_s += Since(t0);
}

void PhysicsSim::Run() {
  while (!failed() && period_ < periods_) Step();
}

EvaluationResult PhysicsSim::Result() const {
  EvaluationResult res;
  res.collected = collected_;
  res.ok = !failed();
  res.failure = failure_;
  auto mean = [](double sum, long n) { return n > 0 ? sum / static_cast<double>(n) : 0.0; };
  auto sd = [](double sum, double sq, long n) {
    if (n < 2) return 0.0;
    const double m = sum / static_cast<double>(n);
    return std::sqrt(std::max(0.0, (sq - static_cast<double>(n) * m * m) / static_cast<double>(n - 1)));
  };
  auto mode_s = [&](PhysicsMode m) {
    return static_cast<double>(mode_periods_[static_cast<std::size_t>(m)]) / spec_.control_rate_hz;
  };
  res.metrics = {
      {"pickups", static_cast<double>(pickups_)},
      {"pickup_error_mean_m", mean(pickup_err_sum_, pickups_)},
      {"pickup_error_sd_m", sd(pickup_err_sum_, pickup_err_sq_, pickups_)},
      {"arrivals_informed", static_cast<double>(arrivals_)},
      {"arrival_error_mean_m", mean(arrival_err_sum_, arrivals_)},
      {"arrival_error_sd_m", sd(arrival_err_sum_, arrival_err_sq_, arrivals_)},
      {"site_fidelity_returns", static_cast<double>(returns_)},
      {"return_error_sq_sum_m2", return_err_sq_},
      {"robot_collisions", static_cast<double>(robot_collisions_)},
      {"fence_collisions", static_cast<double>(fence_collisions_)},
      {"tag_passes", static_cast<double>(tag_passes_)},
      {"tag_detections", static_cast<double>(tag_detections_)},
      {"neighbour_counts", static_cast<double>(neighbour_counts_)},
      {"neighbours_true", static_cast<double>(neighbours_true_)},
      {"neighbours_counted", static_cast<double>(neighbours_counted_)},
      {"tag_passes_whole", static_cast<double>(tag_passes_whole_)},
      {"tag_detections_whole", static_cast<double>(tag_detections_whole_)},
      {"camera_frames", static_cast<double>(frames_rendered_)},
      {"camera_frames_gated", static_cast<double>(frames_gated_)},
      {"tags_decoded", static_cast<double>(tags_decoded_)},
      {"decoded_unusable", static_cast<double>(decoded_unusable_)},
      {"approach_failures", static_cast<double>(approach_failures_)},
      {"travel_steps", static_cast<double>(travel_steps_)},
      {"search_steps", static_cast<double>(search_steps_)},
      {"heading_redraws", static_cast<double>(redraws_)},
      {"avoid_periods", static_cast<double>(avoid_periods_)},
      // Robot-seconds spent in each mode (avoidance happens inside them; see avoid_periods).
      {"robot_s_travelling", mode_s(PhysicsMode::kDeparting)},
      {"robot_s_searching", mode_s(PhysicsMode::kSearchTurn) + mode_s(PhysicsMode::kSearchMove)},
      {"robot_s_returning", mode_s(PhysicsMode::kReturning)},
      {"robot_s_approaching", mode_s(PhysicsMode::kApproaching)},
      {"robot_s_counting", mode_s(PhysicsMode::kCounting)},
      {"simulated_s", time_s()},
  };
  team_->AppendMetrics(res.metrics);
  return res;
}

// ---------------------------------------------------------------------------

PhysicsEngine::PhysicsEngine() {
  // Bullet's built-in profiler keeps process-wide state on every step; formica
  // measures its own phases, so the profiler's zones are made no-ops.
  btSetCustomEnterProfileZoneFunc(&NoProfileEnter);
  btSetCustomLeaveProfileZoneFunc(&NoProfileLeave);
}

std::string PhysicsEngine::description() const {
  return "Bullet (double precision) world: iAnt robots from URDF with motor-driven wheels, rigid-body "
         "tags, odometry and compass localisation, footprint detector or rendered camera + AprilTag detector";
}

std::vector<ConfigError> PhysicsEngine::Validate(const WorldSpec& world) const {
  (void)world;
  return {};
}

std::shared_ptr<const EngineData> PhysicsEngine::Prepare(const WorldSpec& world, const ConfigNode& root) const {
  auto data = std::make_shared<PhysicsData>();
  data->spec = ReadPhysicsSpec(root);
  const PhysicsSpec& s = data->spec;
  const double steps = 1.0 / (s.control_rate_hz * s.time_step_s);
  if (std::fabs(steps - std::round(steps)) > 1e-6 || std::round(steps) < 1) {
    throw ConfigError(root.Child("physics").Location(), "physics.time_step_s",
                      "the control period (1 / robot.control_rate_hz) must be a whole number of time steps (got " +
                          FormatDouble(steps) + ")");
  }
  const double every = s.control_rate_hz / s.camera_rate_hz;
  if (s.detector == Detector::kCamera && (std::fabs(every - std::round(every)) > 1e-6 || std::round(every) < 1)) {
    throw ConfigError(root.Child("sensing").Location(), "sensing.camera.rate_hz",
                      "must divide robot.control_rate_hz (" + FormatDouble(s.control_rate_hz) + " Hz) into whole periods (got " +
                          FormatDouble(s.camera_rate_hz) + " Hz)");
  }
  const double periods = world.duration_s * s.control_rate_hz;
  if (std::fabs(periods - std::round(periods)) > 1e-6) {
    throw ConfigError(world.file, "evaluation.duration_s",
                      "must be a whole number of control periods (got " + FormatDouble(periods) + ")");
  }
  UrdfOptions options;
  data->model = LoadRobotModel(s.model_file, options);
  data->plan = PlanRobot(data->model, s);
  data->scene = MakeRenderScene(world, s, data->model, data->plan);
  const double need = std::max(s.travel_speed_m_s, s.search_speed_m_s) / data->plan.wheel_radius_m;
  if (need > std::min(data->plan.left_max_speed, data->plan.right_max_speed)) {
    throw ConfigError(root.Child("robot").Location(), "robot.travel_speed_m_s",
                      FormatDouble(std::max(s.travel_speed_m_s, s.search_speed_m_s)) + " m/s needs " + FormatDouble(need) +
                          " rad/s of the wheels, above the model's joint velocity limit");
  }
  return data;
}

EvaluationResult PhysicsEngine::Evaluate(const WorldSpec& world, const Genome& genome,
                                         const EvaluationSeeds& seeds) const {
  PhysicsSim sim(world, genome, seeds);
  sim.Run();
  return sim.Result();
}

}  // namespace formica::physics
