#pragma once
/// @file
/// What the renderer draws, as value types: the scene's description (built once
/// per world: meshes, textures, the robot's visuals, arena, nest, tags) and its
/// state at one instant (body and tag poses). The physics world fills both
/// (src/physics/render_scene.h); nothing here knows Bullet.

#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "render/image.h"
#include "render/mesh.h"

namespace formica::render {

/// One drawn piece of a body: a mesh placed in the body's frame, its colour and
/// an optional texture (an index into SceneDesc::textures, sampled with the mesh's uvs).
struct Part {
  int mesh = -1;
  Eigen::Isometry3d X_BP = Eigen::Isometry3d::Identity();
  Eigen::Vector4f rgba{0.7f, 0.7f, 0.7f, 1.0f};
  int texture = -1;
};

/// The visual of one rigid body of the robot.
struct BodyVisual {
  std::vector<Part> parts;
};

/// How the floor looks.
struct FloorLook {
  Eigen::Vector3f rgb{0.62f, 0.60f, 0.56f};
  std::optional<Image> texture;  ///< tiled over the floor if set (RGB or grey)
  double texture_tile_m = 1.0;   ///< floor length one copy of the texture covers
};

/// The scene's description (immutable once built).
struct SceneDesc {
  std::vector<MeshData> meshes;
  std::vector<Image> textures;
  std::vector<BodyVisual> robot;      ///< every robot's bodies, in the physics world's body order
  double robot_bound_radius_m = 0.3;  ///< a sphere about body 0's origin holding the whole robot
  double arena_size_m = 10;           ///< square arena centred on the origin
  double fence_height_m = 0.15, fence_thickness_m = 0.1;
  Eigen::Vector2d nest{0, 0};
  double nest_radius_m = 0.25;
  double tag_size_m = 0.05, tag_thickness_m = 0.005;
  FloorLook floor;
  Eigen::Vector3f nest_rgb{0.80f, 0.72f, 0.35f};
  Eigen::Vector3f fence_rgb{0.45f, 0.40f, 0.35f};
  Eigen::Vector3f background_rgb{0.18f, 0.20f, 0.24f};
};

/// One tag at one instant: its box's centre frame (the printed face is the +z face)
/// and the tag36h11 id printed on it.
struct TagPose {
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  int id = 0;
};

/// The scene at one instant.
struct SceneState {
  std::vector<std::vector<Eigen::Isometry3d>> robots;  ///< per robot, X_WB of each body
  std::vector<TagPose> tags;
};

}  // namespace formica::render
