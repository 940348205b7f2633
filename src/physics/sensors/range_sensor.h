#pragma once
/// @file
/// The range sensor (docs/model.md §6): three rays (left, centre, right over `sensing.range.fov`)
/// from the chassis front, seeing robots and the fence up to `max_m`, each reading with
/// N(0, sigma) noise from the robot's range stream. Owns the streams; the rays are the
/// world's ray tests.

#include <array>
#include <cstdint>
#include <vector>

#include "core/random.h"
#include "physics/physics_spec.h"
#include "physics/robot_builder.h"

namespace formica::physics {

class PhysicsWorld;

class RangeSensor {
 public:
  RangeSensor(const PhysicsSpec& spec, const RobotPlan& plan, const PhysicsWorld& world, std::uint64_t behaviour_seed,
              int robots);
  /// Robot i's three readings (left, centre, right), metres, from its front. Consumes
  /// three draws when noisy.
  std::array<double, 3> Readings(int i);

 private:
  const PhysicsSpec& spec_;
  const RobotPlan& plan_;
  const PhysicsWorld& world_;
  std::vector<Rng> rng_;
};

}  // namespace formica::physics
