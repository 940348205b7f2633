// The nest fix (see nest_fix.h).
#include "physics/sensors/nest_fix.h"

#include <algorithm>
#include <cmath>

#include "physics/frames.h"
#include "physics/physics_world.h"
#include "physics/sensors/localiser.h"
#include "physics/physics_keys.h"

namespace formica::physics {

NestFix::NestFix(const PhysicsSpec& spec, const PhysicsWorld& world, std::uint64_t behaviour_seed, int robots)
    : spec_(spec), world_(world) {
  for (std::size_t i = 0; i < static_cast<std::size_t>(robots); ++i) {
    rng_.emplace_back(DeriveSeed(behaviour_seed, StreamTag::kNestFix, i));
  }
}

Vec2 NestFix::Fix(int i, const PoseEstimate& est) {
  const Eigen::Isometry3d X = world_.RootPose(i);
  const Vec2 p(X.translation().x(), X.translation().y());
  if (spec_.nest_fix == NestFixMethod::kBeacon) return p;
  const Vec2 to = world_.nest_W() - p;
  const double distance = to.norm();
  if (distance > spec_.nest_fix_range_max_m) return est.p_W;  // no echo: the estimate is kept
  Rng& rng = rng_[static_cast<std::size_t>(i)];
  // The light's bearing off the robot's axis (the camera centres on it), then the range.
  double off_axis = WrapAngle(std::atan2(to.y(), to.x()) - Yaw(X));
  if (spec_.nest_fix_bearing_sigma_rad > 0) off_axis += rng.Normal(0.0, spec_.nest_fix_bearing_sigma_rad);
  double range = distance;
  if (spec_.nest_fix_range_sigma_m > 0) range += rng.Normal(0.0, spec_.nest_fix_range_sigma_m);
  range = std::max(0.0, range);
  const double bearing = est.yaw + off_axis;  // in the compass's frame
  return world_.nest_W() - range * Vec2(std::cos(bearing), std::sin(bearing));
}

void DeclareNestFixKeys(PhysicsSchema& s) {
  s.Choice("sensing.nest_fix.method", &PhysicsSpec::nest_fix,
           {{"beacon", NestFixMethod::kBeacon}, {"light_range", NestFixMethod::kLightRange}},
           "how the estimate is reset at the nest: beacon (the true position) or light_range (the nest light's bearing "
           "by the compass and an ultrasonic range)",
           "nest fix method");
  s.Number("sensing.nest_fix.range_sigma_m", &PhysicsSpec::nest_fix_range_sigma_m, "m", Interval::Closed(0, 1),
           "light_range: sd of the ultrasonic range to the nest");
  s.Number("sensing.nest_fix.range_max_m", &PhysicsSpec::nest_fix_range_max_m, "m", Interval::OpenClosed(0, 10),
           "light_range: the ultrasound's range; beyond it the estimate is kept");
  s.Number("sensing.nest_fix.bearing_sigma_deg", &PhysicsSpec::nest_fix_bearing_sigma_rad, "deg", Interval::Closed(0, 45),
           "light_range: sd of the nest light's bearing off the robot's axis", kDegree);
}

}  // namespace formica::physics
