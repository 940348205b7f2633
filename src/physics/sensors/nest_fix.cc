// The nest fix (see nest_fix.h).
#include "physics/sensors/nest_fix.h"

#include <algorithm>
#include <cmath>

#include "physics/frames.h"
#include "physics/physics_world.h"
#include "physics/sensors/localiser.h"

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

}  // namespace formica::physics
