// The range sensor (see range_sensor.h).
#include "physics/sensors/range_sensor.h"

#include <algorithm>
#include <cmath>

#include "physics/frames.h"
#include "physics/physics_world.h"
#include "physics/physics_keys.h"

namespace formica::physics {

RangeSensor::RangeSensor(const PhysicsSpec& spec, const RobotPlan& plan, const PhysicsWorld& world,
                         std::uint64_t behaviour_seed, int robots)
    : spec_(spec), plan_(plan), world_(world) {
  for (std::size_t i = 0; i < static_cast<std::size_t>(robots); ++i) {
    rng_.emplace_back(DeriveSeed(behaviour_seed, StreamTag::kRange, i));
  }
}

std::array<double, 3> RangeSensor::Readings(int i) {
  const Eigen::Isometry3d X = world_.RootPose(i);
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
    double fraction = 0;
    reading[static_cast<std::size_t>(k)] =
        world_.RayTest(from, to, i, fraction) ? std::max(0.0, fraction * length - inset) : spec_.range_max_m;
    if (spec_.range_sigma_m > 0) reading[static_cast<std::size_t>(k)] += rng_[static_cast<std::size_t>(i)].Normal(0.0, spec_.range_sigma_m);
  }
  return reading;
}

void DeclareRangeKeys(PhysicsSchema& s) {
  s.Number("sensing.range.max_m", &PhysicsSpec::range_max_m, "m", Interval::OpenClosed(0, 10),
           "range of the obstacle sensor's rays");
  s.Number("sensing.range.sigma_m", &PhysicsSpec::range_sigma_m, "m", Interval::Closed(0, 1), "sd of each range reading");
  s.Number("sensing.range.fov_deg", &PhysicsSpec::range_fov_rad, "deg", Interval::Closed(0, 180),
           "angle between the outer rays (3 rays)", kDegree);
  s.Number("sensing.range.avoid_distance_m", &PhysicsSpec::avoid_distance_m, "m", Interval::OpenClosed(0, 10),
           "a robot turns away from an obstacle nearer than this");
}

}  // namespace formica::physics
