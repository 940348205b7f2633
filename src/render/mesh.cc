#include "render/mesh.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numbers>
#include <system_error>

#include <Eigen/Geometry>
#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "core/error.h"

namespace formica::render {

namespace {

constexpr double kPi = std::numbers::pi;

// Appends one vertex (position, normal, uv) and returns its index.
std::uint32_t AddVertex(MeshData& m, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                        double u, double v) {
  const auto index = static_cast<std::uint32_t>(m.vertex_count());
  for (int k = 0; k < 3; ++k) m.positions.push_back(static_cast<float>(p[k]));
  for (int k = 0; k < 3; ++k) m.normals.push_back(static_cast<float>(n[k]));
  m.uvs.push_back(static_cast<float>(u));
  m.uvs.push_back(static_cast<float>(v));
  return index;
}

void AddTriangle(MeshData& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  m.indices.push_back(a);
  m.indices.push_back(b);
  m.indices.push_back(c);
}

Eigen::Vector3f Position(const MeshData& m, std::uint32_t i) {
  return {m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]};
}

// Replaces every zero-length or non-finite normal by the area-weighted mean of the
// normals of the triangles using that vertex (or +z where it has none): a degenerate
// triangle in a file must never reach the shader as NaN.
void RepairNormals(MeshData& m) {
  const std::size_t n = m.vertex_count();
  std::vector<std::uint8_t> bad(n, 0);
  bool any = false;
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3f v(m.normals[3 * i], m.normals[3 * i + 1], m.normals[3 * i + 2]);
    const float len = v.norm();
    if (!std::isfinite(len) || len < 1e-12f) {
      bad[i] = 1;
      any = true;
    }
  }
  if (!any) return;

  // Accumulate face normals (their length is twice the area) onto the bad vertices.
  std::vector<Eigen::Vector3f> sum(n, Eigen::Vector3f::Zero());
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const std::uint32_t* tri = &m.indices[3 * t];
    const Eigen::Vector3f face =
        (Position(m, tri[1]) - Position(m, tri[0])).cross(Position(m, tri[2]) - Position(m, tri[0]));
    if (!face.allFinite()) continue;
    for (int k = 0; k < 3; ++k) {
      if (bad[tri[k]]) sum[tri[k]] += face;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!bad[i]) continue;
    Eigen::Vector3f v = sum[i].norm() > 0 ? Eigen::Vector3f(sum[i].normalized())
                                          : Eigen::Vector3f::UnitZ();
    for (int k = 0; k < 3; ++k) m.normals[3 * i + k] = v[k];
  }
}

// The diffuse colour of the first mesh (in file order) whose material is one the
// file gives, if any. Assimp's stand-in material (AI_DEFAULT_MATERIAL_NAME, which
// the OBJ and STL readers add for meshes without one) does not count: a plain file
// has no colour of its own.
bool FileColour(const aiScene& scene, Eigen::Vector4f& colour) {
  for (unsigned mi = 0; mi < scene.mNumMeshes; ++mi) {
    const aiMesh* mesh = scene.mMeshes[mi];
    if (mesh == nullptr || mesh->mMaterialIndex >= scene.mNumMaterials) continue;
    const aiMaterial* material = scene.mMaterials[mesh->mMaterialIndex];
    if (material == nullptr) continue;
    aiString name;
    if (material->Get(AI_MATKEY_NAME, name) == aiReturn_SUCCESS &&
        std::strcmp(name.C_Str(), AI_DEFAULT_MATERIAL_NAME) == 0) {
      continue;
    }
    aiColor4D diffuse(0.7f, 0.7f, 0.7f, 1.0f);
    if (material->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) != aiReturn_SUCCESS) continue;
    Eigen::Vector4f c(diffuse.r, diffuse.g, diffuse.b, diffuse.a);
    if (!c.allFinite()) continue;
    colour = c.cwiseMax(0.0f).cwiseMin(1.0f);
    return true;
  }
  return false;
}

}  // namespace

Eigen::Vector3f MeshData::min() const {
  if (positions.empty()) return Eigen::Vector3f::Zero();
  Eigen::Vector3f lo = Position(*this, 0);
  for (std::size_t i = 1; i < vertex_count(); ++i) {
    lo = lo.cwiseMin(Position(*this, static_cast<std::uint32_t>(i)));
  }
  return lo;
}

