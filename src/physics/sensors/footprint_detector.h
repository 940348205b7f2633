#pragma once
/// @file
/// The footprint detector (docs/model.md §6, `sensing.detector: footprint`): every control
/// period, a tag whose centre lies in the camera's ground footprint is seen, at its true
/// place, unless its pass through the view drew the footprint's miss
/// (`sensing.footprint.miss_rate`). Owns nothing but the robot's pose of the frame.

#include <memory>

#include "physics/physics_spec.h"
#include "physics/sensors/detector.h"

namespace formica::physics {

class PhysicsWorld;

std::unique_ptr<ResourceDetector> MakeFootprintDetector(const PhysicsSpec& spec, const PhysicsWorld& world);

}  // namespace formica::physics
