#pragma once
/// @file
/// The physics world as the renderer sees it: its description (the robot's URDF
/// visuals as meshes in body frames, the arena, nest, tags and floor), built once
/// per world, and its state at an instant (PhysicsSim::Snapshot).

#include <cstdint>
#include <memory>

#include "core/world_spec.h"
#include "physics/physics_spec.h"
#include "physics/robot_builder.h"
#include "physics/robot_model.h"
#include "render/scene.h"

namespace formica::physics {

/// Builds the render scene of a physics world: every visual of every link, placed in
/// the frame of the Bullet body it belongs to (fixed links merged as the physics merges
/// them); meshes loaded through assimp, textures decoded. Throws ConfigError naming the
/// file for a mesh or texture that cannot be read.
std::shared_ptr<const render::SceneDesc> MakeRenderScene(const WorldSpec& world, const PhysicsSpec& spec,
                                                         const RobotModel& model, const RobotPlan& plan);

/// A concrete-like floor texture (grey value noise at several scales), the same bits
/// every time: `size` x `size` RGB, tileable.
render::Image ConcreteTexture(int size = 256);

/// Ids of the tag36h11 family.
inline constexpr int kTag36h11Ids = 587;

/// The tag36h11 id printed on tag number k of an evaluation (ids repeat beyond 587 tags).
int TagId(int k);

}  // namespace formica::physics
