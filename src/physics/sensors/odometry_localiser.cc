// The odometry localiser: wheel encoders' distance along the compass heading, fixed by
// the nest's beacon (see localiser.h).
#include <cmath>

#include "physics/frames.h"
#include "physics/physics_world.h"
#include "physics/sensors/compass.h"
#include "physics/sensors/localiser.h"

namespace formica::physics {

namespace {

class OdometryLocaliser final : public Localiser {
 public:
  OdometryLocaliser(const PhysicsWorld& world, Compass& compass, int robots)
      : Localiser(robots), world_(world), compass_(compass) {}

  void Update(int i, double wheel_distance_m) override {
    const double dist = wheel_distance_m;
    PoseEstimate& e = est(i);
    const double yaw = compass_.Reading(i);
    e.dyaw = WrapAngle(yaw - e.yaw);
    const double mid = e.yaw + 0.5 * e.dyaw;
    e.p_W += dist * Vec2(std::cos(mid), std::sin(mid));
    e.yaw = yaw;
  }

  // The nest's beacon fixes the position estimate.
  void AtNest(int i) override {
    const Eigen::Vector3d p = world_.RootPose(i).translation();
    est(i).p_W = Vec2(p.x(), p.y());
  }

 private:
  const PhysicsWorld& world_;
  Compass& compass_;
};

}  // namespace

std::unique_ptr<Localiser> MakeOdometryLocaliser(const PhysicsWorld& world, Compass& compass, int robots) {
  return std::make_unique<OdometryLocaliser>(world, compass, robots);
}

}  // namespace formica::physics