Eigen::Vector3f MeshData::max() const {
  if (positions.empty()) return Eigen::Vector3f::Zero();
  Eigen::Vector3f hi = Position(*this, 0);
  for (std::size_t i = 1; i < vertex_count(); ++i) {
    hi = hi.cwiseMax(Position(*this, static_cast<std::uint32_t>(i)));
  }
  return hi;
}

void MeshData::Append(const MeshData& other) {
  const std::size_t base = vertex_count();
  const std::size_t added = other.vertex_count();
  FORMICA_THROW_UNLESS(base + added <= std::numeric_limits<std::uint32_t>::max(), base, added);

  // Vertices: positions always; normals and uvs padded with zeros where `other`
  // lacks them, so the per-vertex arrays stay aligned.
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  normals.resize(3 * base, 0.0f);
  uvs.resize(2 * base, 0.0f);
  for (std::size_t i = 0; i < 3 * added; ++i) {
    normals.push_back(i < other.normals.size() ? other.normals[i] : 0.0f);
  }
  for (std::size_t i = 0; i < 2 * added; ++i) {
    uvs.push_back(i < other.uvs.size() ? other.uvs[i] : 0.0f);
  }

  // Triangles, re-indexed past this mesh's vertices.
  indices.reserve(indices.size() + other.indices.size());
  for (std::uint32_t i : other.indices) indices.push_back(static_cast<std::uint32_t>(base + i));

  // A mesh without a colour of its own takes the appended one's.
  if (!has_colour && other.has_colour) {
    has_colour = true;
    colour = other.colour;
  }
}

MeshData LoadMesh(const std::string& path, const Eigen::Vector3d& scale) {
  // Check what assimp would report less clearly: the file and the scale.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw ConfigError(path, "mesh", "file not found (or not a regular file)");
  }
  if (!scale.allFinite() || (scale.array() == 0.0).any()) {
    throw ConfigError(path, "mesh",
                      "scale must be finite and non-zero on every axis (got " +
                          std::to_string(scale.x()) + " " + std::to_string(scale.y()) + " " +
                          std::to_string(scale.z()) + ")");
  }

  // Import. No logger is attached (assimp's default is its silent NullLogger), so
  // nothing is printed; failures come back through GetErrorString(). Point and line
  // primitives are dropped by SortByPType; Collada's <up_axis> is not applied.
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_GenSmoothNormals | aiProcess_PreTransformVertices |
                         aiProcess_SortByPType | aiProcess_ValidateDataStructure;
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFile(path, flags);
  } catch (const std::exception& e) {
    // Assimp catches its own errors; this is only a belt for a reader that does not.
    throw ConfigError(path, "mesh", std::string("cannot read the file: ") + e.what());
  }
  if (scene == nullptr) {
    throw ConfigError(path, "mesh", std::string("cannot read the file: ") + importer.GetErrorString());
  }
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || scene->mNumMeshes == 0) {
    throw ConfigError(path, "mesh", "the file holds no triangles");
  }

  // Per-axis scale S: positions p' = S p; normals n' = S^-T n = n / s, normalised.
  // A mirroring scale (negative determinant) turns each triangle inside out, so its
  // winding is reversed to keep it facing outwards.
  const Eigen::Array3d s = scale.array();
  const bool mirrored = s.prod() < 0.0;

  MeshData out;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* mesh = scene->mMeshes[mi];
    if (mesh == nullptr || mesh->mVertices == nullptr ||
        (mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) {
      continue;
    }
    const std::size_t base = out.vertex_count();
    if (base + mesh->mNumVertices > std::numeric_limits<std::uint32_t>::max()) {
      throw ConfigError(path, "mesh", "too many vertices");
    }

    // Vertices.
    const aiVector3D* uv0 = mesh->HasTextureCoords(0) ? mesh->mTextureCoords[0] : nullptr;
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      const Eigen::Vector3d pos = Eigen::Array3d(p.x, p.y, p.z) * s;
      if (!pos.allFinite()) {
        throw ConfigError(path, "mesh", "vertex " + std::to_string(v) + " of mesh " +
                                            std::to_string(mi) + " is not finite");
      }
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      if (mesh->mNormals != nullptr) {
        const aiVector3D& a = mesh->mNormals[v];
        n = Eigen::Array3d(a.x, a.y, a.z) / s;
        const double len = n.norm();
        n = (std::isfinite(len) && len > 0.0) ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
      }
      const double u = uv0 != nullptr ? uv0[v].x : 0.0;
      const double w = uv0 != nullptr ? uv0[v].y : 0.0;
      AddVertex(out, pos, n, std::isfinite(u) ? u : 0.0, std::isfinite(w) ? w : 0.0);
    }

    // Triangles (anything else that survived is skipped).
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3 || face.mIndices == nullptr) continue;
      const unsigned a = face.mIndices[0], b = face.mIndices[1], c = face.mIndices[2];
      if (a >= mesh->mNumVertices || b >= mesh->mNumVertices || c >= mesh->mNumVertices) {
        throw ConfigError(path, "mesh", "face " + std::to_string(f) + " of mesh " +
                                            std::to_string(mi) + " indexes past its vertices");
      }
      const auto ia = static_cast<std::uint32_t>(base + a);
      const auto ib = static_cast<std::uint32_t>(base + b);
      const auto ic = static_cast<std::uint32_t>(base + c);
      if (mirrored) {
        AddTriangle(out, ia, ic, ib);
      } else {
        AddTriangle(out, ia, ib, ic);
      }
    }
  }
  if (out.triangle_count() == 0) {
    throw ConfigError(path, "mesh", "the file holds no triangles");
  }

  RepairNormals(out);
  out.has_colour = FileColour(*scene, out.colour);
  return out;
}

