#pragma once
/// @file
/// The physics world's keys (the `physics`, `robot`, `sensing` and `render` sections),
/// each part declaring its own next to the code that uses them (core/schema.h). The
/// reader (physics_spec.cc) walks them and keeps only the rules that join several keys.

#include <numbers>

#include "core/schema.h"
#include "physics/physics_spec.h"

namespace formica::physics {

using PhysicsSchema = Schema<PhysicsSpec>;

/// Every key of the physics world, in the order read: physics.profile first (the keys
/// after it override its defaults).
const PhysicsSchema& PhysicsKeySchema();

/// Sets the defaults physics.profile names (fast: surface wheels on the plane at 30 Hz).
void ApplyProfile(PhysicsSpec& s);

/// A file's degrees, the spec's radians.
inline constexpr double kDegree = std::numbers::pi / 180.0;

// Each part's keys, declared in its own file:
void DeclareSimulationKeys(PhysicsSchema& s);  ///< physics.*: physics_world.cc
void DeclareRobotModelKeys(PhysicsSchema& s);  ///< robot.model, its joints, links, frictions: robot_builder.cc
void DeclareMotorKeys(PhysicsSchema& s);       ///< robot.motor.*: motors.cc
void DeclareExecutiveKeys(PhysicsSchema& s);   ///< robot.*: speeds, turns, collection, sweep: executive_keys.cc
void DeclareDetectorKeys(PhysicsSchema& s);    ///< sensing.detector: sensors/tag_sensing.cc
void DeclareLocaliserKeys(PhysicsSchema& s);   ///< sensing.localisation: sensors/localiser.cc
void DeclareCameraKeys(PhysicsSchema& s);      ///< sensing.camera.*: sensors/camera_detector.cc
void DeclareFootprintKeys(PhysicsSchema& s);   ///< sensing.footprint.*: sensors/footprint_detector.cc
void DeclareEncoderKeys(PhysicsSchema& s);     ///< sensing.encoder.*: sensors/wheel_encoders.cc
void DeclareCompassKeys(PhysicsSchema& s);     ///< sensing.compass.*: sensors/compass.cc
void DeclareNestFixKeys(PhysicsSchema& s);     ///< sensing.nest_fix.*: sensors/nest_fix.cc
void DeclareRangeKeys(PhysicsSchema& s);       ///< sensing.range.*: sensors/range_sensor.cc
void DeclareRenderKeys(PhysicsSchema& s);      ///< render.*: render_scene.cc

}  // namespace formica::physics
