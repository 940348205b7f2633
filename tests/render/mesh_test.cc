#include "render/mesh.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/error.h"

namespace formica::render {
namespace {

namespace fs = std::filesystem;

const fs::path kOut = fs::path(FORMICA_BINARY_DIR) / "test-output" / "mesh";

// Writes `text` to kOut/name and returns the path.
std::string WriteFile(const std::string& name, const std::string& text) {
  fs::create_directories(kOut);
  const fs::path p = kOut / name;
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << text;
  return p.string();
}

Eigen::Vector3f Pos(const MeshData& m, std::uint32_t i) {
  return {m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]};
}
Eigen::Vector3f Nrm(const MeshData& m, std::uint32_t i) {
  return {m.normals[3 * i], m.normals[3 * i + 1], m.normals[3 * i + 2]};
}
Eigen::Vector2f Uv(const MeshData& m, std::uint32_t i) { return {m.uvs[2 * i], m.uvs[2 * i + 1]}; }

// The arrays agree in length and every index is in range.
::testing::AssertionResult WellFormed(const MeshData& m) {
  const std::size_t n = m.vertex_count();
  if (m.positions.size() != 3 * n || m.normals.size() != 3 * n || m.uvs.size() != 2 * n ||
      m.indices.size() % 3 != 0) {
    return ::testing::AssertionFailure()
           << "array sizes: positions " << m.positions.size() << " normals " << m.normals.size()
           << " uvs " << m.uvs.size() << " indices " << m.indices.size();
  }
  for (std::uint32_t i : m.indices) {
    if (i >= n) return ::testing::AssertionFailure() << "index " << i << " >= " << n;
  }
  return ::testing::AssertionSuccess();
}

// Every triangle's winding normal points away from `centre` (dot with the centroid's
// offset > 0), and every vertex normal is a unit vector on the same side as it.
::testing::AssertionResult FacesOutward(const MeshData& m, const Eigen::Vector3f& centre) {
  if (!WellFormed(m)) return WellFormed(m);
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const std::uint32_t* tri = &m.indices[3 * t];
    const Eigen::Vector3f a = Pos(m, tri[0]), b = Pos(m, tri[1]), c = Pos(m, tri[2]);
    const Eigen::Vector3f n = (b - a).cross(c - a);
    const Eigen::Vector3f centroid = (a + b + c) / 3 - centre;
    if (!(n.dot(centroid) > 0)) {
      return ::testing::AssertionFailure()
             << "triangle " << t << " faces inward: normal " << n.transpose() << ", centroid "
             << centroid.transpose();
    }
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f vn = Nrm(m, tri[k]);
      if (std::abs(vn.norm() - 1) > 1e-4f || !(vn.dot(n) > 0)) {
        return ::testing::AssertionFailure()
               << "triangle " << t << " vertex " << tri[k] << ": normal " << vn.transpose()
               << " disagrees with the winding normal " << n.normalized().transpose();
      }
    }
  }
  return ::testing::AssertionSuccess();
}

void ExpectBounds(const MeshData& m, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                  float tol = 1e-6f) {
  EXPECT_TRUE((m.min() - lo).cwiseAbs().maxCoeff() <= tol)
      << "min " << m.min().transpose() << " expected " << lo.transpose();
  EXPECT_TRUE((m.max() - hi).cwiseAbs().maxCoeff() <= tol)
      << "max " << m.max().transpose() << " expected " << hi.transpose();
}

// A closed box x in [1, 2], y in [0, 2], z in [0, 3] (off the origin, unequal sides, so
// a mirror or an axis swap shows); triangles counter-clockwise seen from outside.
const float kCube[8][3] = {{1, 0, 0}, {2, 0, 0}, {2, 2, 0}, {1, 2, 0},
                           {1, 0, 3}, {2, 0, 3}, {2, 2, 3}, {1, 2, 3}};
