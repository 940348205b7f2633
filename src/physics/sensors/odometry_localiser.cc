// The odometry and dead-reckoning localisers: a distance per control period along the
// compass heading (midpoint rule), fixed at the nest (see localiser.h). Odometry takes
// the wheel encoders' distance; dead reckoning takes the commanded forward speed (the
// speed the robot assumes it has) times the period, as the iAnt's timers did.
#include <cmath>

#include "physics/frames.h"
#include "physics/physics_world.h"
#include "physics/sensors/compass.h"
#include "physics/sensors/localiser.h"
#include "physics/sensors/nest_fix.h"

namespace formica::physics {

namespace {

class DistanceLocaliser final : public Localiser {
 public:
  DistanceLocaliser(Compass& compass, NestFix& nest_fix, int robots, bool timed)
      : Localiser(robots), compass_(compass), nest_fix_(nest_fix), timed_(timed) {}

  void Update(int i, const PeriodMotion& motion) override {
    const double dist = timed_ ? motion.commanded_distance_m : motion.wheel_distance_m;
    PoseEstimate& e = est(i);
    const double yaw = compass_.Reading(i);
    e.dyaw = WrapAngle(yaw - e.yaw);
    const double mid = e.yaw + 0.5 * e.dyaw;
    e.p_W += dist * Vec2(std::cos(mid), std::sin(mid));
    e.yaw = yaw;
  }

  // The nest fix resets the position estimate (sensing.nest_fix; by default the
  // nest's beacon gives the true position).
  void AtNest(int i) override { est(i).p_W = nest_fix_.Fix(i, est(i)); }

 private:
  Compass& compass_;
  NestFix& nest_fix_;
  bool timed_;
};

}  // namespace

std::unique_ptr<Localiser> MakeOdometryLocaliser(Compass& compass, NestFix& nest_fix, int robots) {
  return std::make_unique<DistanceLocaliser>(compass, nest_fix, robots, false);
}

std::unique_ptr<Localiser> MakeDeadReckoningLocaliser(Compass& compass, NestFix& nest_fix, int robots) {
  return std::make_unique<DistanceLocaliser>(compass, nest_fix, robots, true);
}

}  // namespace formica::physics
