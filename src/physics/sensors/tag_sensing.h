#pragma once
/// @file
/// What each robot senses of the tags (docs/model.md §6): every frame of its detector, the tags
/// whose centres lie in its camera's footprint are in view (by geometry); each pass of a
/// tag through the view draws the injected miss (`errors.detection_miss_rate`) once from
/// the robot's detector stream, and the detector says whether it senses the tag. Owns
/// each robot's passes in progress and the streams; counts passes and detections.

#include <cstdint>
#include <memory>
#include <vector>

#include "core/random.h"
#include "core/world_spec.h"
#include "physics/sensors/detector.h"

namespace formica::physics {

class FootprintGeometry;
class PhysicsWorld;
struct PhysicsMetrics;

/// A tag in a robot's view at its last frame, through one pass.
struct InView {
  int tag;
  bool keep;      ///< not dropped by the injected miss (drawn once per pass)
  bool detected;  ///< the detector has sensed it in this pass
  bool whole = false;  ///< the tag's black square lay wholly inside the image in some frame of the pass
  bool counted_whole = false;
  bool ignored = false;  ///< a search for new tags began this pass over a tag read before
};

/// What a robot looks for: any tag (the neighbour count), or tags not read before (a
/// search that reads tags in place: those read before are passed over, uncounted).
enum class Wanted : std::uint8_t { kAny, kUnread };

class TagSensing {
 public:
  TagSensing(const WorldSpec& world, const PhysicsWorld& physics, const FootprintGeometry& view, ResourceDetector& detector,
             std::uint64_t behaviour_seed, int robots, PhysicsMetrics& metrics);
  /// The detector's answer for robot i in control period `period`: the tags it reports
  /// (empty when no frame is due), looking for `wanted`. Consumes detector draws (the
  /// same whatever is wanted).
  std::vector<Sighting> Sightings(int i, long period, Wanted wanted);
  /// Whether the detector takes a frame in control period `period`.
  bool FrameDue(long period) const { return detector_.FrameDue(period); }
  /// The tags in robot i's view at its last frame, by geometry.
  const std::vector<InView>& in_view(int i) const { return in_view_[static_cast<std::size_t>(i)]; }
  /// Ends robot i's passes (it stops looking: a new task).
  void Forget(int i) { in_view_[static_cast<std::size_t>(i)].clear(); }

 private:
  const WorldSpec& world_;
  const PhysicsWorld& physics_;
  const FootprintGeometry& view_;
  ResourceDetector& detector_;
  PhysicsMetrics& metrics_;
  std::vector<Rng> rng_;
  std::vector<std::vector<InView>> in_view_;
  std::vector<int> known_;  // the frame's tags already sensed in their pass (TakeFrame)
};

}  // namespace formica::physics