MeshData MakeBox(const Eigen::Vector3d& size) {
  FORMICA_THROW_UNLESS((size.array() > 0.0).all() && size.allFinite(), size.transpose());
  const Eigen::Vector3d h = size / 2;

  // Each face: its outward normal n and the directions du, dv its u and v run along,
  // with du x dv = n so corners (0,0) (1,0) (1,1) (0,1) go counter-clockwise seen
  // from outside. The +z face has u along +x and v along +y: uv (0,0) is the corner
  // (-x/2, -y/2, +z/2), (1,1) the corner (+x/2, +y/2, +z/2). So a texture whose v = 0
  // is the image's bottom row (OpenGL's convention) lies right way up seen from above
  // with +x to the right and +y up the page. The other faces: -z u +x, v -y;
  // +x u +y, v +z; -x u -y, v +z; +y u -x, v +z; -y u +x, v +z (each side face reads
  // upright, seen from outside, with +z up).
  struct Face {
    Eigen::Vector3d n, du, dv;
  };
  const Face faces[6] = {
      {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()},
      {-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY()},
      {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()},
      {-Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()},
      {Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()},
      {-Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()},
  };

  MeshData m;
  for (const Face& f : faces) {
    // Corner at (u, v) is centre + (2u - 1) du + (2v - 1) dv, scaled to the half size.
    auto corner = [&](double u, double v) {
      const Eigen::Vector3d p = f.n + (2 * u - 1) * f.du + (2 * v - 1) * f.dv;
      return AddVertex(m, p.cwiseProduct(h), f.n, u, v);
    };
    const std::uint32_t a = corner(0, 0), b = corner(1, 0), c = corner(1, 1), d = corner(0, 1);
    AddTriangle(m, a, b, c);
    AddTriangle(m, a, c, d);
  }
  return m;
}

