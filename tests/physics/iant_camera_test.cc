// The iAnt's camera (issue 15, "Tags as the robot saw them"): motion blur made by
// filtering the rendered frame matches blur made by averaging rendered sub-frames; a
// moving robot decodes a tag less often as its blur grows and never one it cannot
// resolve (too small in pixels, or smeared over more than its own width); defocus
// spreads a point as its Gaussian and lowers decoding as it grows; the brightness
// field follows its seed. Renders at the iAnt's 352 x 288.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iomanip>
#include <limits>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/builtins.h"
#include "core/params.h"
#include "core/random.h"
#include "core/world_spec.h"
#include "physics/physics_sim.h"
#include "render/camera.h"
#include "render/exposure.h"
#include "render/mesh.h"
#include "render/renderer.h"
#include "tests/render/offscreen.h"
#include "vision/tag_detector.h"

namespace formica::render {
namespace {

constexpr double kTag = 0.05, kThick = 0.005;
constexpr double kBlack = kTag * 8 / 10;  // the black square of a tag36h11 image
constexpr int kW = 352, kH = 288;

Eigen::Isometry3d FloorPose(double x, double y, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, 0.5 * kThick);
  return X;
}

SceneDesc Scene() {
  SceneDesc s;
  s.arena_size_m = 6;
  s.nest = {2.0, 2.0};
  s.tag_size_m = kTag;
  s.tag_thickness_m = kThick;
  // A robot's visual (no robot is placed in these tests' states).
  s.meshes.push_back(MakeBox({0.24, 0.18, 0.06}));
  BodyVisual body;
  body.parts.push_back({0, Eigen::Isometry3d::Identity(), Eigen::Vector4f(0.15f, 0.35f, 0.75f, 1), -1});
  s.robot.push_back(body);
  return s;
}

// A down camera `height` above (x, y), image up along `heading`.
CameraView Down(double x, double y, double heading, double height = 0.20) {
  CameraView cam;
  cam.K = Intrinsics{kW, kH, 62.0 * M_PI / 180.0, 0.01, 50};
  cam.X_WC = LookAt({x, y, height}, {x, y, 0}, {std::cos(heading), std::sin(heading), 0});
  return cam;
}

// A robot heading +x whose camera is `ahead` m in front of its axle: driving at v m/s
// and turning at w rad/s about the axle, which is at (x - ahead, y).
Twist Drive(double x, double y, double ahead, double v, double w) {
  Twist t;
  t.w = Eigen::Vector3d(0, 0, w);
  const Eigen::Vector3d axle(x - ahead, y, 0);
  t.v = Eigen::Vector3d(v, 0, 0) - t.w.cross(axle);
  return t;
}

// The mean absolute difference over the pixels where either image differs from the
// bare floor by more than 2 grey levels (the tag and its smear; the floor elsewhere is
// uniform and would only dilute the mean).
double MeanAbs(const std::vector<float>& a, const std::vector<float>& b, float floor) {
  double s = 0;
  long n = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (std::fabs(a[k] - floor) <= 2 && std::fabs(b[k] - floor) <= 2) continue;
    s += std::fabs(a[k] - b[k]);
    ++n;
  }
  return n == 0 ? 0 : s / static_cast<double>(n);
}

std::vector<float> Floats(const Image& im) { return std::vector<float>(im.pixels.begin(), im.pixels.end()); }

// Whether the tag's black square lies wholly in the camera's image.
bool WholeInView(const CameraView& cam, const Eigen::Isometry3d& X_WT) {
  const double h = 0.5 * kBlack;
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(h, h, 0.5 * kThick), Eigen::Vector3d(-h, h, 0.5 * kThick),
                                   Eigen::Vector3d(-h, -h, 0.5 * kThick), Eigen::Vector3d(h, -h, 0.5 * kThick)}) {
    const auto uv = ProjectToPixel(cam, X_WT * c);
    if (!uv || uv->x() < 0 || uv->y() < 0 || uv->x() >= cam.K.width || uv->y() >= cam.K.height) return false;
  }
  return true;
}

