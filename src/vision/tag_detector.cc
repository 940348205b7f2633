#include "vision/tag_detector.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <Eigen/Geometry>
#include <Eigen/SVD>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/common/matd.h>
#include <apriltag/common/zarray.h>
#include <apriltag/tag36h11.h>
}

namespace formica::vision {

struct TagDetector::Impl {
  apriltag_family_t* family = nullptr;
  apriltag_detector_t* detector = nullptr;
  std::vector<std::uint8_t> masked;  // the image handed over by Detect(..., keep)
  DetectorOptions options;
};

TagDetector::TagDetector(const DetectorOptions& options) : impl_(std::make_unique<Impl>()) {
  if (!(options.decimate >= 1.0)) throw std::invalid_argument("detector decimate must be >= 1");
  if (options.bits_corrected < 0 || options.bits_corrected > 2) throw std::invalid_argument("bits_corrected must be 0..2");
  impl_->options = options;
  impl_->family = tag36h11_create();
  impl_->detector = apriltag_detector_create();
  apriltag_detector_add_family_bits(impl_->detector, impl_->family, options.bits_corrected);
  impl_->detector->quad_decimate = static_cast<float>(options.decimate);
  impl_->detector->quad_sigma = static_cast<float>(options.blur_sigma);
  impl_->detector->refine_edges = options.refine_edges;
  impl_->detector->nthreads = 1;
  impl_->detector->debug = false;
}

TagDetector::~TagDetector() {
  if (impl_->detector) apriltag_detector_destroy(impl_->detector);
  if (impl_->family) tag36h11_destroy(impl_->family);
}

std::vector<Detection> TagDetector::Detect(const std::uint8_t* grey, int width, int height, int stride,
                                           const PinholeIntrinsics& K, double tag_size_m) {
  // image_u8_t over the caller's pixels (the detector only reads its input).
  image_u8_t im{width, height, stride, const_cast<std::uint8_t*>(grey)};
  zarray_t* found = apriltag_detector_detect(impl_->detector, &im);
  std::vector<Detection> out;
  out.reserve(static_cast<std::size_t>(zarray_size(found)));
  for (int n = 0; n < zarray_size(found); ++n) {
    apriltag_detection_t* det = nullptr;
    zarray_get(found, n, &det);
    Detection d;
    d.id = det->id;
    d.hamming = det->hamming;
    d.margin = det->decision_margin;
    d.centre = Eigen::Vector2d(det->c[0], det->c[1]);
    for (int c = 0; c < 4; ++c) d.corners[static_cast<std::size_t>(c)] = Eigen::Vector2d(det->p[c][0], det->p[c][1]);
    // The pose from the homography: H maps the tag's square [-1, 1]^2 to pixels, so
    // K^-1 H = s [r1 r2 t] with t in half tag sizes. (libapriltag's estimate_tag_pose
    // refines this by orthogonal iteration but prints to stderr on ambiguous views.)
    Eigen::Matrix3d H;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) H(i, j) = MATD_EL(det->H, i, j);
    }
    Eigen::Matrix3d Kinv = Eigen::Matrix3d::Identity();
    Kinv(0, 0) = 1 / K.fx;
    Kinv(1, 1) = 1 / K.fy;
    Kinv(0, 2) = -K.cx / K.fx;
    Kinv(1, 2) = -K.cy / K.fy;
    Eigen::Matrix3d M = Kinv * H;
    double scale = 2.0 / (M.col(0).norm() + M.col(1).norm());
    if (M(2, 2) * scale < 0) scale = -scale;  // the tag lies in front of the camera
    M *= scale;
    d.p_OT = M.col(2) * (0.5 * tag_size_m);
    Eigen::Matrix3d R;
    R.col(0) = M.col(0);
    R.col(1) = M.col(1);
    R.col(2) = M.col(0).cross(M.col(1));
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    d.R_OT = svd.matrixU() * svd.matrixV().transpose();
    // How far the fitted rotation's columns were from unit length: a quality figure.
    d.pose_error = std::abs(M.col(0).norm() - 1) + std::abs(M.col(1).norm() - 1);
    out.push_back(d);
  }
  apriltag_detections_destroy(found);
  // Sorted by id then position, so the answer never depends on the detector's internal order.
  std::sort(out.begin(), out.end(), [](const Detection& a, const Detection& b) {
    if (a.id != b.id) return a.id < b.id;
    if (a.centre.x() != b.centre.x()) return a.centre.x() < b.centre.x();
    return a.centre.y() < b.centre.y();
  });
  return out;
}

int TagDetector::ContextPx() const {
  const DetectorOptions& o = impl_->options;
  const int f = static_cast<int>(std::ceil(o.decimate));
  // A decimated pixel's threshold reads its own and the neighbouring tiles (4 pixels
  // each): up to 7 pixels away, 8 to be round; the blur reaches 2 sd and a pixel more.
  const int blur = o.blur_sigma > 0 ? static_cast<int>(std::ceil(2 * o.blur_sigma)) + 1 : 0;
  // Decimation samples every f-th pixel; edge refinement and decoding read within the
  // quad (and a pixel or two of its edge), which `keep` holds.
  return f * (8 + blur + 1) + 2;
}

TagDetector::Region TagDetector::ContextOf(const Region& keep, int width, int height) const {
  if (keep.x1 <= keep.x0 || keep.y1 <= keep.y0) return {};
  const int reach = ContextPx();
  return {std::max(0, keep.x0 - reach), std::max(0, keep.y0 - reach), std::min(width, keep.x1 + reach),
          std::min(height, keep.y1 + reach)};
}

std::vector<Detection> TagDetector::Detect(const std::uint8_t* grey, int width, int height, int stride,
                                           const PinholeIntrinsics& K, double tag_size_m, const Region& keep) {
  if (keep.x1 <= keep.x0 || keep.y1 <= keep.y0) return {};  // no tag lies wholly in nothing
  const auto [x0, y0, x1, y1] = ContextOf(keep, width, height);
  if (x0 == 0 && y0 == 0 && x1 == width && y1 == height) return Detect(grey, width, height, stride, K, tag_size_m);
  std::vector<std::uint8_t>& m = impl_->masked;
  // A flat grey: every tile wholly in it has no contrast, so the threshold gives it
  // "unknown" (127), which the segmentation skips.
  m.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 127);
  for (int j = y0; j < y1; ++j) {
    std::memcpy(m.data() + static_cast<std::size_t>(j) * width + x0, grey + static_cast<std::size_t>(j) * stride + x0,
                static_cast<std::size_t>(std::max(0, x1 - x0)));
  }
  return Detect(m.data(), width, height, width, K, tag_size_m);
}

}  // namespace formica::vision
