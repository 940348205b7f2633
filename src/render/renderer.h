#pragma once
/// @file
/// Draws a scene into an image with OpenGL (off-screen, this thread's OSMesa
/// context): robots from their visuals, tags with their tag36h11 image on top,
/// floor, nest and fence. Deterministic: the same scene, state and camera give the
/// same pixels. Tags and robots outside the camera's view are culled before drawing.

#include <memory>
#include <thread>

#include "render/camera.h"
#include "render/image.h"
#include "render/scene.h"

namespace formica::render {

struct RenderOptions {
  int samples = 1;  ///< multisampling (1 = none; 4 smooths the overview's edges)
};

/// What the last frame drew (tests and benchmarks).
struct FrameStats {
  int tags_drawn = 0, robots_drawn = 0, draw_calls = 0;
};

class Renderer {
 public:
  /// Uploads the scene's meshes and textures to this thread's context. Use the
  /// renderer only on the thread that made it. Throws std::runtime_error if no
  /// off-screen context can be made.
  explicit Renderer(const SceneDesc& scene, const RenderOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders `state` seen by `camera` into `out` (resized to the camera's image;
  /// `channels` 1 = grey (luma), 3 = RGB, 4 = RGBA). Row 0 is the top.
  void Render(const SceneState& state, const CameraView& camera, Image& out, int channels = 3);
  /// The same, drawing and reading back only the pixels of `region` (clipped to the
  /// image) through the scissor test, which leaves each of them the value the whole
  /// frame gives it; `out` (resized to the camera's image) keeps whatever its other
  /// pixels held. An empty region draws nothing.
  void Render(const SceneState& state, const CameraView& camera, Image& out, int channels, const PixelBox& region);
  Image Render(const SceneState& state, const CameraView& camera, int channels = 3);

  const FrameStats& last_frame() const { return stats_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  FrameStats stats_;
};

}  // namespace formica::render
