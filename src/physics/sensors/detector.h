#pragma once
/// @file
/// The detectors' one interface (docs/model.md §6): how a robot's detector answers, frame by
/// frame, for the tags that lie in its camera's view by geometry. Implementations: the
/// footprint detector (a tag in the footprint is seen, with a miss drawn once per pass)
/// and the camera detector (the rendered image's decoded tags). TagSensing (tag_sensing.h)
/// keeps the passes and asks the detector.

#include <vector>

#include "core/geometry.h"
#include "core/random.h"

namespace formica::physics {

/// A tag a robot's detector reports, and where it measured it in the robot's frame.
struct Sighting {
  int tag = -1;
  Vec2 p_R{0, 0};
};

class ResourceDetector {
 public:
  virtual ~ResourceDetector() = default;
  /// Whether the detector takes frames in control period `period`.
  virtual bool FrameDue(long period) const = 0;
  /// Takes robot i's frame of control period `period` (before any other call for it).
  /// `known`: the tags it has already sensed in their present pass through its view, which
  /// a detector deciding per frame need not decode again (sensing them again changes
  /// nothing: a pass is detected once, and its tag was reported when it was).
  virtual void TakeFrame(int i, long period, const std::vector<int>& known) = 0;
  /// A tag has come into the view: whether the detector sees it for the whole pass (a
  /// detector that decides per pass draws from `draws`; one that decides per frame
  /// answers false and draws nothing).
  virtual bool SeesPass(Rng& draws) = 0;
  /// Whether the detector senses tag k in this frame; `pass_sees` is what it decided
  /// for the pass (SeesPass at the pass's start, or whether it has sensed it since).
  virtual bool Senses(int k, bool pass_sees) const = 0;
  /// Whether tag k's black square lies wholly inside robot i's image this frame
  /// (detectors with an image; others answer false).
  virtual bool WholeInView(int i, int k) const = 0;
  /// Appends where robot i measured tag k this frame (robot frame).
  virtual void Measure(int i, int k, std::vector<Sighting>& seen) const = 0;
};

}  // namespace formica::physics
