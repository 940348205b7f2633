#pragma once
/// @file
/// Drawing on a rendered frame after the fact (the video's trails, clock and count, and the
/// camera inset's detections outlined: app/cmd_render.cc): lines, dashed lines, outlines and
/// text in a fixed 5x7 pixel font, on an RGB Image, clipped to it. Nothing here touches the
/// GL scene or any result.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "render/image.h"

namespace formica::render {

struct Rgb {
  std::uint8_t r = 255, g = 255, b = 255;
};

/// A line from a to b (pixels, x right, y down), `width` pixels wide; with `dash` > 0, drawn
/// `dash` pixels on and `dash` off, starting `phase` pixels into the pattern.
void DrawLine(Image& image, const Eigen::Vector2d& a, const Eigen::Vector2d& b, Rgb colour, int width = 1,
              int dash = 0, double phase = 0);

/// The outline of the polygon through `corners` (closed).
void DrawOutline(Image& image, const std::vector<Eigen::Vector2d>& corners, Rgb colour, int width = 1);

/// `text` in the 5x7 font, each font pixel `scale` pixels square, its top-left at (x, y), on a
/// dark box with a margin of `scale` pixels. Characters: digits, A-Z (lower case drawn as
/// upper), space and : . / - + % ( ) =; any other is drawn as a box.
void DrawText(Image& image, int x, int y, const std::string& text, int scale, Rgb colour);

/// The width in pixels DrawText gives `text` (without its box).
int TextWidth(const std::string& text, int scale);

}  // namespace formica::render
