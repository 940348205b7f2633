#include "vision/tag_detector.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/apriltag_pose.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/common/matd.h>
#include <apriltag/common/zarray.h>
#include <apriltag/tag36h11.h>
}

namespace formica::vision {

struct TagDetector::Impl {
  apriltag_family_t* family = nullptr;
  apriltag_detector_t* detector = nullptr;
  std::vector<std::uint8_t> copy;  // the detector wants a stride it can own
};

TagDetector::TagDetector(const DetectorOptions& options) : impl_(std::make_unique<Impl>()) {
  if (!(options.decimate >= 1.0)) throw std::invalid_argument("detector decimate must be >= 1");
  if (options.bits_corrected < 0 || options.bits_corrected > 2) throw std::invalid_argument("bits_corrected must be 0..2");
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
    apriltag_detection_info_t info{det, tag_size_m, K.fx, K.fy, K.cx, K.cy};
    apriltag_pose_t pose{nullptr, nullptr};
    d.pose_error = estimate_tag_pose(&info, &pose);
    if (pose.R && pose.t) {
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) d.R_OT(i, j) = MATD_EL(pose.R, i, j);
        d.p_OT(i) = MATD_EL(pose.t, i, 0);
      }
    }
    // Debian's libapriltag exports no matd_* functions; a matd_t is one calloc'd block
    // (its data is a flexible array member), which is all matd_destroy frees.
    std::free(pose.R);
    std::free(pose.t);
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

}  // namespace formica::vision
