#pragma once
/// @file
/// The camera's exposure as an image pass (docs/iant-world.md, "The camera"): motion
/// blur made by filtering a rendered frame along the image motion of the floor during
/// the exposure, and a smooth, seeded brightness (gain) field over the floor. Pure
/// image and geometry code: it knows nothing of Bullet (the caller hands it the
/// camera's twist).

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "core/random.h"
#include "render/camera.h"
#include "render/image.h"
#include "render/scene.h"

namespace formica {
class Rng;
}

namespace formica::render {

/// A rigid body's velocity in W: angular velocity `w` (rad/s) and `v`, the velocity
/// (m/s) of the body point that is at W's origin now (so a point p moves at v + w x p).
struct Twist {
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
};

/// The pose `X` after moving for `tau` seconds (negative: before) with constant twist
/// `t` (the exact screw motion, exp(tau xi) X).
Eigen::Isometry3d Advance(const Eigen::Isometry3d& X, const Twist& t, double tau);

/// The times (s, relative to the frame's instant, all in [-exposure, 0]) of n equal
/// sub-intervals' middles of an exposure that ends at the frame's instant.
std::vector<double> ExposureTimes(double exposure_s, int n);

/// The homography (pixel coordinates, u right, v down, centres at +0.5) taking a pixel
/// of `cam_k` to the pixel of `cam_0` that sees the same point of the plane z = plane_z.
Eigen::Matrix3d PlaneHomography(const CameraView& cam_0, const CameraView& cam_k, double plane_z);

/// `cam` with `margin` pixels more on each side and the same focal length and centre.
CameraView WithMargin(const CameraView& cam, int margin);

/// How the exposure is sampled for one frame: the homographies from each sample's
/// image into the frame's (rendered with `margin`), and the margin the frame needs.
struct BlurPlan {
  int margin = 0;                   ///< pixels the rendered frame needs on each side
  std::vector<Eigen::Matrix3d> H;   ///< per sample: output pixel -> rendered (margin) pixel
  double max_shift_px = 0;          ///< greatest image motion of a corner over the exposure
};

/// The plan for a camera `cam` moving with twist `t` during an exposure of `exposure_s`
/// that ends at the frame's instant, the floor points at height `plane_z`: samples
/// about a pixel apart along the fastest corner's path (at least 2, at most max_samples),
/// margin enough for the image motion (at most max_margin; beyond it the edge pixels
/// are repeated).
BlurPlan PlanBlur(const CameraView& cam, const Twist& t, double exposure_s, double plane_z, int max_samples = 64,
                  int max_margin = 160);

/// Motion blur by filtering: out(p) = the mean over the plan's samples of `frame` (grey,
/// rendered with the plan's margin) at H_k p, bilinear, for p in `box`; elsewhere the
/// frame's own pixel. Only the pixels of `live` are made (the rest of `out` is left as it
/// was). `out` is the camera's size (frame's size less the margins), in grey levels (not
/// rounded).
void BlurAlongMotion(const Image& frame, const BlurPlan& plan, int width, int height, const PixelBox& box,
                     const PixelBox& live, std::vector<float>& out);

/// The pixels of the rendered frame (with the plan's margin, `framed_width` x
/// `framed_height`) that BlurAlongMotion reads to make `live` with the blur over `box`
/// (the bilinear samples' neighbours and a pixel of slack; the whole frame where a
/// sample's homography does not keep the box in front of the camera).
PixelBox BlurReads(const BlurPlan& plan, const PixelBox& box, const PixelBox& live, int framed_width, int framed_height);

/// The pixels of `cam`'s image that any tag of `state` (boxes of side `tag_size_m` and
/// thickness `tag_thickness_m`, in any pose: the bounds of their eight corners' images)
/// covers at some instant of the plan's exposure, grown by 2 px and clipped to the image:
/// the only pixels whose blur a decoder can use (elsewhere is floor, nest, fence or
/// robot). Empty when no tag reaches the image at all (the camera's gate); the whole image
/// when a tag lies at or behind the camera's plane.
PixelBox TagPixels(const SceneState& state, const CameraView& cam, const Twist& t, double exposure_s,
                   double tag_size_m, double tag_thickness_m);

/// A smooth brightness field over the floor: gain(p) = max(0, 1 + amplitude f(p)),
/// f a sum of 32 random cosines with wave vectors ~ N(0, 1/scale^2) per axis (unit
/// variance; the covariance of a squared-exponential field with length `scale_m`),
/// drawn from `seed`.
class BrightnessField {
 public:
  BrightnessField(double amplitude, double scale_m, std::uint64_t seed);
  double Gain(double x_m, double y_m) const;

