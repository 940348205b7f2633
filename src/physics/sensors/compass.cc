// The compass (see compass.h).
#include "physics/sensors/compass.h"

#include <cmath>
#include <numbers>

#include "physics/frames.h"
#include "physics/physics_world.h"
#include "physics/physics_keys.h"

namespace formica::physics {

Compass::Compass(const PhysicsSpec& spec, const PhysicsWorld& world, std::uint64_t behaviour_seed, int robots)
    : spec_(spec), world_(world) {
  const bool deviates = spec_.compass_deviation1_sd_rad > 0 || spec_.compass_deviation2_sd_rad > 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(robots); ++i) {
    rng_.emplace_back(DeriveSeed(behaviour_seed, StreamTag::kCompass, i));
    bias_.push_back(spec_.compass_bias_sigma_rad > 0 ? rng_[i].Normal(0.0, spec_.compass_bias_sigma_rad) : 0.0);
    CompassDeviation d;
    if (deviates) {
      // The calibration's residual, from its own stream (the noise stream is unchanged).
      Rng rng(DeriveSeed(behaviour_seed, StreamTag::kCompassDeviation, i));
      d.a1 = rng.Normal(0.0, spec_.compass_deviation1_sd_rad);
      d.phi1 = rng.Uniform(0.0, 2 * std::numbers::pi);
      d.a2 = rng.Normal(0.0, spec_.compass_deviation2_sd_rad);
      d.phi2 = rng.Uniform(0.0, 2 * std::numbers::pi);
      d.on = true;
    }
    deviation_.push_back(d);
  }
}

double Compass::Deviation(int i, double yaw) const {
  const CompassDeviation& d = deviation_[static_cast<std::size_t>(i)];
  return d.a1 * std::sin(yaw + d.phi1) + d.a2 * std::sin(2 * yaw + d.phi2);
}

double Compass::Reading(int i) {
  const double yaw = Yaw(world_.RootPose(i));
  double reading = yaw + bias_[static_cast<std::size_t>(i)];
  if (deviation_[static_cast<std::size_t>(i)].on) reading += Deviation(i, yaw);
  if (spec_.compass_sigma_rad > 0) reading += rng_[static_cast<std::size_t>(i)].Normal(0.0, spec_.compass_sigma_rad);
  if (spec_.compass_resolution_rad > 0) {
    reading = std::round(reading / spec_.compass_resolution_rad) * spec_.compass_resolution_rad;
  }
  return WrapAngle(reading);
}

void DeclareCompassKeys(PhysicsSchema& s) {
  s.Number("sensing.compass.sigma_deg", &PhysicsSpec::compass_sigma_rad, "deg", Interval::Closed(0, 180),
           "compass white noise per reading", kDegree);
  s.Number("sensing.compass.bias_sigma_deg", &PhysicsSpec::compass_bias_sigma_rad, "deg", Interval::Closed(0, 180),
           "sd of each robot's constant compass bias", kDegree);
  s.Number("sensing.compass.deviation1_sd_deg", &PhysicsSpec::compass_deviation1_sd_rad, "deg", Interval::Closed(0, 45),
           "sd of each robot's one-cycle deviation amplitude a1 (a1 sin(h + phi1), phase uniform)", kDegree);
  s.Number("sensing.compass.deviation2_sd_deg", &PhysicsSpec::compass_deviation2_sd_rad, "deg", Interval::Closed(0, 45),
           "sd of each robot's two-cycle deviation amplitude a2 (a2 sin(2h + phi2), phase uniform)", kDegree);
  s.Number("sensing.compass.resolution_deg", &PhysicsSpec::compass_resolution_rad, "deg", Interval::Closed(0, 10),
           "the reading's resolution (0: exact)", kDegree);
}

}  // namespace formica::physics