// Tests that the filtered blur (one frame rendered with a margin, each pixel averaged
// along its floor point's path) matches the mean of 64 frames rendered at the
// exposure's sub-instants, for a straight drive, a turn in place and both: the mean
// absolute grey difference over the tag and its smear is under 4 grey levels, and at
// most a fifteenth of the sharp frame's (about 80: the blur is there and is large).
// Why 4: the filter resamples one point-sampled frame bilinearly, which softens each
// tag edge across the motion by up to a pixel where every sub-frame keeps it sharp (up
// to half the edge's contrast in those edge pixels, about 2.5-3 on the region's
// mean as measured; twice the samples change it by < 0.05), and it rounds to whole
// grey levels; a blur of the wrong direction, length or centre differs by tens.
TEST(CameraBlur, FilteringMatchesAveragedSubFrames) {
  REQUIRE_OFFSCREEN();
  const SceneDesc scene = Scene();
  Renderer renderer(scene);
  SceneState state;
  state.tags.push_back({FloorPose(0, 0, 0.3), 42});
  struct Case {
    const char* what;
    Twist t;
    double exposure_s;
  };
  const std::vector<Case> cases = {
      {"straight drive 0.163 m/s, 1/15 s", Drive(0, 0, 0.24, 0.163, 0), 1.0 / 15},
      {"turn in place 2 rad/s, 1/30 s", Drive(0, 0, 0.24, 0, 2.0), 1.0 / 30},
      {"drive and turn, 1/20 s", Drive(0, 0, 0.24, 0.163, -0.8), 1.0 / 20},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const CameraView cam = Down(0, 0, 0);
    std::vector<float> reference(static_cast<std::size_t>(kW) * kH, 0.0f);
    const int n = 64;
    for (double tau : ExposureTimes(c.exposure_s, n)) {
      CameraView sub = cam;
      sub.X_WC = Advance(cam.X_WC, c.t, tau);
      const Image im = renderer.Render(state, sub, 1);
      for (std::size_t k = 0; k < reference.size(); ++k) reference[k] += static_cast<float>(im.pixels[k]) / n;
    }
    ExposureOptions o;
    o.exposure_s = c.exposure_s;
    o.plane_z = kThick;
    Image filtered;
    ExposureScratch work;
    ExposeFrame(renderer, state, cam, c.t, o, filtered, work);
    ASSERT_EQ(filtered.width, kW);
    ASSERT_EQ(filtered.height, kH);
    const Image sharp = renderer.Render(state, cam, 1);
    const float floor = sharp.pixels[0];  // a corner of the image sees bare floor
    const double d_filter = MeanAbs(Floats(filtered), reference, floor);
    const double d_sharp = MeanAbs(Floats(sharp), reference, floor);
    std::printf("%s: filter %.3f, sharp %.3f grey levels\n", c.what, d_filter, d_sharp);
    EXPECT_LT(d_filter, 4.0);
    EXPECT_GT(d_sharp, 15 * d_filter);
  }
}

// Decodes the tag in each frame of a straight drive across it (the camera's path 0.16
// m long, 21 frames, two lateral offsets) at `v` m/s and `w` rad/s with this exposure:
// the share of frames with the black square wholly in view in which it was decoded.
double DecodeFraction(Renderer& renderer, vision::TagDetector& detector, double exposure_s, double v, double w,
                      double height = 0.20, double defocus_px = 0) {
  const Eigen::Isometry3d X_WT = FloorPose(0, 0, 0.3);
  SceneState state;
  state.tags.push_back({X_WT, 42});
  int whole = 0, decoded = 0;
  Image frame;
  ExposureScratch work;
  for (double y : {0.0, 0.03}) {
    for (int k = 0; k <= 20; ++k) {
      const double x = -0.08 + 0.008 * k;
      const CameraView cam = Down(x, y, 0, height);
      if (!WholeInView(cam, X_WT)) continue;
      ++whole;
      ExposureOptions o;
      o.exposure_s = exposure_s;
      o.plane_z = kThick;
      o.defocus_px = defocus_px;
        ExposeFrame(renderer, state, cam, Drive(x, y, 0.24, v, w), o, frame, work);
      const vision::PinholeIntrinsics K{cam.K.fx(), cam.K.fx(), cam.K.cx(), cam.K.cy()};
      for (const vision::Detection& d : detector.Detect(frame.pixels.data(), kW, kH, kW, K, kBlack)) {
        if (d.id == 42) ++decoded;
      }
    }
  }
  return whole == 0 ? -1 : static_cast<double>(decoded) / whole;
}