const int kCubeTris[12][3] = {{0, 3, 2}, {0, 2, 1}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                              {3, 7, 6}, {3, 6, 2}, {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};
const Eigen::Vector3f kCubeMin(1, 0, 0), kCubeMax(2, 2, 3);
const Eigen::Vector3f kCubeCentre(1.5f, 1, 1.5f);

std::string CubeObj(const std::string& header = "", const std::string& before_faces = "") {
  std::ostringstream s;
  s << header;
  for (const auto& v : kCube) s << "v " << v[0] << " " << v[1] << " " << v[2] << "\n";
  s << before_faces;
  for (const auto& t : kCubeTris) s << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return s.str();
}

std::string CubeStl() {
  std::ostringstream s;
  s << "solid cube\n";
  for (const auto& t : kCubeTris) {
    Eigen::Vector3f a(kCube[t[0]]), b(kCube[t[1]]), c(kCube[t[2]]);
    const Eigen::Vector3f n = (b - a).cross(c - a).normalized();
    s << "  facet normal " << n.x() << " " << n.y() << " " << n.z() << "\n    outer loop\n";
    for (int k = 0; k < 3; ++k) {
      s << "      vertex " << kCube[t[k]][0] << " " << kCube[t[k]][1] << " " << kCube[t[k]][2] << "\n";
    }
    s << "    endloop\n  endfacet\n";
  }
  s << "endsolid cube\n";
  return s.str();
}

// A Collada file holding the cube under a node translated by +0.5 z, declared Z_UP.
std::string CubeDae() {
  std::ostringstream pos, idx;
  for (const auto& v : kCube) pos << v[0] << " " << v[1] << " " << v[2] << " ";
  for (const auto& t : kCubeTris) idx << t[0] << " " << t[1] << " " << t[2] << " ";
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="cube" name="cube">
      <mesh>
        <source id="cube-pos">
          <float_array id="cube-pos-array" count="24">)" +
         pos.str() + R"(</float_array>
          <technique_common>
            <accessor source="#cube-pos-array" count="8" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="cube-vtx"><input semantic="POSITION" source="#cube-pos"/></vertices>
        <triangles count="12"><input semantic="VERTEX" source="#cube-vtx" offset="0"/><p>)" +
         idx.str() + R"(</p></triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene" name="scene">
      <node id="cube-node" name="cube-node">
        <translate>0 0 0.5</translate>
        <instance_geometry url="#cube"/>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
}

// Expects LoadMesh(path) to throw a ConfigError whose what() names the path.
void ExpectConfigError(const std::string& path, const Eigen::Vector3d& scale = {1, 1, 1}) {
  try {
    LoadMesh(path, scale);
    ADD_FAILURE() << "no error for " << path;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_EQ(e.field(), "mesh");
  }
}

// Tests that the box has 24 vertices, 12 triangles and bounds of exactly its size.
TEST(MeshTest, BoxBoundsEqualSize) {
  const MeshData m = MakeBox({0.3, 0.2, 0.1});
  EXPECT_EQ(m.vertex_count(), 24u);
  EXPECT_EQ(m.triangle_count(), 12u);
  ExpectBounds(m, {-0.15f, -0.1f, -0.05f}, {0.15f, 0.1f, 0.05f});
  EXPECT_FALSE(m.has_colour);
}

// Tests that the box's normals are flat: each is one of the six axis directions and
// equals its triangle's winding normal.
TEST(MeshTest, BoxNormalsAreFlat) {
  const MeshData m = MakeBox({1, 2, 3});
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const std::uint32_t* tri = &m.indices[3 * t];
    const Eigen::Vector3f n =
        (Pos(m, tri[1]) - Pos(m, tri[0])).cross(Pos(m, tri[2]) - Pos(m, tri[0])).normalized();
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(Nrm(m, tri[k]).isApprox(n, 1e-6f)) << t;
    EXPECT_FLOAT_EQ(n.cwiseAbs().maxCoeff(), 1.0f);
  }
}