 private:
  double amplitude_;
  std::vector<Eigen::Vector3d> modes_;  // (kx, ky, phase)
};

/// Multiplies `grey` (width x height) by the field's gain at the floor point each pixel
/// sees, bilinear between the gains at the image's four corners' floor points (the
/// field's length scale is far above the camera's footprint), at the pixels of `live`
/// (default: all).
void ApplyGain(const BrightnessField& field, const CameraView& cam, std::vector<float>& grey);
void ApplyGain(const BrightnessField& field, const CameraView& cam, std::vector<float>& grey, const PixelBox& live);

/// The defocus filter's taps: exp(-d^2 / 2 sigma_px^2) for d = -r..r, r = ceil(3 sigma_px)
/// (DefocusReach), summed in float and divided by their sum (entry d + r is tap d).
std::vector<float> DefocusKernel(double sigma_px);
/// How far (pixels) the defocus filter reads from a pixel: ceil(3 sigma_px), 0 when off.
int DefocusReach(double sigma_px);

/// Defocus by filtering: a separable Gaussian point spread of sd `sigma_px` applied to
/// `grey` (width x height) at the pixels of `box` (neighbours read from the whole image,
/// its edge repeated); elsewhere unchanged. `scratch` is working space.
void Defocus(std::vector<float>& grey, int width, int height, double sigma_px, const PixelBox& box,
             std::vector<float>& scratch);

class Renderer;

/// The exposure pass's settings (sensing.camera.* keys; each 0 / null = off).
struct ExposureOptions {
  double exposure_s = 0;    ///< motion blur over this exposure (ending at the frame's instant)
  double plane_z = 0;       ///< the height of the floor points the blur follows (the tags' tops)
  double tag_size_m = 0.05; ///< side of a tag (where the blur is computed)
  double tag_thickness_m = 0.005;  ///< and its thickness
  double noise_sigma = 0;   ///< read noise, grey levels
  double shot_sigma = 0;    ///< shot noise at white, grey levels (sd grows as sqrt(grey / 255))
  double defocus_px = 0;    ///< sd of the lens's Gaussian point spread on the floor's image (defocus), px
  const BrightnessField* light = nullptr;
  std::uint64_t noise_seed = 0;             ///< the frame's noise (PixelNormal)
  /// The pixels made (none: the whole image). Each gets the value the whole image's pass
  /// gives it; only what they read is rendered and filtered, and the rest of `out` is
  /// unspecified.
  std::optional<PixelBox> region;
};

/// Working space of the exposure pass, kept between frames (so that a frame allocates
/// nothing): the rendered frame (with the blur's margin), the filtered grey image and the
/// defocus filter's row sums.
struct ExposureScratch {
  Image rendered;
  std::vector<float> grey;
  std::vector<float> rows;
};

/// One exposed grey frame of `state` from `cam` moving with twist `t`: rendered (with the
/// blur's margin), blurred along the motion where tags lie (TagPixels), defocused there,
/// multiplied by the brightness field, noise added and rounded to 0..255 into `out`
/// (AddNoiseAndRound), at the pixels of options.region. `work` is scratch space kept
/// between frames.
void ExposeFrame(Renderer& renderer, const SceneState& state, const CameraView& cam, const Twist& t,
                 const ExposureOptions& options, Image& out, ExposureScratch& work);
/// The same with the tags' pixels already found (`tag_box` = TagPixels(state, cam, t,
/// options.exposure_s, options.tag_size_m, options.tag_thickness_m)).
void ExposeFrame(Renderer& renderer, const SceneState& state, const CameraView& cam, const Twist& t,
                 const ExposureOptions& options, const PixelBox& tag_box, Image& out, ExposureScratch& work);

namespace internal {
inline constexpr std::uint64_t kGamma = 0x9E3779B97F4A7C15ull;  // SplitMix64's increment
/// PixelNormal's draw after its first word `r` fell outside its layer's rectangle.
double PixelNormalAfter(std::uint64_t seed, std::uint64_t p, std::uint64_t r);
}  // namespace internal

/// Pixel p's standard normal draw for a frame of seed `seed`, counter-based: its first
/// 64-bit word is SplitMix64's p-th output for `seed` (Mix64(seed + p * golden gamma)), the
/// rare further words the ziggurat needs (about one pixel in 80) come from the SplitMix64
/// stream of DeriveSeed(seed, p). Each pixel's draw is its own, so noising any part of an
/// image gives that part the values the whole image's pass would. Inline: the common
/// path (the first word inside its layer's rectangle) is the noise pass's inner loop.
inline double PixelNormal(std::uint64_t seed, std::uint64_t p) {
  const formica::internal::ZigguratTables& z = formica::internal::Ziggurat();
  const std::uint64_t r = Mix64(seed + p * internal::kGamma);
  const formica::internal::ZigguratWord word = formica::internal::ReadZigguratWord(r, z);
  if (word.mag < z.k[word.layer]) return word.x;
  return internal::PixelNormalAfter(seed, p, r);
}

/// The sensor's noise and quantisation: out[p] = RoundToGrey(v + PixelNormal(seed, p)
/// sqrt(noise_sigma^2 + shot_sigma^2 clamp(v, 0, 255) / 255)) for v = work[p] (an image
/// `width` pixels wide) at the pixels of `region` (RoundToGrey(v) when both sigmas are
/// 0); the other pixels of `out` are left as they were.
void AddNoiseAndRound(const std::vector<float>& work, int width, double noise_sigma, double shot_sigma,
                      std::uint64_t seed, const PixelBox& region, std::uint8_t* out);

/// A grey level rounded to 0..255: std::clamp(std::lround(v), 0, 255), bit for bit
/// (halves away from zero; NaN gives 0) for any v below 2^63 (where lround overflows),
/// without the library call.
inline std::uint8_t RoundToGrey(double v) {
  if (!(v > 0)) return 0;
  if (v >= 255) return 255;
  const int t = static_cast<int>(v);  // v in (0, 255): v - t is exact
  return static_cast<std::uint8_t>(t + (v - t >= 0.5 ? 1 : 0));
}

}  // namespace formica::render
