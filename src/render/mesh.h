#pragma once
/// @file
/// Triangle meshes for drawing: loaded through assimp (OBJ, STL, DAE and the
/// other formats assimp reads) or generated for URDF primitives. Vertices are in
/// the shape's own frame (URDF conventions: a cylinder's axis is z, centred at
/// the origin), metres.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace formica::render {

/// An indexed triangle mesh. positions/normals: 3 floats per vertex; uvs: 2 floats
/// per vertex (zeros where the source has none); indices: 3 per triangle.
struct MeshData {
  std::vector<float> positions;
  std::vector<float> normals;
  std::vector<float> uvs;
  std::vector<std::uint32_t> indices;
  /// The colour the file gives its (first) material, if any, as RGBA in [0, 1].
  bool has_colour = false;
  Eigen::Vector4f colour{0.7f, 0.7f, 0.7f, 1.0f};

  std::size_t vertex_count() const { return positions.size() / 3; }
  std::size_t triangle_count() const { return indices.size() / 3; }
  /// Axis-aligned bounds of the positions (min, max); zeros for an empty mesh.
  Eigen::Vector3f min() const;
  Eigen::Vector3f max() const;
  /// Appends `other`'s triangles to this mesh.
  void Append(const MeshData& other);
};

/// Loads every mesh of a file into one MeshData, node transforms applied, scaled by
/// `scale` per axis (a URDF <mesh scale>); normals are generated where the file has
/// none, and a negative scale keeps triangles facing outwards. Collada's up axis is
/// ignored: coordinates are taken as written, in the link's frame (as URDF tools do).
/// Throws ConfigError(path, "mesh", reason) for a missing, unreadable or empty file.
MeshData LoadMesh(const std::string& path, const Eigen::Vector3d& scale = {1, 1, 1});

/// A box of full extents `size`, centred at the origin, with flat normals and per-face
/// uvs (the +z face maps u to +x and v to +y, so a texture reads right way up from above).
MeshData MakeBox(const Eigen::Vector3d& size);
/// A closed cylinder along z, centred at the origin, `segments` around.
MeshData MakeCylinder(double radius, double length, int segments = 24);
/// A UV sphere centred at the origin.
MeshData MakeSphere(double radius, int stacks = 12, int slices = 24);
/// A flat disc in the z = 0 plane facing +z.
MeshData MakeDisc(double radius, int segments = 48);

}  // namespace formica::render