// Tests the documented uvs of the box's +z face: (0,0) at (-x, -y), (1,0) at (+x, -y),
// (1,1) at (+x, +y), (0,1) at (-x, +y), so u grows with +x and v with +y.
TEST(MeshTest, BoxTopFaceUvCorners) {
  const MeshData m = MakeBox({2, 4, 6});
  int seen = 0;
  for (std::uint32_t i = 0; i < m.vertex_count(); ++i) {
    if (!Nrm(m, i).isApprox(Eigen::Vector3f::UnitZ())) continue;
    const Eigen::Vector3f p = Pos(m, i);
    ASSERT_FLOAT_EQ(p.z(), 3.0f);
    const Eigen::Vector2f expected(p.x() > 0 ? 1 : 0, p.y() > 0 ? 1 : 0);
    EXPECT_EQ(Uv(m, i), expected) << "corner " << p.transpose();
    ++seen;
  }
  EXPECT_EQ(seen, 4);
  // Every face uses each uv corner once.
  for (std::uint32_t i = 0; i < m.vertex_count(); ++i) {
    EXPECT_TRUE((Uv(m, i).array() == 0 || Uv(m, i).array() == 1).all()) << Uv(m, i).transpose();
  }
}

// Tests that the cylinder's bounds are its diameter and length, with its axis along z.
TEST(MeshTest, CylinderBoundsEqualSize) {
  const MeshData m = MakeCylinder(0.04, 0.025);
  ExpectBounds(m, {-0.04f, -0.04f, -0.0125f}, {0.04f, 0.04f, 0.0125f});
}

// Tests that the cylinder's side normals are radial (smooth) and its caps' flat.
TEST(MeshTest, CylinderNormals) {
  const MeshData m = MakeCylinder(2, 3, 16);
  for (std::uint32_t i = 0; i < m.vertex_count(); ++i) {
    const Eigen::Vector3f p = Pos(m, i), n = Nrm(m, i);
    if (std::abs(n.z()) > 0.5f) {
      EXPECT_FLOAT_EQ(n.z(), p.z() > 0 ? 1.0f : -1.0f);
    } else {
      EXPECT_NEAR(n.z(), 0, 1e-6);
      EXPECT_TRUE(n.isApprox(Eigen::Vector3f(p.x(), p.y(), 0) / 2, 1e-5f)) << p.transpose();
    }
  }
}

// Tests that the sphere's bounds are its diameter and its normals radial.
TEST(MeshTest, SphereBoundsEqualSize) {
  const MeshData m = MakeSphere(0.02);
  ExpectBounds(m, Eigen::Vector3f::Constant(-0.02f), Eigen::Vector3f::Constant(0.02f));
  for (std::uint32_t i = 0; i < m.vertex_count(); ++i) {
    EXPECT_TRUE(Nrm(m, i).isApprox(Pos(m, i) / 0.02f, 1e-5f));
  }
}

// Tests that the disc lies in z = 0 facing +z, with uvs mapped from xy in [-r, r].
TEST(MeshTest, DiscFacesUpWithPlanarUvs) {
  const MeshData m = MakeDisc(0.5, 32);
  ASSERT_TRUE(WellFormed(m));
  ExpectBounds(m, {-0.5f, -0.5f, 0}, {0.5f, 0.5f, 0});
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const std::uint32_t* tri = &m.indices[3 * t];
    const Eigen::Vector3f n = (Pos(m, tri[1]) - Pos(m, tri[0])).cross(Pos(m, tri[2]) - Pos(m, tri[0]));
    EXPECT_GT(n.z(), 0) << t;
  }
  for (std::uint32_t i = 0; i < m.vertex_count(); ++i) {
    EXPECT_EQ(Nrm(m, i), Eigen::Vector3f::UnitZ());
    const Eigen::Vector2f expected = Pos(m, i).head<2>() / (2 * 0.5f) + Eigen::Vector2f::Constant(0.5f);
    EXPECT_LT((Uv(m, i) - expected).norm(), 1e-6f) << Uv(m, i).transpose();
  }
}