// The scene, its renderer and the tag detector as the worlds detect (decimation 2).
vision::DetectorOptions WorldDetection() {
  vision::DetectorOptions options;
  options.decimate = 2;  // sensing.camera.decimate
  return options;
}
struct Rig {
  SceneDesc scene = Scene();
  Renderer renderer{scene};
  vision::TagDetector detector{WorldDetection()};
};

// Expects the decoded share `fraction(x)` over the increasing `xs` (the first 0: a sharp
// image) to start above 0.9, never grow and end at 0; returns and prints what it saw,
// each x and share through `format`.
std::string ExpectDecodingFallsToZero(const std::vector<double>& xs, const char* format,
                                      const std::function<double(double)>& fraction) {
  double last = 1.0;
  std::string seen;
  for (double x : xs) {
    const double f = fraction(x);
    char buf[64];
    std::snprintf(buf, sizeof buf, format, x, f);
    seen += buf;
    EXPECT_GE(f, 0) << "the tag was never whole in view";
    EXPECT_LE(f, last) << seen;
    last = f;
    if (x == xs.front()) {
      EXPECT_GT(f, 0.9) << seen;
    }
  }
  EXPECT_EQ(last, 0.0) << seen;
  std::printf("decode fractions:%s\n", seen.c_str());
  return seen;
}

// Tests that a robot driving across a fixed tag at the iAnt's 16.3 cm/s decodes it in a
// share of frames that does not grow as the exposure grows (0 to 0.3 s: blur 0 to
// about 71 px against the black square's 59 px) and is zero at the longest exposures.
TEST(CameraBlur, AMovingRobotDecodesLessAsBlurGrows) {
  REQUIRE_OFFSCREEN();
  Rig rig;
  Renderer& renderer = rig.renderer;
  vision::TagDetector& detector = rig.detector;
  const std::string seen = ExpectDecodingFallsToZero({0.0, 1.0 / 60, 1.0 / 30, 0.05, 1.0 / 15, 0.1, 0.3}, " %.4f s: %.3f",
                                                     [&](double e) { return DecodeFraction(renderer, detector, e, 0.163, 0); });
  RecordProperty("decode_fractions", seen);
}

// Tests that a tag the camera cannot resolve is never decoded: its black square under
// 8 px (one pixel per cell of its 8 cells) from 1.6 to 3 m up, or smeared over more
// than its own width by a drive or a turn during the exposure.
TEST(CameraBlur, NeverDecodesATagItCannotResolve) {
  REQUIRE_OFFSCREEN();
  Rig rig;
  Renderer& renderer = rig.renderer;
  vision::TagDetector& detector = rig.detector;
  // The same drive decodes it when sharp and near.
  EXPECT_GT(DecodeFraction(renderer, detector, 0.0, 0.163, 0), 0.9);
  const double fx = Down(0, 0, 0).K.fx();
  for (double height : {1.6, 3.0}) {
    SCOPED_TRACE(height);
    ASSERT_LT(fx * kBlack / height, 8.0);
    EXPECT_EQ(DecodeFraction(renderer, detector, 0.0, 0.163, 0, height), 0.0);
  }
  // Smeared over 1 to 2 black squares' widths (59 px at 0.20 m) in the exposure.
  for (double widths : {1.0, 2.0}) {
    const double e_drive = widths * kBlack / 0.163;           // the floor moves this far in the exposure
    const double e_turn = widths * kBlack / (2.0 * 0.24);     // the camera's speed turning at 2 rad/s
    SCOPED_TRACE(widths);
    EXPECT_EQ(DecodeFraction(renderer, detector, e_drive, 0.163, 0), 0.0);
    EXPECT_EQ(DecodeFraction(renderer, detector, e_turn, 0, 2.0), 0.0);
  }
}

