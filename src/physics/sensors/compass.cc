// The compass (see compass.h).
#include "physics/sensors/compass.h"

#include "physics/frames.h"
#include "physics/physics_world.h"

namespace formica::physics {

Compass::Compass(const PhysicsSpec& spec, const PhysicsWorld& world, std::uint64_t behaviour_seed, int robots)
    : spec_(spec), world_(world) {
  for (std::size_t i = 0; i < static_cast<std::size_t>(robots); ++i) {
    rng_.emplace_back(DeriveSeed(behaviour_seed, StreamTag::kCompass, i));
    bias_.push_back(spec_.compass_bias_sigma_rad > 0 ? rng_[i].Normal(0.0, spec_.compass_bias_sigma_rad) : 0.0);
  }
}

double Compass::Reading(int i) {
  const double yaw = Yaw(world_.RootPose(i));
  double reading = yaw + bias_[static_cast<std::size_t>(i)];
  if (spec_.compass_sigma_rad > 0) reading += rng_[static_cast<std::size_t>(i)].Normal(0.0, spec_.compass_sigma_rad);
  return WrapAngle(reading);
}

}  // namespace formica::physics