// Tests that every triangle of every closed primitive faces outward, with vertex normals
// that agree with the winding, including odd segment counts.
TEST(MeshTest, PrimitivesFaceOutward) {
  EXPECT_TRUE(FacesOutward(MakeBox({0.24, 0.18, 0.06}), Eigen::Vector3f::Zero()));
  EXPECT_TRUE(FacesOutward(MakeCylinder(0.04, 0.025), Eigen::Vector3f::Zero()));
  EXPECT_TRUE(FacesOutward(MakeCylinder(1, 5, 3), Eigen::Vector3f::Zero()));
  EXPECT_TRUE(FacesOutward(MakeCylinder(0.008, 0.1, 7), Eigen::Vector3f::Zero()));
  EXPECT_TRUE(FacesOutward(MakeSphere(0.02), Eigen::Vector3f::Zero()));
  EXPECT_TRUE(FacesOutward(MakeSphere(1, 2, 3), Eigen::Vector3f::Zero()));
  EXPECT_TRUE(FacesOutward(MakeSphere(3, 5, 7), Eigen::Vector3f::Zero()));
}

// Tests that the generators refuse sizes no shape has.
TEST(MeshTest, PrimitivesRejectBadSizes) {
  EXPECT_THROW(MakeBox({0, 1, 1}), std::logic_error);
  EXPECT_THROW(MakeCylinder(-1, 1), std::logic_error);
  EXPECT_THROW(MakeCylinder(1, 1, 2), std::logic_error);
  EXPECT_THROW(MakeSphere(1, 1, 8), std::logic_error);
  EXPECT_THROW(MakeDisc(0), std::logic_error);
}

// Tests that Append re-indexes the appended triangles and keeps both meshes' bounds.
TEST(MeshTest, AppendMergesMeshes) {
  MeshData m;
  EXPECT_EQ(m.min(), Eigen::Vector3f::Zero());
  EXPECT_EQ(m.max(), Eigen::Vector3f::Zero());
  m.Append(MakeBox({1, 1, 1}));
  MeshData disc = MakeDisc(2, 8);
  disc.has_colour = true;
  disc.colour = {1, 0, 0, 1};
  m.Append(disc);
  ASSERT_TRUE(WellFormed(m));
  EXPECT_EQ(m.vertex_count(), 24u + 9u);
  EXPECT_EQ(m.triangle_count(), 12u + 8u);
  EXPECT_EQ(m.indices[36], 24u);  // the disc's centre
  ExpectBounds(m, {-2, -2, -0.5f}, {2, 2, 0.5f});
  EXPECT_TRUE(m.has_colour);
  EXPECT_EQ(m.colour, Eigen::Vector4f(1, 0, 0, 1));
}

// Tests that an OBJ file loads with its triangles, bounds and generated normals, that
// a scale of (2, 1, 1) doubles the x bounds, and that several objects are merged.
TEST(MeshTest, LoadsObj) {
  const std::string path = WriteFile("cube.obj", CubeObj());
  const MeshData m = LoadMesh(path);
  EXPECT_EQ(m.triangle_count(), 12u);
  ExpectBounds(m, kCubeMin, kCubeMax);
  EXPECT_TRUE(FacesOutward(m, kCubeCentre));
  EXPECT_FALSE(m.has_colour);

  const MeshData wide = LoadMesh(path, {2, 1, 1});
  EXPECT_EQ(wide.triangle_count(), 12u);
  ExpectBounds(wide, {2, 0, 0}, {4, 2, 3});
  EXPECT_TRUE(FacesOutward(wide, {3, 1, 1.5f}));

  // Two objects in one file become one mesh.
  const std::string two = WriteFile("two.obj", CubeObj("o a\n") + "o b\nv 5 5 5\nv 6 5 5\nv 5 6 5\nf 9 10 11\n");
  const MeshData both = LoadMesh(two);
  EXPECT_EQ(both.triangle_count(), 13u);
  ExpectBounds(both, kCubeMin, {6, 6, 5});
}