// Tests Defocus against its model: one bright pixel spreads into a Gaussian whose sd
// per axis is the point spread's (within 2%: the kernel is cut at 3 sd and sampled at
// whole pixels), its sum is kept (within 0.3%, the cut tails), and pixels outside the
// box are left as they were.
TEST(CameraDefocus, APointSpreadsIntoAGaussianOfItsSd) {
  const int w = 64, h = 48;
  for (double sigma : {1.0, 2.5, 4.0}) {
    SCOPED_TRACE(sigma);
    std::vector<float> grey(static_cast<std::size_t>(w) * h, 0.0f), scratch;
    grey[static_cast<std::size_t>(24) * w + 30] = 1000.0f;
    grey[static_cast<std::size_t>(2) * w + 2] = 7.0f;  // outside the box
    Defocus(grey, w, h, sigma, PixelBox{10, 6, 50, 42}, scratch);
    EXPECT_EQ(grey[static_cast<std::size_t>(2) * w + 2], 7.0f);
    double sum = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
    for (int j = 6; j < 42; ++j) {
      for (int i = 10; i < 50; ++i) {
        const double v = grey[static_cast<std::size_t>(j) * w + i];
        sum += v, sx += v * i, sy += v * j, sxx += v * i * i, syy += v * j * j;
      }
    }
    EXPECT_NEAR(sum, 1000.0, 3.0);
    EXPECT_NEAR(sx / sum, 30.0, 1e-3);
    EXPECT_NEAR(sy / sum, 24.0, 1e-3);
    EXPECT_NEAR(std::sqrt(sxx / sum - (sx / sum) * (sx / sum)), sigma, 0.02 * sigma);
    EXPECT_NEAR(std::sqrt(syy / sum - (sy / sum) * (sy / sum)), sigma, 0.02 * sigma);
  }
}

// The defocus rule as written, one output pixel at a time: the reference the filter is
// held to bit for bit.
void DefocusPerPixel(std::vector<float>& grey, int width, int height, double sigma_px, const PixelBox& box) {
  const std::vector<float> k = DefocusKernel(sigma_px);
  const int r = static_cast<int>(k.size() / 2);
  const int y0 = std::max(0, box.y0 - r), y1 = std::min(height, box.y1 + r);
  std::vector<float> rows(grey.size(), 0.0f);
  for (int j = y0; j < y1; ++j) {
    for (int i = box.x0; i < box.x1; ++i) {
      float v = 0;
      for (int d = -r; d <= r; ++d) v += k[static_cast<std::size_t>(d + r)] * grey[static_cast<std::size_t>(j) * width + std::clamp(i + d, 0, width - 1)];
      rows[static_cast<std::size_t>(j) * width + i] = v;
    }
  }
  for (int j = box.y0; j < box.y1; ++j) {
    for (int i = box.x0; i < box.x1; ++i) {
      float v = 0;
      for (int d = -r; d <= r; ++d) v += k[static_cast<std::size_t>(d + r)] * rows[static_cast<std::size_t>(std::clamp(j + d, y0, y1 - 1)) * width + i];
      grey[static_cast<std::size_t>(j) * width + i] = v;
    }
  }
}

// Tests that the filter (its loops turned round so that neighbouring pixels are summed
// side by side) gives the per-pixel rule's every bit, for boxes inside the image, on
// each edge and over all of it, and spreads narrower and wider than the box.
TEST(CameraDefocus, TheFilterIsThePerPixelRuleBitForBit) {
  const int w = 61, h = 47;
  Rng rng(11);
  std::vector<float> image(static_cast<std::size_t>(w) * h);
  for (float& v : image) v = static_cast<float>(rng.Uniform(0, 255));
  for (const PixelBox& box : {PixelBox{10, 6, 50, 42}, PixelBox{0, 0, w, h}, PixelBox{0, 3, 9, 20},
                              PixelBox{52, 40, w, h}, PixelBox{30, 0, 31, 1}}) {
    for (double sigma : {0.7, 2.5, 4.53, 9.0}) {
      SCOPED_TRACE(testing::Message() << box.x0 << "," << box.y0 << "," << box.x1 << "," << box.y1 << " sd " << sigma);
      std::vector<float> a = image, b = image, scratch;
      Defocus(a, w, h, sigma, box, scratch);
      DefocusPerPixel(b, w, h, sigma, box);
      ASSERT_EQ(a.size(), b.size());
      int differ = 0;
      for (std::size_t p = 0; p < a.size(); ++p) differ += std::memcmp(&a[p], &b[p], sizeof(float)) != 0;
      EXPECT_EQ(differ, 0);
    }
  }
}

