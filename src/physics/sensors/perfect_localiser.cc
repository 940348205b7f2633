// The perfect localiser: the estimate is the robot's true pose (see localiser.h).
#include <cmath>

#include "physics/frames.h"
#include "physics/physics_world.h"
#include "physics/sensors/localiser.h"

namespace formica::physics {

namespace {

class PerfectLocaliser final : public Localiser {
 public:
  PerfectLocaliser(const PhysicsWorld& world, int robots) : Localiser(robots), world_(world) {}

  void Update(int i, const PeriodMotion& motion) override {
    (void)motion;
    PoseEstimate& e = est(i);
    const Eigen::Isometry3d X = world_.RootPose(i);
    const double yaw = Yaw(X);
    e.dyaw = WrapAngle(yaw - e.yaw);
    e.p_W = Vec2(X.translation().x(), X.translation().y());
    e.yaw = yaw;
  }

 private:
  const PhysicsWorld& world_;
};

}  // namespace

std::unique_ptr<Localiser> MakePerfectLocaliser(const PhysicsWorld& world, int robots) {
  return std::make_unique<PerfectLocaliser>(world, robots);
}

}  // namespace formica::physics