// Tests that a mirroring scale mirrors the mesh and keeps its triangles facing outward.
TEST(MeshTest, MirroredScaleKeepsTrianglesOutward) {
  const std::string path = WriteFile("cube_mirror.obj", CubeObj());
  const MeshData m = LoadMesh(path, {-1, 1, 1});
  EXPECT_EQ(m.triangle_count(), 12u);
  ExpectBounds(m, {-2, 0, 0}, {-1, 2, 3});
  EXPECT_TRUE(FacesOutward(m, {-1.5f, 1, 1.5f}));

  // Two mirrors make a rotation: the winding is kept.
  const MeshData twice = LoadMesh(path, {-1, -1, 1});
  ExpectBounds(twice, {-2, -2, 0}, {-1, 0, 3});
  EXPECT_TRUE(FacesOutward(twice, {-1.5f, -1, 1.5f}));
}

// Tests that a non-uniform scale transforms normals by the inverse transpose: a sloped
// quad's vertex normals stay perpendicular to it after stretching x.
TEST(MeshTest, ScaledNormalsStayPerpendicular) {
  const std::string path = WriteFile("slope.obj",
                                     "v 0 0 0\nv 1 0 1\nv 1 1 1\nv 0 1 0\nvn -1 0 1\n"
                                     "f 1//1 2//1 3//1\nf 1//1 3//1 4//1\n");
  for (const Eigen::Vector3d& scale : {Eigen::Vector3d(2, 1, 1), Eigen::Vector3d(1, 3, 0.5),
                                       Eigen::Vector3d(-2, 1, 1)}) {
    const MeshData m = LoadMesh(path, scale);
    ASSERT_EQ(m.triangle_count(), 2u);
    ExpectBounds(m, Eigen::Vector3d::Zero().cwiseMin(scale).cast<float>(),
                 Eigen::Vector3d::Zero().cwiseMax(scale).cast<float>());
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const std::uint32_t* tri = &m.indices[3 * t];
      const Eigen::Vector3f n =
          (Pos(m, tri[1]) - Pos(m, tri[0])).cross(Pos(m, tri[2]) - Pos(m, tri[0])).normalized();
      for (int k = 0; k < 3; ++k) {
        EXPECT_TRUE(Nrm(m, tri[k]).isApprox(n, 1e-5f))
            << "scale " << scale.transpose() << ": normal " << Nrm(m, tri[k]).transpose()
            << ", face " << n.transpose();
      }
    }
  }
}

// Tests that a zero scale is refused as a configuration error.
TEST(MeshTest, ZeroScaleThrows) {
  ExpectConfigError(WriteFile("cube_zero.obj", CubeObj()), {1, 0, 1});
}

// Tests that texture coordinates from set 0 come through, and zeros where there are none.
TEST(MeshTest, ObjTextureCoordinates) {
  const std::string path = WriteFile("quad_uv.obj",
                                     "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                     "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                                     "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n");
  const MeshData m = LoadMesh(path);
  ASSERT_TRUE(WellFormed(m));
  EXPECT_EQ(m.triangle_count(), 2u);
  for (std::uint32_t i = 0; i < m.vertex_count(); ++i) {
    EXPECT_EQ(Uv(m, i), Pos(m, i).head<2>());
    EXPECT_TRUE(Nrm(m, i).isApprox(Eigen::Vector3f::UnitZ()));
  }
  const MeshData plain = LoadMesh(WriteFile("cube_nouv.obj", CubeObj()));
  for (float u : plain.uvs) EXPECT_EQ(u, 0.0f);
}

// Tests that an OBJ's material (an mtl file with Kd) gives the mesh its colour.
TEST(MeshTest, ObjMaterialColour) {
  WriteFile("red.mtl", "newmtl red\nKd 0.8 0.1 0.2\n");
  const std::string path = WriteFile("cube_red.obj", CubeObj("mtllib red.mtl\n", "usemtl red\n"));
  const MeshData m = LoadMesh(path);
  EXPECT_EQ(m.triangle_count(), 12u);
  ASSERT_TRUE(m.has_colour);
  EXPECT_TRUE(m.colour.isApprox(Eigen::Vector4f(0.8f, 0.1f, 0.2f, 1.0f), 1e-6f)) << m.colour.transpose();
}