// Tests the rounding to grey levels against std::clamp(std::lround(v), 0, 255): halves,
// the values either side of them and of the ends, NaN, and random values.
TEST(CameraNoise, RoundToGreyIsClampedLround) {
  const auto ref = [](double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L)); };
  std::vector<double> values = {-1e300, -300, -0.5, -0.49999999999999994, -0.0, 0.0, 0.49999999999999994, 0.5,
                                1.5, 2.5, 254.49999999999997, 254.5, 254.50000000000003, 255, 255.5, 1e18,
                                std::numeric_limits<double>::denorm_min()};
  for (int g = 0; g < 256; ++g) {
    for (double off : {-0.5, 0.5}) {
      const double half = g + off;
      values.push_back(half);
      values.push_back(std::nextafter(half, -1e9));
      values.push_back(std::nextafter(half, 1e9));
    }
  }
  Rng rng(3);
  for (int n = 0; n < 100000; ++n) values.push_back(rng.Uniform(-20, 280));
  for (double v : values) EXPECT_EQ(RoundToGrey(v), ref(v)) << std::setprecision(17) << v;
  EXPECT_EQ(RoundToGrey(std::nan("")), 0);
}

// Tests that the exposure pass over a region (what a gated camera decodes) gives each of
// its pixels the whole image's value bit for bit, with every mechanism on (blur at rest, driving, turning in place; defocus; brightness
// field; shot and read noise) and regions inside, across and along the image's edges; and
// that a region of the scissored render is the whole render's there.
TEST(CameraExposure, ARegionIsTheWholeImagesPassThere) {
  REQUIRE_OFFSCREEN();
  const SceneDesc scene = Scene();
  Renderer renderer(scene);
  SceneState state;
  // A pile: tags overlapping the image's edges and each other's margins.
  const double spots[][3] = {{0.0, 0.0, 0.3}, {0.06, 0.03, 1.1}, {-0.09, -0.05, 2.0}, {0.11, -0.08, 0.7}, {-0.12, 0.09, 2.9}};
  for (int k = 0; k < 5; ++k) state.tags.push_back({FloorPose(spots[k][0], spots[k][1], spots[k][2]), 40 + k});
  const BrightnessField light(0.2, 2.0, 1);
  const Twist motions[] = {Twist{}, Drive(0, 0, 0.24, 0.163, 0), Drive(0, 0, 0.24, 0, 2.0)};
  const PixelBox regions[] = {{100, 80, 220, 200}, {0, 0, 90, 288}, {300, 250, kW, kH}, {0, 0, kW, kH}, {170, 0, 171, 1}};
  for (const Twist& t : motions) {
    for (const double exposure_s : {0.0, 0.002, 0.03}) {
      const CameraView cam = Down(0.01, -0.02, 0.4);
      ExposureOptions o;
      o.exposure_s = exposure_s;
      o.plane_z = kThick;
      o.tag_size_m = kTag;
      o.tag_thickness_m = kThick;
      o.defocus_px = 4.53;
      o.light = &light;
      o.noise_sigma = 2;
      o.shot_sigma = 6;
      o.noise_seed = 17;
      const PixelBox tags = TagPixels(state, cam, t, exposure_s, kTag, kThick);
      ASSERT_FALSE(tags.empty());
      Image whole;
      ExposureScratch work;
      ExposeFrame(renderer, state, cam, t, o, tags, whole, work);
      for (const PixelBox& region : regions) {
        SCOPED_TRACE(testing::Message() << exposure_s << " s, region " << region.x0 << " " << region.y0 << " " << region.x1
                                        << " " << region.y1);
        Image part;
        ExposureScratch part_work;
        o.region = region;
        ExposeFrame(renderer, state, cam, t, o, tags, part, part_work);
        o.region.reset();
        ASSERT_EQ(part.width, kW);
        ASSERT_EQ(part.height, kH);
        int wrong = 0;
        for (int y = region.y0; y < region.y1; ++y) {
          for (int x = region.x0; x < region.x1; ++x) wrong += part.at(x, y) != whole.at(x, y);
        }
        EXPECT_EQ(wrong, 0);
      }
    }
  }
  const CameraView cam = Down(0.02, 0.01, 1.0);
  const Image full = renderer.Render(state, cam, 3);
  for (const PixelBox& region : regions) {
    Image part(kW, kH, 3);
    renderer.Render(state, cam, part, 3, region);
    int wrong = 0;
    for (int y = region.y0; y < region.y1; ++y) {
      for (int x = region.x0; x < region.x1; ++x) {
        for (int c = 0; c < 3; ++c) wrong += part.at(x, y, c) != full.at(x, y, c);
      }
    }
    EXPECT_EQ(wrong, 0) << region.x0 << " " << region.y0;
  }
}