MeshData MakeCylinder(double radius, double length, int segments) {
  FORMICA_THROW_UNLESS(radius > 0 && length > 0 && segments >= 3, radius, length, segments);
  const double z0 = -length / 2, z1 = length / 2;
  MeshData m;

  // Side: a ring of (segments + 1) columns, the seam doubled so u runs 0..1 around;
  // normals are radial (smooth). Angle increases anticlockwise seen from +z, so
  // bottom-left, bottom-right, top-right is counter-clockwise seen from outside.
  for (int i = 0; i <= segments; ++i) {
    const double t = 2 * kPi * (i % segments) / segments;
    const Eigen::Vector3d radial(std::cos(t), std::sin(t), 0);
    const double u = static_cast<double>(i) / segments;
    AddVertex(m, radius * radial + Eigen::Vector3d(0, 0, z0), radial, u, 0);
    AddVertex(m, radius * radial + Eigen::Vector3d(0, 0, z1), radial, u, 1);
  }
  for (int i = 0; i < segments; ++i) {
    const auto b0 = static_cast<std::uint32_t>(2 * i), t0 = b0 + 1;
    const std::uint32_t b1 = b0 + 2, t1 = b0 + 3;
    AddTriangle(m, b0, b1, t1);
    AddTriangle(m, b0, t1, t0);
  }

  // Caps: flat normals, uv mapped from xy in [-r, r] to [0, 1]; the top fans
  // anticlockwise seen from +z, the bottom the other way round.
  for (int cap = 0; cap < 2; ++cap) {
    const double z = cap == 0 ? z1 : z0;
    const Eigen::Vector3d n(0, 0, cap == 0 ? 1 : -1);
    const std::uint32_t centre = AddVertex(m, Eigen::Vector3d(0, 0, z), n, 0.5, 0.5);
    for (int i = 0; i < segments; ++i) {
      const double t = 2 * kPi * i / segments;
      const double x = std::cos(t), y = std::sin(t);
      AddVertex(m, Eigen::Vector3d(radius * x, radius * y, z), n, 0.5 + 0.5 * x, 0.5 + 0.5 * y);
    }
    for (int i = 0; i < segments; ++i) {
      const std::uint32_t a = centre + 1 + static_cast<std::uint32_t>(i);
      const std::uint32_t b = centre + 1 + static_cast<std::uint32_t>((i + 1) % segments);
      if (cap == 0) {
        AddTriangle(m, centre, a, b);
      } else {
        AddTriangle(m, centre, b, a);
      }
    }
  }
  return m;
}

MeshData MakeSphere(double radius, int stacks, int slices) {
  FORMICA_THROW_UNLESS(radius > 0 && stacks >= 2 && slices >= 3, radius, stacks, slices);
  MeshData m;

  // Vertices on a (stacks + 1) x (slices + 1) grid: row i at polar angle pi i / stacks
  // from +z (row 0 the north pole), column j at azimuth 2 pi j / slices; u = j / slices,
  // v = 1 - i / stacks (v = 1 at the north pole). Normals are radial.
  const int cols = slices + 1;
  for (int i = 0; i <= stacks; ++i) {
    const double theta = kPi * i / stacks;
    for (int j = 0; j <= slices; ++j) {
      const double phi = 2 * kPi * (j % slices) / slices;
      const Eigen::Vector3d n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
      AddVertex(m, radius * n, n, static_cast<double>(j) / slices,
                1.0 - static_cast<double>(i) / stacks);
    }
  }

  // Quads between rows i and i + 1: seen from outside, azimuth increases to the right
  // and i downwards, so (lower-left, lower-right, upper-right, upper-left) is
  // counter-clockwise. The triangle that would collapse onto a pole is left out.
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const auto ul = static_cast<std::uint32_t>(i * cols + j), ur = ul + 1;
      const auto ll = static_cast<std::uint32_t>((i + 1) * cols + j), lr = ll + 1;
      if (i != stacks - 1) AddTriangle(m, ll, lr, ur);
      if (i != 0) AddTriangle(m, ll, ur, ul);
    }
  }
  return m;
}

MeshData MakeDisc(double radius, int segments) {
  FORMICA_THROW_UNLESS(radius > 0 && segments >= 3, radius, segments);
  MeshData m;

  // A fan around the centre, anticlockwise seen from +z; uv maps xy in [-r, r] to [0, 1].
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  const std::uint32_t centre = AddVertex(m, Eigen::Vector3d::Zero(), n, 0.5, 0.5);
  for (int i = 0; i < segments; ++i) {
    const double t = 2 * kPi * i / segments;
    const double x = std::cos(t), y = std::sin(t);
    AddVertex(m, Eigen::Vector3d(radius * x, radius * y, 0), n, 0.5 + 0.5 * x, 0.5 + 0.5 * y);
  }
  for (int i = 0; i < segments; ++i) {
    AddTriangle(m, centre, centre + 1 + static_cast<std::uint32_t>(i),
                centre + 1 + static_cast<std::uint32_t>((i + 1) % segments));
  }
  return m;
}

}  // namespace formica::render
