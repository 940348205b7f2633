#pragma once
/// @file
/// The wheel encoders (docs/model.md §6): each robot's two wheels' joint angles, read from the
/// world once per control period, quantised to `sensing.encoder.ticks_per_rev`, each
/// wheel's distance scaled by (1 + N(0, slip_sigma)) from the robot's encoder stream.
/// Owns the angles at the last reading and the streams.

#include <array>
#include <cstdint>
#include <vector>

#include "core/random.h"
#include "physics/physics_spec.h"
#include "physics/robot_builder.h"

namespace formica::physics {

class PhysicsWorld;

class WheelEncoders {
 public:
  WheelEncoders(const PhysicsSpec& spec, const RobotPlan& plan, const PhysicsWorld& world,
                std::uint64_t behaviour_seed, int robots);
  /// The distance robot i's wheels measured since its last reading, metres (the mean of
  /// the two wheels, signed). Consumes its slip draws.
  double Read(int i);
  /// Robot i's encoders count from the wheels' present angles (after a Place).
  void Reset(int i);

 private:
  const PhysicsSpec& spec_;
  const RobotPlan& plan_;
  const PhysicsWorld& world_;
  std::vector<Rng> rng_;
  std::vector<std::array<double, 2>> angle_;  // joint angles at the last reading, rad
};

}  // namespace formica::physics