// Tests that the noise pass is the per-pixel rule (RoundToGrey(v + PixelNormal(seed, p)
// sd(v))) inside its region and leaves every pixel outside it alone, that a region's
// pixels get the whole image's values, and that the draws are standard normals: mean within 4 standard
// errors of 0 and sd within 1% of 1 over 400,000 pixels (its standard error is 0.11%),
// no correlation between neighbours (|r| < 0.01, 6 standard errors), and another seed's
// draws unrelated (|r| < 0.01).
TEST(CameraNoise, EachPixelsNoiseIsItsOwnAndStandardNormal) {
  constexpr int w = 97, h = 53;  // no multiple of anything
  std::vector<float> work(static_cast<std::size_t>(w) * h);
  Rng fill(5);
  for (float& v : work) v = static_cast<float>(fill.Uniform(-10, 270));
  const PixelBox all{0, 0, w, h}, part{13, 7, 61, 40};
  for (const auto& [read, shot] : {std::pair{2.0, 6.0}, std::pair{0.0, 6.0}, std::pair{3.0, 0.0}, std::pair{0.0, 0.0}}) {
    SCOPED_TRACE(testing::Message() << read << " " << shot);
    std::vector<std::uint8_t> whole(work.size()), some(work.size(), 77), ref(work.size());
    AddNoiseAndRound(work, w, read, shot, 99, all, whole.data());
    AddNoiseAndRound(work, w, read, shot, 99, part, some.data());
    const double read2 = read * read, shot2 = shot * shot / 255.0;
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) {
        const std::size_t p = static_cast<std::size_t>(j) * w + i;
        double v = work[p];
        if (read2 > 0 || shot2 > 0) v += PixelNormal(99, p) * std::sqrt(read2 + shot2 * std::clamp(v, 0.0, 255.0));
        ref[p] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
        const bool inside = i >= part.x0 && i < part.x1 && j >= part.y0 && j < part.y1;
        EXPECT_EQ(some[p], inside ? ref[p] : 77) << i << " " << j;
      }
    }
    EXPECT_EQ(whole, ref);
  }
  constexpr std::uint64_t n = 400000;
  double sum = 0, sum2 = 0, lag = 0, cross = 0;
  double prev = PixelNormal(7, 0);
  for (std::uint64_t p = 1; p <= n; ++p) {
    const double z = PixelNormal(7, p);
    sum += z, sum2 += z * z, lag += z * prev, cross += z * PixelNormal(8, p);
    prev = z;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4.0 / std::sqrt(static_cast<double>(n)));
  EXPECT_NEAR(sd, 1.0, 0.01);
  EXPECT_LT(std::abs(lag / n), 0.01);
  EXPECT_LT(std::abs(cross / n), 0.01);
}

// Tests that a camera at rest decodes a tag in a share of frames that does not grow as
// its defocus grows (0 to 8 px against the black square's 7.4 px cells) and is zero at
// the largest.
TEST(CameraDefocus, ACameraAtRestDecodesLessAsItsDefocusGrows) {
  REQUIRE_OFFSCREEN();
  Rig rig;
  Renderer& renderer = rig.renderer;
  vision::TagDetector& detector = rig.detector;
  ExpectDecodingFallsToZero({0.0, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0}, " %.1f px: %.3f",
                            [&](double sigma) { return DecodeFraction(renderer, detector, 0.0, 0.0, 0.0, 0.20, sigma); });
}

