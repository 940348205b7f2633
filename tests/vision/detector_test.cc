// The tag detector on rendered images: a tag under the camera is decoded with its
// id and its floor position; one half out of view, or too small, is not; tag-free
// views give no detections at all.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/random.h"
#include "render/camera.h"
#include "render/exposure.h"
#include "render/gl.h"
#include "tests/render/offscreen.h"
#include "render/mesh.h"
#include "render/renderer.h"
#include "vision/tag_detector.h"
#include "vision/tag_family.h"

namespace formica::vision {
namespace {


constexpr double kTag = 0.05, kThick = 0.005;
constexpr double kBlack = kTag * 8 / 10;  // the black square of a tag36h11 image

Eigen::Isometry3d FloorPose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

render::SceneDesc Scene() {
  render::SceneDesc s;
  s.arena_size_m = 6;
  s.nest = {1.0, 1.0};
  s.tag_size_m = kTag;
  s.tag_thickness_m = kThick;
  s.meshes.push_back(render::MakeBox({0.24, 0.18, 0.06}));
  s.meshes.push_back(render::MakeCylinder(0.04, 0.025));
  render::BodyVisual body;
  body.parts.push_back({0, Eigen::Isometry3d::Identity(), Eigen::Vector4f(0.15f, 0.35f, 0.75f, 1), -1});
  body.parts.push_back({1, FloorPose(0, 0.105, -0.03, 0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()),
                        Eigen::Vector4f(0.08f, 0.08f, 0.08f, 1), -1});
  s.robot.push_back(body);
  return s;
}

// The robot's down camera: 0.20 m above the floor, looking straight down, image up
// along `heading`.
render::CameraView DownCamera(double x, double y, double heading, double height = 0.20) {
  render::CameraView cam;
  cam.K = render::Intrinsics{160, 120, 62.0 * M_PI / 180.0, 0.01, 50};
  cam.X_WC = render::LookAt({x, y, height}, {x, y, 0}, {std::cos(heading), std::sin(heading), 0});
  return cam;
}

PinholeIntrinsics Pinhole(const render::Intrinsics& K) { return {K.fx(), K.fx(), K.cx(), K.cy()}; }

// Where a detection says its tag lies, in W.
Eigen::Vector3d FloorPosition(const render::CameraView& cam, const Detection& d) {
  return cam.X_WC * (render::R_CO() * d.p_OT);
}

TEST(TagDetector, ATagUnderTheCameraIsDecodedWithItsIdAndFloorPosition) {
  REQUIRE_OFFSCREEN();
  const render::SceneDesc scene = Scene();
  render::Renderer renderer(scene);
  TagDetector detector;
  Rng rng(11);
  int cases = 0;
  double worst = 0;
  for (int n = 0; n < 40; ++n) {
    const int id = static_cast<int>(rng.Uniform() * 587);
    const double yaw = rng.Uniform(-M_PI, M_PI), heading = rng.Uniform(-M_PI, M_PI);
    // Anywhere in the middle of the view (the view is 0.24 x 0.18 m; keep the tag whole).
    const double dx = rng.Uniform(-0.06, 0.06), dy = rng.Uniform(-0.035, 0.035);
    render::SceneState state;
    state.tags.push_back({FloorPose(dx, dy, 0.5 * kThick, yaw), id});
    const render::CameraView cam = DownCamera(0, 0, heading);
    const render::Image image = renderer.Render(state, cam, 1);
    const std::vector<Detection> found = detector.Detect(image.pixels.data(), image.width, image.height, image.width,
                                                         Pinhole(cam.K), kBlack);
    ASSERT_EQ(found.size(), 1u) << "case " << n << ": tag " << id << " at (" << dx << ", " << dy << ") yaw " << yaw;
    EXPECT_EQ(found[0].id, id);
    const Eigen::Vector3d p = FloorPosition(cam, found[0]);
    const double err = std::hypot(p.x() - dx, p.y() - dy);
    worst = std::max(worst, err);
    // Tolerance 5 mm (a pixel is 1.5 mm on the floor here; corner fits are subpixel).
    EXPECT_LT(err, 0.005) << "case " << n;
    EXPECT_NEAR(p.z(), kThick, 0.01);
    ++cases;
  }
  EXPECT_EQ(cases, 40);
  RecordProperty("worst_floor_error_mm", std::to_string(1000 * worst));
}

TEST(TagDetector, ATagHalfOutOfViewOrTooSmallIsNotDecoded) {
  REQUIRE_OFFSCREEN();
  const render::SceneDesc scene = Scene();
  render::Renderer renderer(scene);
  TagDetector detector;
  render::SceneState state;
  // The view reaches 0.12 m to each side at the floor: a tag centred on that edge is half out.
  state.tags.push_back({FloorPose(0.0, 0.12, 0.5 * kThick, 0.3), 42});
  const render::CameraView cam = DownCamera(0, 0, 0);
  const render::Image half = renderer.Render(state, cam, 1);
  EXPECT_TRUE(detector.Detect(half.pixels.data(), 160, 120, 160, Pinhole(cam.K), kBlack).empty());
  // Whole and centred it is found; from 1.2 m up (its black square about 4.5 px) it is not.
  state.tags[0].X_WT = FloorPose(0.0, 0.0, 0.5 * kThick, 0.3);
  const render::Image whole = renderer.Render(state, cam, 1);
  EXPECT_EQ(detector.Detect(whole.pixels.data(), 160, 120, 160, Pinhole(cam.K), kBlack).size(), 1u);
  const render::CameraView high = DownCamera(0, 0, 0, 1.2);
  const render::Image small = renderer.Render(state, high, 1);
  EXPECT_TRUE(detector.Detect(small.pixels.data(), 160, 120, 160, Pinhole(high.K), kBlack).empty());
}

TEST(TagDetector, TagFreeViewsOfFloorNestAndRobotsGiveNoDetections) {
  REQUIRE_OFFSCREEN();
  render::SceneDesc scene = Scene();
  render::Renderer renderer(scene);
  TagDetector detector;
  Rng rng(5);
  render::SceneState state;
  // Robots around the nest and elsewhere.
  for (int i = 0; i < 12; ++i) {
    const double a = 2 * M_PI * i / 12;
    const double r = i % 2 ? 0.45 : 1.2;
    state.robots.push_back({FloorPose(1.0 + r * std::cos(a), 1.0 + r * std::sin(a), 0.07, a + 0.5 * i)});
  }
  int frames = 0, detections = 0, with_robot = 0;
  for (int n = 0; n < 1200; ++n) {
    // Cameras over the nest, over robots and over bare floor, some tilted.
    const double cx = 1.0 + rng.Uniform(-1.5, 1.5), cy = 1.0 + rng.Uniform(-1.5, 1.5);
    render::CameraView cam = DownCamera(cx, cy, rng.Uniform(-M_PI, M_PI), rng.Uniform(0.15, 0.6));
    if (n % 3 == 0) cam.X_WC = render::LookAt(cam.X_WC.translation(), {cx + rng.Uniform(-0.3, 0.3), cy + rng.Uniform(-0.3, 0.3), 0});
    const render::Image image = renderer.Render(state, cam, 1);
    with_robot += renderer.last_frame().robots_drawn > 0;
    detections += static_cast<int>(detector.Detect(image.pixels.data(), 160, 120, 160, Pinhole(cam.K), kBlack).size());
    ++frames;
  }
  EXPECT_EQ(frames, 1200);
  EXPECT_GT(with_robot, 100);  // the frames really show robots
  EXPECT_EQ(detections, 0);
}

// Detect(..., keep) is the whole image's answer for the tags inside `keep`: the same
// ids, corners and poses bit for bit, on noisy frames (the noise is what it saves the
// work of segmenting) with tags and robots about; a tag outside `keep` is not looked for.
TEST(TagDetector, DecodingTheTagsRegionOnlyGivesTheWholeImagesAnswer) {
  REQUIRE_OFFSCREEN();
  const render::SceneDesc scene = Scene();
  render::Renderer renderer(scene);
  TagDetector detector;
  Rng rng(23);
  int found_tags = 0, cropped = 0;
  for (int n = 0; n < 60; ++n) {
    render::SceneState state;
    const int tags = 1 + n % 3;
    for (int t = 0; t < tags; ++t) {
      state.tags.push_back({FloorPose(rng.Uniform(-0.09, 0.09), rng.Uniform(-0.06, 0.06), 0.5 * kThick, rng.Uniform(-M_PI, M_PI)),
                            static_cast<int>(rng.Uniform() * 587)});
    }
    state.robots.push_back({FloorPose(rng.Uniform(-0.3, 0.3), rng.Uniform(-0.3, 0.3), 0.07, rng.Uniform(-M_PI, M_PI))});
    const render::CameraView cam = DownCamera(0, 0, rng.Uniform(-M_PI, M_PI), rng.Uniform(0.15, 0.3));
    render::Image image = renderer.Render(state, cam, 1);
    for (std::uint8_t& px : image.pixels) px = render::RoundToGrey(px + rng.Normal(0.0, 4.0));
    const render::PixelBox box = render::TagPixels(state, cam, render::Twist{}, 0.0, kTag, kThick);
    ASSERT_FALSE(box.empty());
    cropped += box.x1 - box.x0 + 2 * detector.ContextPx() < 160 || box.y1 - box.y0 + 2 * detector.ContextPx() < 120;
    const std::vector<Detection> all = detector.Detect(image.pixels.data(), 160, 120, 160, Pinhole(cam.K), kBlack);
    const std::vector<Detection> kept =
        detector.Detect(image.pixels.data(), 160, 120, 160, Pinhole(cam.K), kBlack, {box.x0, box.y0, box.x1, box.y1});
    ASSERT_EQ(kept.size(), all.size()) << "case " << n;
    for (std::size_t k = 0; k < all.size(); ++k) {
      EXPECT_EQ(kept[k].id, all[k].id);
      for (int c = 0; c < 4; ++c) EXPECT_EQ(kept[k].corners[static_cast<std::size_t>(c)], all[k].corners[static_cast<std::size_t>(c)]);
      EXPECT_EQ(kept[k].p_OT, all[k].p_OT);
      EXPECT_EQ(kept[k].R_OT, all[k].R_OT);
    }
    found_tags += static_cast<int>(all.size());
  }
  EXPECT_GT(found_tags, 40);  // the frames really hold decodable tags
  EXPECT_GT(cropped, 20);     // and the region really left part of the image out
  // Two tags far apart, the region round one of them: only that one is found.
  render::SceneState two;
  two.tags.push_back({FloorPose(-0.07, 0.0, 0.5 * kThick, 0.2), 7});
  two.tags.push_back({FloorPose(0.07, 0.0, 0.5 * kThick, -0.4), 9});
  const render::CameraView cam = DownCamera(0, 0, M_PI / 2, 0.25);
  const render::Image image = renderer.Render(two, cam, 1);
  ASSERT_EQ(detector.Detect(image.pixels.data(), 160, 120, 160, Pinhole(cam.K), kBlack).size(), 2u);
  render::SceneState one = two;
  one.tags.pop_back();
  const render::PixelBox box = render::TagPixels(one, cam, render::Twist{}, 0.0, kTag, kThick);
  const std::vector<Detection> kept =
      detector.Detect(image.pixels.data(), 160, 120, 160, Pinhole(cam.K), kBlack, {box.x0, box.y0, box.x1, box.y1});
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].id, 7);
  EXPECT_TRUE(detector.Detect(image.pixels.data(), 160, 120, 160, Pinhole(cam.K), kBlack, {}).empty());
}

}  // namespace
}  // namespace formica::vision
