#pragma once
/// @file
/// An 8-bit image in memory (row 0 is the top row, as in PNG and video) and its
/// PNG reader and writer.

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

/// Writes `image` as PNG, atomically (a temporary name, then rename): a failure never
/// leaves half a file. Throws ConfigError(path, "", reason) if the path cannot be written.
void WritePng(const std::string& path, const Image& image);

/// Reads a PNG file (grey, grey+alpha, RGB, RGBA, palette; 8 or 16 bits) into an
/// image of 1, 3 or 4 channels of 8 bits (grey+alpha becomes RGBA; palette becomes RGB
/// or RGBA). Throws ConfigError(path, "", reason) if the file is missing, unreadable or
/// not a valid PNG; never crashes on a corrupt file.
Image ReadPng(const std::string& path);

}  // namespace formica::render
