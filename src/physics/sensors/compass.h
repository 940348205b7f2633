#pragma once
/// @file
/// The compass (docs/model.md §6): the robot's true heading h plus a per-robot constant bias
/// N(0, bias_sigma), drawn once at the start, and N(0, sigma) per reading, from the
/// robot's compass stream; plus a per-robot deviation (the residual of its calibration,
/// docs/iant-world.md) a1 sin(h + phi1) + a2 sin(2h + phi2), a_k ~ N(0, deviation_k_sd),
/// phases uniform, drawn once from the robot's deviation stream; the sum rounded to
/// the resolution. Owns the biases, the deviations and the streams.

#include <cstdint>
#include <vector>

#include "core/random.h"
#include "physics/physics_spec.h"

namespace formica::physics {

class PhysicsWorld;

/// One robot's deviation curve (rad).
struct CompassDeviation {
  double a1 = 0, phi1 = 0, a2 = 0, phi2 = 0;
  bool on = false;
};

class Compass {
 public:
  /// Draws each robot's bias (the first draw of its stream).
  Compass(const PhysicsSpec& spec, const PhysicsWorld& world, std::uint64_t behaviour_seed, int robots);
  /// Robot i's heading reading, rad in [-pi, pi]. Consumes one draw when noisy.
  double Reading(int i);
  /// Robot i's deviation at true heading `yaw`, rad (without bias, noise, resolution).
  double Deviation(int i, double yaw) const;

 private:
  const PhysicsSpec& spec_;
  const PhysicsWorld& world_;
  std::vector<Rng> rng_;
  std::vector<double> bias_;
  std::vector<CompassDeviation> deviation_;
};

}  // namespace formica::physics
