// The off-screen renderer: what it draws is where geometry says it is.
#include <cmath>
#include <filesystem>
#include <string>

#include <tuple>

#include <gtest/gtest.h>

#include "render/camera.h"
#include "render/gl.h"
#include "tests/render/offscreen.h"
#include "render/image.h"
#include "render/mesh.h"
#include "render/renderer.h"
#include "vision/tag_family.h"

namespace formica::render {
namespace {


std::string OutPath(const std::string& name) {
  const std::string dir = std::string(FORMICA_BINARY_DIR) + "/render_test_out";
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

Eigen::Isometry3d FloorPose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

SceneDesc PlainScene() {
  SceneDesc s;
  s.arena_size_m = 4;
  s.nest = {0, 0};
  return s;
}

TEST(CameraTest, ProjectionAndBackProjectionAgree) {
  CameraView cam;
  cam.K = Intrinsics{160, 120, 62.0 * M_PI / 180.0};
  cam.X_WC = LookAt({0.3, -0.1, 0.2}, {0.35, -0.1, 0.0});
  for (double x : {0.30, 0.35, 0.40}) {
    for (double y : {-0.15, -0.1, -0.05}) {
      const auto uv = ProjectToPixel(cam, {x, y, 0});
      ASSERT_TRUE(uv.has_value());
      const auto p = PixelToFloor(cam, *uv);
      ASSERT_TRUE(p.has_value());
      EXPECT_NEAR(p->x(), x, 1e-9);
      EXPECT_NEAR(p->y(), y, 1e-9);
    }
  }
  // The optical axis lands on the image centre; a point behind the camera projects nowhere.
  const auto centre = ProjectToPixel(cam, {0.35, -0.1, 0.0});
  EXPECT_NEAR(centre->x(), 80, 1e-9);
  EXPECT_NEAR(centre->y(), 60, 1e-9);
  EXPECT_FALSE(ProjectToPixel(cam, {0.2, -0.1, 0.3}).has_value());
  // Image up is the world's +z projected (here: +x, the direction of view's tilt).
  const auto ahead = ProjectToPixel(cam, {0.38, -0.1, 0.0});
  EXPECT_LT(ahead->y(), 60);
  // Image left is +y of the camera link: world +y when looking forward along +x.
  const auto left = ProjectToPixel(cam, {0.35, -0.07, 0.0});
  EXPECT_LT(left->x(), 80);
}

TEST(CameraTest, LookAtIsARotation) {
  const Eigen::Isometry3d X = LookAt({1, 2, 3}, {0, 0, 0});
  EXPECT_NEAR((X.linear().transpose() * X.linear() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
  EXPECT_NEAR(X.linear().determinant(), 1, 1e-12);
  // Straight down: still a rotation, image up along world +y.
  const Eigen::Isometry3d D = LookAt({0, 0, 5}, {0, 0, 0});
  EXPECT_NEAR(D.linear().determinant(), 1, 1e-12);
  EXPECT_NEAR(D.linear().col(2).y(), 1, 1e-12);
}

TEST(RenderTest, DownCameraSeesTheTagsCellsWhereGeometrySaysTheyAre) {
  REQUIRE_OFFSCREEN();
  SceneDesc scene = PlainScene();
  Renderer renderer(scene);
  const int id = 17;
  const double yaw = 0.4;
  SceneState state;
  state.tags.push_back({FloorPose(0.3, -0.2, 0.5 * scene.tag_thickness_m, yaw), id});
  CameraView cam;
  cam.K = Intrinsics{160, 120, 62.0 * M_PI / 180.0};
  // 0.2 m above the floor, a little off the tag and tilted, as a robot's camera would be.
  cam.X_WC = LookAt({0.31, -0.195, 0.2}, {0.3, -0.2, 0.0}, {1, 0.2, 0});
  const Image image = renderer.Render(state, cam, 1);
  WritePng(OutPath("down_camera_tag17.png"), image);
  EXPECT_EQ(renderer.last_frame().tags_drawn, 1);

  const vision::TagImage printed = vision::Tag36h11Image(id);
  const int n = printed.size;
  const double s = scene.tag_size_m;
  int dark = 0, light = 0;
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col < n; ++col) {
      // Cell centre on the tag's top face: columns along the tag's +x, row 0 at its +y edge.
      const Eigen::Vector3d p_T((-0.5 + (col + 0.5) / n) * s, (0.5 - (row + 0.5) / n) * s, 0.5 * scene.tag_thickness_m);
      const Eigen::Vector3d p_W = state.tags[0].X_WT * p_T;
      const auto uv = ProjectToPixel(cam, p_W);
      ASSERT_TRUE(uv.has_value());
      const int u = static_cast<int>(std::floor(uv->x())), v = static_cast<int>(std::floor(uv->y()));
      ASSERT_TRUE(u >= 0 && u < 160 && v >= 0 && v < 120);
      const int pixel = image.at(u, v);
      if (printed.at(col, row) < 128) {
        EXPECT_LT(pixel, 60) << "cell (" << col << "," << row << ") should be black";
        ++dark;
      } else {
        EXPECT_GT(pixel, 200) << "cell (" << col << "," << row << ") should be white";
        ++light;
      }
    }
  }
  EXPECT_GT(dark, 30);
  EXPECT_GT(light, 30);
  // Far from the tag the camera sees plain floor, neither black nor white.
  const int corner = image.at(3, 3);
  EXPECT_GT(corner, 80);
  EXPECT_LT(corner, 190);
}

TEST(RenderTest, TagsOutsideTheViewAreCulledAndNotDrawn) {
  REQUIRE_OFFSCREEN();
  SceneDesc scene = PlainScene();
  Renderer renderer(scene);
  SceneState state;
  state.tags.push_back({FloorPose(0.0, 0.0, 0.0025, 0), 1});
  state.tags.push_back({FloorPose(1.5, 1.5, 0.0025, 0), 2});
  CameraView cam;
  cam.X_WC = LookAt({0, 0, 0.2}, {0, 0, 0});
  const Image with_far = renderer.Render(state, cam, 1);
  EXPECT_EQ(renderer.last_frame().tags_drawn, 1);
  state.tags.pop_back();
  const Image without_far = renderer.Render(state, cam, 1);
  EXPECT_EQ(with_far.pixels, without_far.pixels);
}

// Tests that a part naming a mesh or texture the scene lacks, or a robot with fewer
// poses than the scene has bodies, is a loud precondition failure with the values
// (it was skipped silently).
TEST(RenderTest, OutOfRangeIndicesAreRefused) {
  REQUIRE_OFFSCREEN();
  CameraView cam;
  cam.K = Intrinsics{64, 48, 60.0 * M_PI / 180.0, 0.5, 50};
  cam.X_WC = LookAt({0, 0, 5}, {0, 0, 0});
  SceneState state;
  state.robots.push_back({FloorPose(0, 0, 0.07, 0)});
  auto render = [&](int mesh, int texture, int bodies) {
    SceneDesc scene = PlainScene();
    scene.meshes.push_back(LoadMesh(std::string(FORMICA_SOURCE_DIR) + "/models/iant/meshes/chassis.obj"));
    BodyVisual body;
    body.parts.push_back({mesh, Eigen::Isometry3d::Identity(), Eigen::Vector4f(0.1f, 0.2f, 0.9f, 1), texture});
    for (int b = 0; b < bodies; ++b) scene.robot.push_back(body);
    Renderer renderer(scene);
    return renderer.Render(state, cam, 3);
  };
  EXPECT_NO_THROW(render(0, -1, 1));
  for (const auto& [mesh, texture, bodies] : {std::tuple{1, -1, 1}, std::tuple{-1, -1, 1}, std::tuple{0, 3, 1}, std::tuple{0, -1, 2}}) {
    try {
      render(mesh, texture, bodies);
      ADD_FAILURE() << mesh << " " << texture << " " << bodies << ": accepted";
    } catch (const std::logic_error& e) {
      EXPECT_NE(std::string(e.what()).find("renderer.cc"), std::string::npos) << e.what();
    }
  }
}

TEST(RenderTest, RobotMeshAppearsInTheOverviewWhereTheRobotIs) {
  REQUIRE_OFFSCREEN();
  SceneDesc scene = PlainScene();
  scene.meshes.push_back(LoadMesh(std::string(FORMICA_SOURCE_DIR) + "/models/iant/meshes/chassis.obj"));
  BodyVisual body;
  body.parts.push_back({0, Eigen::Isometry3d::Identity(), Eigen::Vector4f(0.1f, 0.2f, 0.9f, 1), -1});
  scene.robot.push_back(body);
  Renderer renderer(scene);
  SceneState state;
  const Eigen::Isometry3d X_WB = FloorPose(1.0, 0.5, 0.07, 0.5);
  state.robots.push_back({X_WB});
  CameraView cam;
  cam.K = Intrinsics{640, 480, 60.0 * M_PI / 180.0, 0.5, 50};
  cam.X_WC = LookAt({0, 0, 5}, {0, 0, 0});  // top-down, image up = world +y
  const Image image = renderer.Render(state, cam, 3);
  WritePng(OutPath("overview_robot.png"), image);
  EXPECT_EQ(renderer.last_frame().robots_drawn, 1);

  auto blue = [&](int u, int v) {
    return image.at(u, v, 2) > image.at(u, v, 0) + 60 && image.at(u, v, 2) > image.at(u, v, 1) + 40;
  };
  const auto centre = ProjectToPixel(cam, X_WB.translation());
  ASSERT_TRUE(centre.has_value());
  EXPECT_TRUE(blue(static_cast<int>(centre->x()), static_cast<int>(centre->y())));
  // Every blue pixel lies within the chassis' footprint (0.24 x 0.18 m, turned by 0.5 rad),
  // and the blue area is about that footprint's.
  const Eigen::Isometry3d X_BW = X_WB.inverse();
  int count = 0, outside = 0;
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      if (!blue(u, v)) continue;
      ++count;
      // Back-project onto the chassis' top plane (z = 0.07 + 0.03).
      const auto p = PixelToFloor(cam, {u + 0.5, v + 0.5});
      ASSERT_TRUE(p.has_value());
      const Eigen::Vector3d eye = cam.X_WC.translation();
      const double top = 0.10;
      const Eigen::Vector3d q = eye + (*p - eye) * ((eye.z() - top) / eye.z());
      const Eigen::Vector3d q_B = X_BW * q;
      // 2 cm of slack: seen 1.1 m off the camera axis from 5 m up, the 6 cm side walls
      // show up to 1.4 cm outside the top face.
      if (std::abs(q_B.x()) > 0.12 + 0.02 || std::abs(q_B.y()) > 0.09 + 0.02) ++outside;
    }
  }
  const double m_per_px = 2 * 5 * std::tan(0.5 * cam.K.hfov_rad) / cam.K.width * (5 - 0.1) / 5;
  const double expected = 0.24 * 0.18 / (m_per_px * m_per_px);
  EXPECT_EQ(outside, 0);
  EXPECT_GT(count, 0.8 * expected);
  EXPECT_LT(count, 1.2 * expected);
  // Where no robot is, the overview shows the floor.
  const auto empty = ProjectToPixel(cam, {-1.0, -0.5, 0});
  EXPECT_FALSE(blue(static_cast<int>(empty->x()), static_cast<int>(empty->y())));
}

TEST(RenderTest, ATexturedFloorTilesItsTextureOverTheWorld) {
  REQUIRE_OFFSCREEN();
  SceneDesc scene = PlainScene();
  // A 2 x 2 checker over a 1 m tile: dark where x and y fall in the same half of a metre.
  Image checker(2, 2, 3);
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 2; ++x) {
      for (int c = 0; c < 3; ++c) checker.row(y)[3 * x + c] = (x == y) ? 40 : 255;
    }
  }
  scene.floor.texture = checker;
  scene.floor.texture_tile_m = 1.0;
  scene.floor.rgb = {1, 1, 1};
  scene.nest = {-1.5, -1.5};
  Renderer renderer(scene);
  CameraView cam;
  cam.K = Intrinsics{200, 200, 1.2, 0.1, 20};
  cam.X_WC = LookAt({0.5, 0.5, 1.5}, {0.5, 0.5, 0});
  const Image image = renderer.Render(SceneState{}, cam, 1);
  WritePng(OutPath("textured_floor.png"), image);
  // Texture row 0 is the image's top, which lies toward +y: (x < 0.5, y > 0.5) and
  // (x > 0.5, y < 0.5) are dark, the others light; the pattern repeats each metre.
  auto grey = [&](double x, double y) {
    const auto uv = ProjectToPixel(cam, {x, y, 0});
    return image.at(static_cast<int>(uv->x()), static_cast<int>(uv->y()));
  };
  EXPECT_LT(grey(0.25, 0.75), 90);
  EXPECT_GT(grey(0.25, 0.25), 180);
  EXPECT_LT(grey(0.75, 0.25), 90);
  EXPECT_GT(grey(0.75, 0.75), 180);
  // One tile over, the same (within filtering: linear and mipmapped sampling at another
  // distance from the camera's axis).
  EXPECT_LT(grey(1.25, 0.75), 90);
  EXPECT_LT(grey(-0.75, 0.75), 90);
  EXPECT_GT(grey(-0.75, 0.25), 180);
}

