#pragma once
/// @file
/// The fiducial family printed on every tag (tag36h11), taken from the apriltag
/// library's own family data, so the images drawn on tags are exactly the codes
/// its detector decodes.

#include <cstdint>
#include <string>
#include <vector>

namespace formica::vision {

/// One tag's printed image: `size` x `size` grey pixels, row 0 at the top, 0 black,
/// 255 white. For tag36h11 the image is 10 x 10: a white outer ring, a black ring
/// (the black square is 8 of the 10 cells wide), then 6 x 6 data cells.
struct TagImage {
  int size = 0;
  std::vector<std::uint8_t> grey;
  std::uint8_t at(int x, int y) const { return grey[static_cast<std::size_t>(y * size + x)]; }
};

/// The family's facts.
struct TagFamilyInfo {
  std::string name;     ///< "tag36h11"
  int ids = 0;          ///< number of codes (587)
  int total_width = 0;  ///< cells across the whole printed image (10)
  int black_width = 0;  ///< cells across the black square (8): the detector's "tag size"
};

TagFamilyInfo Tag36h11Info();

/// The printed image of tag36h11 id `id` (0 <= id < ids); throws std::out_of_range otherwise.
TagImage Tag36h11Image(int id);

/// Every id's image, in id order (what the renderer uploads once).
std::vector<TagImage> Tag36h11Images();

}  // namespace formica::vision
