#include "vision/tag_family.h"

#include <memory>
#include <stdexcept>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
}

namespace formica::vision {
namespace {

struct FamilyDeleter {
  void operator()(apriltag_family_t* f) const { tag36h11_destroy(f); }
};
using FamilyPtr = std::unique_ptr<apriltag_family_t, FamilyDeleter>;

TagImage ToImage(apriltag_family_t* family, int id) {
  image_u8_t* im = apriltag_to_image(family, id);
  if (im == nullptr) throw std::runtime_error("apriltag_to_image failed for tag36h11 id " + std::to_string(id));
  TagImage out;
  out.size = im->width;
  out.grey.resize(static_cast<std::size_t>(im->width * im->height));
  for (int y = 0; y < im->height; ++y) {
    for (int x = 0; x < im->width; ++x) {
      out.grey[static_cast<std::size_t>(y * im->width + x)] = im->buf[y * im->stride + x];
    }
  }
  image_u8_destroy(im);
  return out;
}

}  // namespace

TagFamilyInfo Tag36h11Info() {
  FamilyPtr f(tag36h11_create());
  return {f->name, static_cast<int>(f->ncodes), f->total_width, f->width_at_border};
}

TagImage Tag36h11Image(int id) {
  FamilyPtr f(tag36h11_create());
  if (id < 0 || id >= static_cast<int>(f->ncodes)) {
    throw std::out_of_range("tag36h11 has ids 0.." + std::to_string(f->ncodes - 1) + ", not " + std::to_string(id));
  }
  return ToImage(f.get(), id);
}

std::vector<TagImage> Tag36h11Images() {
  FamilyPtr f(tag36h11_create());
  std::vector<TagImage> all;
  all.reserve(f->ncodes);
  for (int id = 0; id < static_cast<int>(f->ncodes); ++id) all.push_back(ToImage(f.get(), id));
  return all;
}

}  // namespace formica::vision
