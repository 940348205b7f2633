#pragma once
/// @file
/// An 8-bit image in memory (row 0 is the top row, as in PNG and video) and its
/// PNG reader and writer.

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace formica::render {

/// Pixels of an image, row 0 at the top, channels interleaved (1 = grey, 3 = RGB, 4 = RGBA).
struct Image {
  int width = 0, height = 0, channels = 3;
  std::vector<std::uint8_t> pixels;  ///< width * height * channels bytes

  Image() = default;
  Image(int w, int h, int c) : width(w), height(h), channels(c), pixels(static_cast<std::size_t>(w) * h * c, 0) {}
  std::uint8_t* row(int y) { return pixels.data() + static_cast<std::size_t>(y) * width * channels; }
  const std::uint8_t* row(int y) const { return pixels.data() + static_cast<std::size_t>(y) * width * channels; }
  std::uint8_t at(int x, int y, int c = 0) const { return row(y)[x * channels + c]; }
};

/// Pixels [x0, x1) x [y0, y1) of an image (row 0 at the top).
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  bool operator==(const PixelBox&) const = default;
};

/// `b` grown by `d` pixels on every side.
inline PixelBox Grown(const PixelBox& b, int d) { return {b.x0 - d, b.y0 - d, b.x1 + d, b.y1 + d}; }
/// `b` clipped to a width x height image.
inline PixelBox Clipped(const PixelBox& b, int width, int height) {
  return {std::clamp(b.x0, 0, width), std::clamp(b.y0, 0, height), std::clamp(b.x1, 0, width), std::clamp(b.y1, 0, height)};
}
/// The pixels in both ({0, 0, 0, 0} if they do not overlap).
inline PixelBox Intersection(const PixelBox& a, const PixelBox& b) {
  const PixelBox c{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
  return c.empty() ? PixelBox{} : c;
}
/// The smallest box holding both (an empty one adds nothing).
inline PixelBox Union(const PixelBox& a, const PixelBox& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

/// Writes `image` as PNG, atomically (a temporary name, then rename): a failure never
/// leaves half a file. Throws ConfigError(path, "", reason) if the path cannot be written.
void WritePng(const std::string& path, const Image& image);

/// Reads a PNG file (grey, grey+alpha, RGB, RGBA, palette; 8 or 16 bits) into an
/// image of 1, 3 or 4 channels of 8 bits (grey+alpha becomes RGBA; palette becomes RGB
/// or RGBA). Throws ConfigError(path, "", reason) if the file is missing, unreadable or
/// not a valid PNG; never crashes on a corrupt file.
Image ReadPng(const std::string& path);

}  // namespace formica::render