// Tests that the brightness field is the same for the same seed and another for
// another, has mean 1 and sd its amplitude over a large floor, is smooth at its length
// scale, and that ApplyGain multiplies a uniform image by the gain under the camera.
TEST(CameraLight, TheBrightnessFieldFollowsItsSeed) {
  const BrightnessField a(0.2, 2.0, 7), b(0.2, 2.0, 7), c(0.2, 2.0, 8);
  int differ = 0;
  double sum = 0, sq = 0;
  int n = 0;
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 60; ++j) {
      const double x = 1.3 * i, y = 1.7 * j;  // far wider than the length scale
      EXPECT_EQ(a.Gain(x, y), b.Gain(x, y));
      if (std::fabs(a.Gain(x, y) - c.Gain(x, y)) > 1e-3) ++differ;
      sum += a.Gain(x, y);
      sq += a.Gain(x, y) * a.Gain(x, y);
      ++n;
      // Smooth: 1 cm apart the gain moves by under 5 x amplitude x 1 cm / length scale (its
      // slope's sd is amplitude / length scale).
      EXPECT_LT(std::fabs(a.Gain(x, y) - a.Gain(x + 0.01, y)), 0.005);
    }
  }
  EXPECT_GT(differ, n * 9 / 10);
  const double mean = sum / n, sd = std::sqrt(sq / n - mean * mean);
  // 32 cosines: the sample's mean and sd over 3,600 points scatter by a few per cent.
  EXPECT_NEAR(mean, 1.0, 0.05);
  EXPECT_NEAR(sd, 0.2, 0.05);
  const CameraView cam = Down(3.1, -2.4, 0.7);
  std::vector<float> grey(static_cast<std::size_t>(kW) * kH, 100.0f);
  ApplyGain(a, cam, grey);
  const double g = a.Gain(3.1, -2.4);
  EXPECT_NEAR(grey[static_cast<std::size_t>(kH / 2) * kW + kW / 2], 100 * g, 100 * 0.01);
  const BrightnessField off(0.0, 2.0, 7);
  EXPECT_EQ(off.Gain(1.0, 2.0), 1.0);
}

// One evaluation of paper-physics-camera at 352 x 288 for 30 s with `sets`.
EvaluationResult Evaluate(const std::vector<std::string>& sets) {
  const std::string src = FORMICA_SOURCE_DIR;
  const Registry registry = BuiltinRegistry();
  std::vector<ConfigOverride> overrides;
  for (const char* s : {"evaluation.duration_s=30", "sensing.camera.width=352", "sensing.camera.height=288"}) {
    overrides.push_back(ConfigOverride::Parse(s));
  }
  for (const std::string& s : sets) overrides.push_back(ConfigOverride::Parse(s));
  const WorldSpec world = LoadWorldFile(src + "/worlds/paper-physics-camera.yaml", overrides, registry);
  const Genome genome = LoadGenomeFile(src + "/worlds/params/paper-evolved.yaml", world.controller->parameters(),
                                       world.controller_id);
  physics::PhysicsSim sim(world, genome, SeedsForReplicate(5, 0));
  sim.Run();
  return sim.Result();
}

// Tests that an evaluation with every exposure mechanism on (blur, brightness field,
// shot and read noise) repeats bit for bit, and that the mechanisms change the images
// the decoder sees (the run's metrics differ from the sharp camera's).
TEST(CameraExposure, AnExposedEvaluationRepeatsBitForBit) {
  REQUIRE_OFFSCREEN();
  const std::vector<std::string> on = {"sensing.camera.exposure_s=0.033", "sensing.camera.light_amplitude=0.3",
                                       "sensing.camera.light_scale_m=2", "sensing.camera.light_seed=4",
                                       "sensing.camera.shot_sigma=8", "sensing.camera.noise_sigma=3"};
  const EvaluationResult a = Evaluate(on), b = Evaluate(on), sharp = Evaluate({});
  ASSERT_TRUE(a.ok) << a.failure;
  ASSERT_EQ(a.metrics.size(), b.metrics.size());
  for (std::size_t k = 0; k < a.metrics.size(); ++k) EXPECT_EQ(a.metrics[k].value, b.metrics[k].value) << a.metrics[k].name;
  EXPECT_EQ(a.collected, b.collected);
  EXPECT_GT(a.metric("camera_frames"), 0);
  // The images differ, so the measured tag positions do (and with them what follows).
  bool differ = false;
  for (std::size_t k = 0; k < a.metrics.size(); ++k) differ = differ || a.metrics[k].value != sharp.metrics[k].value;
  EXPECT_TRUE(differ);
}