// Tests that an ascii STL file loads with its triangles and bounds, facing outward.
TEST(MeshTest, LoadsAsciiStl) {
  const std::string path = WriteFile("cube.stl", CubeStl());
  const MeshData m = LoadMesh(path);
  EXPECT_EQ(m.triangle_count(), 12u);
  ExpectBounds(m, kCubeMin, kCubeMax);
  EXPECT_TRUE(FacesOutward(m, kCubeCentre));
  EXPECT_FALSE(m.has_colour);
  ExpectBounds(LoadMesh(path, {2, 1, 1}), {2, 0, 0}, {4, 2, 3});
}

// Tests that a Collada file loads with its node transform applied and its Z_UP axis
// ignored: coordinates come out as written (only shifted by the node's +0.5 z), in the
// file's unit.
TEST(MeshTest, LoadsDaeAsWritten) {
  const std::string path = WriteFile("cube.dae", CubeDae());
  const MeshData m = LoadMesh(path);
  EXPECT_EQ(m.triangle_count(), 12u);
  ExpectBounds(m, kCubeMin + Eigen::Vector3f(0, 0, 0.5f), kCubeMax + Eigen::Vector3f(0, 0, 0.5f));
  EXPECT_TRUE(FacesOutward(m, kCubeCentre + Eigen::Vector3f(0, 0, 0.5f)));
  const MeshData mirrored = LoadMesh(path, {-1, 1, 1});
  EXPECT_TRUE(FacesOutward(mirrored, {-1.5f, 1, 2}));

  // The file's <unit meter> is applied (as URDF tools do): centimetres become metres.
  std::string cm = CubeDae();
  cm.replace(cm.find("meter=\"1\""), 9, "meter=\"0.01\"");
  const MeshData small = LoadMesh(WriteFile("cube_cm.dae", cm));
  ExpectBounds(small, 0.01f * (kCubeMin + Eigen::Vector3f(0, 0, 0.5f)),
               0.01f * (kCubeMax + Eigen::Vector3f(0, 0, 0.5f)));
}

// Tests that a missing file is a ConfigError naming it.
TEST(MeshTest, MissingFileThrows) {
  ExpectConfigError((kOut / "no_such_mesh.obj").string());
  ExpectConfigError(kOut.string());  // a directory
}

// Tests that random bytes named .obj or .stl are a ConfigError naming the file, not a crash.
TEST(MeshTest, GarbageFileThrows) {
  std::mt19937 rng(12345);
  for (const char* name : {"garbage.obj", "garbage.stl", "garbage.dae"}) {
    std::string bytes(4096, '\0');
    for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
    ExpectConfigError(WriteFile(name, bytes));
  }
}

// Tests that a file without triangles (empty, or only points and lines) is a ConfigError.
TEST(MeshTest, FileWithoutTrianglesThrows) {
  ExpectConfigError(WriteFile("empty.obj", ""));
  ExpectConfigError(WriteFile("comments.obj", "# nothing here\n"));
  ExpectConfigError(WriteFile("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\np 1\n"));
  ExpectConfigError(WriteFile("empty.stl", "solid empty\nendsolid empty\n"));
}

// Tests that the iAnt's chassis mesh fills the URDF's chassis box (0.24 x 0.18 x 0.06 m,
// centred at the origin), faces outward everywhere and carries the chassis colour.
TEST(MeshTest, IantChassisMesh) {
  const std::string path = std::string(FORMICA_SOURCE_DIR) + "/models/iant/meshes/chassis.obj";
  const MeshData m = LoadMesh(path);
  EXPECT_GT(m.triangle_count(), 12u);
  EXPECT_LE(m.triangle_count(), 400u);
  ExpectBounds(m, {-0.12f, -0.09f, -0.03f}, {0.12f, 0.09f, 0.03f}, 1e-6f);
  EXPECT_TRUE(FacesOutward(m, Eigen::Vector3f::Zero()));
  EXPECT_TRUE(m.has_colour);
  EXPECT_TRUE(m.colour.isApprox(Eigen::Vector4f(0.15f, 0.35f, 0.75f, 1.0f), 1e-6f));
}

}  // namespace
}  // namespace formica::render
