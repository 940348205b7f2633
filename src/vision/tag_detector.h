#pragma once
/// @file
/// The fiducial detector (libapriltag, family tag36h11) and its answers as value
/// types: tag id, corners, and the tag's pose in the camera's optical frame from
/// the homography and the camera's intrinsics. Single-threaded; one detector per
/// evaluation (it holds the family's decoding table, a few MB).

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace formica::vision {

/// Pinhole intrinsics in pixels; pixel (i, j) covers [i, i+1) x [j, j+1).
struct PinholeIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

struct DetectorOptions {
  double decimate = 2.0;     ///< the quad search runs on an image this much smaller (>= 1)
  double blur_sigma = 0.0;   ///< Gaussian blur of the segmented image, pixels
  int bits_corrected = 1;    ///< bit errors the decoder may correct (0..2; more admits false positives)
  bool refine_edges = true;  ///< snap quad edges to strong gradients at full resolution
};

/// One decoded tag.
struct Detection {
  int id = -1;
  int hamming = 0;           ///< bits corrected
  double margin = 0;         ///< the decoder's decision margin (higher is surer)
  Eigen::Vector2d centre{0, 0};                 ///< pixels
  std::array<Eigen::Vector2d, 4> corners{};     ///< pixels, counter-clockwise around the tag
  Eigen::Matrix3d R_OT = Eigen::Matrix3d::Identity();  ///< tag frame in the optical frame O
  Eigen::Vector3d p_OT{0, 0, 0};                ///< the tag's centre in O, metres
  double pose_error = 0;     ///< how far the homography was from a rigid pose (0 = exact)
};

class TagDetector {
 public:
  explicit TagDetector(const DetectorOptions& options = {});
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  /// Detects tags in a grey image (row 0 at the top, `stride` bytes per row).
  /// `tag_size_m` is the side of the tag's black square (what the pose needs).
  std::vector<Detection> Detect(const std::uint8_t* grey, int width, int height, int stride,
                                const PinholeIntrinsics& K, double tag_size_m);

  /// Pixels [x0, x1) x [y0, y1) of an image.
  struct Region {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  };
  /// The same for tags lying wholly inside `keep`: the detector is handed the whole image
  /// with every pixel farther than ContextPx() from `keep` made one flat grey (which its
  /// threshold marks as no edge at all), so the quads of a tag inside are fitted from the
  /// same pixels, thresholds and coordinates as in the whole image, while the floor's
  /// noise elsewhere costs nothing to segment. An empty `keep` finds nothing.
  std::vector<Detection> Detect(const std::uint8_t* grey, int width, int height, int stride,
                                const PinholeIntrinsics& K, double tag_size_m, const Region& keep);

  /// How far (pixels) the detector looks from a pixel to read it: its threshold takes the
  /// extremes of the 3 x 3 tiles of 4 decimated pixels round it (plus the blur's reach).
  int ContextPx() const;
  /// `keep` grown by ContextPx() and clipped to a width x height image: the pixels
  /// Detect(..., keep) hands over as they are (empty for an empty `keep`).
  Region ContextOf(const Region& keep, int width, int height) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace formica::vision
