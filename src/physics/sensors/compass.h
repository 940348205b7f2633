#pragma once
/// @file
/// The compass (docs/model.md §6): the robot's true heading plus a per-robot constant bias
/// N(0, bias_sigma), drawn once at the start, and N(0, sigma) per reading, from the
/// robot's compass stream. Owns the biases and the streams.

#include <cstdint>
#include <vector>

#include "core/random.h"
#include "physics/physics_spec.h"

namespace formica::physics {

class PhysicsWorld;

class Compass {
 public:
  /// Draws each robot's bias (the first draw of its stream).
  Compass(const PhysicsSpec& spec, const PhysicsWorld& world, std::uint64_t behaviour_seed, int robots);
  /// Robot i's heading reading, rad in [-pi, pi]. Consumes one draw when noisy.
  double Reading(int i);

 private:
  const PhysicsSpec& spec_;
  const PhysicsWorld& world_;
  std::vector<Rng> rng_;
  std::vector<double> bias_;
};

}  // namespace formica::physics