TEST(RenderTest, TheSameSceneRendersToTheSamePixels) {
  REQUIRE_OFFSCREEN();
  SceneDesc scene = PlainScene();
  scene.meshes.push_back(MakeBox({0.24, 0.18, 0.06}));
  scene.meshes.push_back(MakeCylinder(0.04, 0.025));
  BodyVisual body;
  body.parts.push_back({0, Eigen::Isometry3d::Identity(), Eigen::Vector4f(0.1f, 0.3f, 0.8f, 1), -1});
  body.parts.push_back({1, FloorPose(0, 0.1, 0, 0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()),
                        Eigen::Vector4f(0.1f, 0.1f, 0.1f, 1), -1});
  scene.robot.push_back(body);
  SceneState state;
  for (int i = 0; i < 6; ++i) state.robots.push_back({FloorPose(0.4 * i - 1, 0.3, 0.07, 0.7 * i)});
  for (int k = 0; k < 50; ++k) state.tags.push_back({FloorPose(0.07 * k - 1.7, -0.4, 0.0025, 0.1 * k), k});
  CameraView cam;
  cam.K = Intrinsics{320, 240, 1.2, 0.05, 50};
  cam.X_WC = LookAt({-2.5, -2.5, 2.0}, {0, 0, 0});
  Renderer a(scene);
  const Image first = a.Render(state, cam);
  const Image second = a.Render(state, cam);
  EXPECT_EQ(first.pixels, second.pixels);
  Renderer b(scene);
  EXPECT_EQ(first.pixels, b.Render(state, cam).pixels);
  RenderOptions msaa;
  msaa.samples = 4;
  Renderer c(scene, msaa);
  const Image smooth1 = c.Render(state, cam);
  EXPECT_EQ(smooth1.pixels, c.Render(state, cam).pixels);
  WritePng(OutPath("oblique.png"), smooth1);
  EXPECT_EQ(a.last_frame().robots_drawn, 6);
}

}  // namespace
}  // namespace formica::render
