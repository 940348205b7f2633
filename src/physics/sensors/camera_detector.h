#pragma once
/// @file
/// The camera detector (docs/model.md §6, `sensing.detector: camera`): at `sensing.camera.rate_hz`
/// the robot's down camera is rendered, goes through the exposure pass (optional motion
/// blur from the robot's true velocity over `sensing.camera.exposure_s`, a brightness
/// field over the floor, image and shot noise from a stream per robot and frame;
/// docs/iant-world.md, "The camera") and through the tag36h11 detector; a decoded tag is found where
/// the detection places it through the robot's own camera mount. Frames in which no tag
/// can be in view, or in which every tag the frame could sense was already sensed in its
/// pass through the view, are skipped (gating; changes no result but the counts of frames
/// and decodes); with `sensing.camera.whole_tags`
/// only tags wholly in the image are decoded, and frames with none are skipped. Owns this evaluation's
/// renderer, tag detector and last image, and counts frames and decodes.

#include <cstdint>
#include <memory>
#include <optional>

#include "physics/physics_spec.h"
#include "physics/robot_builder.h"
#include "physics/sensors/detector.h"
#include "render/camera.h"
#include "render/exposure.h"
#include "render/image.h"
#include "render/scene.h"

namespace formica::render {
class Renderer;
class BrightnessField;
}
namespace formica::vision {
class TagDetector;
}

namespace formica::physics {

class PhysicsWorld;
class FootprintGeometry;
struct PhysicsMetrics;
struct PhaseTimes;

/// Robot i's down camera: its pose and the world's intrinsics.
render::CameraView DownCameraView(const PhysicsSpec& spec, const PhysicsWorld& world, int i);

class CameraDetector final : public ResourceDetector {
 public:
  /// Made on the evaluation's thread (its renderer's context is that thread's).
  CameraDetector(const PhysicsSpec& spec, const RobotPlan& plan, const render::SceneDesc& scene,
                 const PhysicsWorld& world, const FootprintGeometry& view, std::uint64_t behaviour_seed,
                 PhysicsMetrics& metrics);
  ~CameraDetector() override;

  /// The last image taken (empty before the first frame), after the exposure pass; with
  /// gating, only the pixels the decoder read (DecodedRegion) are this frame's.
  const render::Image& last_frame() const { return frame_; }
  /// Adds render and decode times to `times` (nullptr: not timed).
  void set_timing(PhaseTimes* times) { times_ = times; }

  // The camera takes a frame every camera_every_ control periods.
  bool FrameDue(long period) const override { return period % camera_every_ == 0; }

 private:
  // The frame's questions (ResourceDetector, asked through DetectorFrame).
  void Take(int i, long period, const std::vector<int>& known) override;
  // Decided per frame, by the decoder: no per-pass draw.
  bool SeesPass(Rng& draws) override;
  bool Senses(int k, bool pass_sees) const override;
  bool WholeInView(int i, int k) const override;
  void Measure(int i, int k, std::vector<Sighting>& seen) const override;

  int MatchTag(int id, Vec2 p_W) const;
  /// Whether robot i's frame could sense no tag not in `known` (gating skips it).
  bool NothingNew(int i, const std::vector<int>& known) const;
  /// The exposure pass on the rendered frame_ (blur, brightness field, noise; camera.h keys),
  /// of `state` seen from `cam` moving with `twist`; `tag_box` is TagPixels of the same,
  /// `decode_box` those of the tags the decoder may report.
  void Expose(int i, long period, const render::CameraView& cam, const render::SceneState& state,
              const render::Twist& twist, const render::PixelBox& tag_box, const render::PixelBox& decode_box);
  /// Robot i's frame `period`'s noise seed (render::PixelNormal).
  std::uint64_t NoiseSeed(int i, long period) const;
  /// The pixels the decoder reads, and so the only ones made: with a masked decode,
  /// `tag_box` grown by the decoder's context; otherwise the whole image (none).
  std::optional<render::PixelBox> DecodedRegion(const render::CameraView& cam, const render::PixelBox& tag_box) const;

  const PhysicsSpec& spec_;
  const RobotPlan& plan_;
  const PhysicsWorld& world_;
  const FootprintGeometry& view_;
  PhysicsMetrics& metrics_;
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<vision::TagDetector> tag_detector_;
  std::unique_ptr<render::BrightnessField> light_;  // null: uniform
  render::ExposureScratch exposure_;                // the exposure pass's working space
  render::Image frame_;
  int camera_every_ = 1;          // control periods per camera frame
  bool masked_decode_ = false;    // the decoder reads only DecodedRegion (gating, a noisy image)
  std::uint64_t image_seed_ = 0;  // image noise: one stream per robot and frame
  PhaseTimes* times_ = nullptr;
  std::vector<int> whole_;          // this frame's tags wholly in view (sensing.camera.whole_tags)
  std::vector<int> decoded_;        // this frame's decoded, usable tags
  std::vector<Sighting> measured_;  // and where the robot measured them
};

}  // namespace formica::physics