// Tests that gating frames in which no tag reaches the image, or in which every tag was
// already sensed in its pass, changes nothing with every exposure mechanism on (blur,
// defocus, brightness field, shot and read noise, the iAnt world's settings): every metric
// but the frame and decode bookkeeping is the same bit for bit as with every frame rendered
// and decoded, and the same frames were due.
TEST(CameraExposure, GatingTagFreeFramesChangesNothing) {
  REQUIRE_OFFSCREEN();
  std::vector<std::string> on = {"sensing.camera.exposure_s=0.002",
                                 "sensing.camera.defocus_px=4.53", "sensing.camera.light_amplitude=0.2",
                                 "sensing.camera.light_scale_m=2", "sensing.camera.light_seed=1",
                                 "sensing.camera.shot_sigma=6", "sensing.camera.noise_sigma=2"};
  std::vector<std::string> off = on;
  off.push_back("sensing.camera.gating=false");
  const EvaluationResult gated = Evaluate(on), all = Evaluate(off);
  ASSERT_TRUE(gated.ok) << gated.failure;
  EXPECT_GT(gated.metric("tags_decoded"), 0);
  EXPECT_GT(gated.metric("camera_frames_gated"), 0);
  EXPECT_EQ(all.metric("camera_frames_gated"), 0);
  EXPECT_EQ(gated.metric("camera_frames") + gated.metric("camera_frames_gated"), all.metric("camera_frames"));
  EXPECT_EQ(gated.collected, all.collected);
  // Tags already sensed in their pass are not decoded again.
  EXPECT_LT(gated.metric("tags_decoded"), all.metric("tags_decoded"));
  ASSERT_EQ(gated.metrics.size(), all.metrics.size());
  for (std::size_t k = 0; k < gated.metrics.size(); ++k) {
    const std::string& name = gated.metrics[k].name;
    if (name == "camera_frames" || name == "camera_frames_gated" || name == "tags_decoded" || name == "decoded_unusable") continue;
    EXPECT_EQ(gated.metrics[k].value, all.metrics[k].value) << name;
  }
}

// Tests that with sensing.camera.whole_tags a tag is decoded only while its black square
// lies wholly in the image: every pass it detects had the tag whole in some frame, it
// renders fewer frames than the reference camera (frames with no whole tag are skipped),
// which does decode tags the edge cuts; and that the key is refused unless it is a boolean.
TEST(CameraExposure, WholeTagsDecodesOnlyTagsWhollyInView) {
  REQUIRE_OFFSCREEN();
  const std::vector<std::string> iant = {"sensing.camera.exposure_s=0.002", "sensing.camera.defocus_px=3",
                                         "sensing.camera.shot_sigma=6", "sensing.camera.noise_sigma=2",
                                         "evaluation.duration_s=120"};
  std::vector<std::string> whole = iant;
  whole.push_back("sensing.camera.whole_tags=true");
  const EvaluationResult ref = Evaluate(iant), only = Evaluate(whole);
  ASSERT_TRUE(only.ok) << only.failure;
  EXPECT_GT(only.metric("tag_detections"), 0);
  EXPECT_EQ(only.metric("tag_detections"), only.metric("tag_detections_whole"));
  EXPECT_LT(only.metric("camera_frames"), ref.metric("camera_frames"));
  // The reference camera does decode tags the image's edge cuts (4 of its 30 detected
  // passes here never had the tag whole), so the equality above says something.
  EXPECT_GT(ref.metric("tag_detections"), ref.metric("tag_detections_whole"));
  EXPECT_THROW(Evaluate({"sensing.camera.whole_tags=sometimes"}), ConfigError);
}

}  // namespace
}  // namespace formica::render
