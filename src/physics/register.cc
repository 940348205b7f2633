// Registers the physics engine ("physics").
#include "core/registry.h"
#include "physics/physics_engine.h"

namespace formica {
void RegisterPhysicsEngine(Registry& registry) { registry.Add(std::make_unique<physics::PhysicsEngine>()); }
}  // namespace formica
