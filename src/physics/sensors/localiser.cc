// The localisers' shared part and the choice among them (see localiser.h).
#include "physics/sensors/localiser.h"

#include <cmath>
#include "physics/frames.h"
#include "physics/physics_keys.h"

namespace formica::physics {

void Localiser::Reset(int i, Vec2 p_W, double yaw) {
  PoseEstimate& e = est(i);
  e.p_W = p_W;
  e.yaw = WrapAngle(yaw);
}

std::unique_ptr<Localiser> MakeLocaliser(const PhysicsSpec& spec, const PhysicsWorld& world, Compass& compass,
                                         NestFix& nest_fix, int robots) {
  if (spec.localisation == Localisation::kPerfect) return MakePerfectLocaliser(world, robots);
  if (spec.localisation == Localisation::kDeadReckoning) return MakeDeadReckoningLocaliser(compass, nest_fix, robots);
  return MakeOdometryLocaliser(compass, nest_fix, robots);
}

void DeclareLocaliserKeys(PhysicsSchema& s) {
  s.Choice("sensing.localisation", &PhysicsSpec::localisation,
           {{"odometry", Localisation::kOdometry},
            {"dead_reckoning", Localisation::kDeadReckoning},
            {"perfect", Localisation::kPerfect}},
           "odometry (wheels + compass, reset at the nest), dead_reckoning (commanded speed x drive time along the "
           "compass, no encoders) or perfect");
}

}  // namespace formica::physics
