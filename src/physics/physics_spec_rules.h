#pragma once
/// @file
/// The rules of ReadPhysicsSpec that join several keys, once each key has been read on
/// its own: the control period in whole physics steps and camera frames, a camera large
/// enough for the tag detector once decimated, and sensor settings that each pass their
/// range but cannot work together. Each problem names the key an override set, else the
/// file's, at its location.

#include "physics/physics_spec.h"

namespace formica {
class ConfigNode;
class Diagnostics;
}  // namespace formica

namespace formica::physics {

/// Adds every joint-rule problem of `s` (read from `root`) to `problems`, the rules in
/// order, each only while no problem has been found.
void CheckJointRules(const ConfigNode& root, const PhysicsSpec& s, Diagnostics& problems);

}  // namespace formica::physics
