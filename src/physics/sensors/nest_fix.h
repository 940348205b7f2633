#pragma once
/// @file
/// The nest fix (docs/iant-world.md, "Motion and localisation"): what a robot at the
/// nest resets its position estimate from (`sensing.nest_fix.*`). `beacon` (the
/// default, today's): the nest's beacon gives the true position. `light_range` (the
/// iAnt): the front camera centres on the nest light, so the nest's bearing is the
/// compass heading plus the light's bearing off the robot's axis, with
/// N(0, bearing_sigma); the ultrasonic sensor gives the distance to the nest centre
/// with N(0, range_sigma); the estimate becomes the nest's position less that
/// distance along that bearing. Beyond range_max_m the ultrasound has no echo and the
/// estimate is kept (the iAnt's coarse vision estimate from the light's apparent size
/// is not modelled). Owns the robots' nest-fix streams.

#include <cstdint>
#include <vector>

#include "core/geometry.h"
#include "core/random.h"
#include "physics/physics_spec.h"

namespace formica::physics {

class PhysicsWorld;
struct PoseEstimate;

class NestFix {
 public:
  NestFix(const PhysicsSpec& spec, const PhysicsWorld& world, std::uint64_t behaviour_seed, int robots);
  /// Robot i's position estimate after a fix at the nest, from its estimate now (whose
  /// heading is its compass's last reading). Consumes its draws (light_range).
  Vec2 Fix(int i, const PoseEstimate& est);

 private:
  const PhysicsSpec& spec_;
  const PhysicsWorld& world_;
  std::vector<Rng> rng_;
};

}  // namespace formica::physics
