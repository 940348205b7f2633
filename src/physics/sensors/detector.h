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

class ResourceDetector;

/// Robot i's frame of one control period, once taken (ResourceDetector::TakeFrame): the only
/// way to ask the detector about the tags of that frame, so that no question comes before the
/// frame is taken or names another robot than the frame's.
class DetectorFrame {
 public:
  /// A tag has come into the view: whether the detector sees it for the whole pass (a
  /// detector that decides per pass draws from `draws`; one that decides per frame
  /// answers false and draws nothing).
  bool SeesPass(Rng& draws) const;
  /// Whether the detector senses tag k in this frame; `pass_sees` is what it decided
  /// for the pass (SeesPass at the pass's start, or whether it has sensed it since).
  bool Senses(int k, bool pass_sees) const;
  /// Whether tag k's black square lies wholly inside the image this frame (detectors
  /// with an image; others answer false).
  bool WholeInView(int k) const;
  /// Appends where the robot measured tag k this frame (robot frame).
  void Measure(int k, std::vector<Sighting>& seen) const;

 private:
  friend class ResourceDetector;
  DetectorFrame(ResourceDetector& detector, int robot) : detector_(detector), robot_(robot) {}
  ResourceDetector& detector_;
  int robot_;
};

class ResourceDetector {
 public:
  virtual ~ResourceDetector() = default;
  /// Whether the detector takes frames in control period `period`.
  virtual bool FrameDue(long period) const = 0;
  /// Takes robot i's frame of control period `period`, and returns it to be asked about.
  /// `known`: the tags it has already sensed in their present pass through its view, which
  /// a detector deciding per frame need not decode again (sensing them again changes
  /// nothing: a pass is detected once, and its tag was reported when it was).
  DetectorFrame TakeFrame(int i, long period, const std::vector<int>& known) {
    Take(i, period, known);
    return DetectorFrame(*this, i);
  }

 protected:
  // What a detector implements, each asked through DetectorFrame (its documentation there).
  friend class DetectorFrame;
  virtual void Take(int i, long period, const std::vector<int>& known) = 0;
  virtual bool SeesPass(Rng& draws) = 0;
  virtual bool Senses(int k, bool pass_sees) const = 0;
  virtual bool WholeInView(int i, int k) const = 0;
  virtual void Measure(int i, int k, std::vector<Sighting>& seen) const = 0;
};

inline bool DetectorFrame::SeesPass(Rng& draws) const { return detector_.SeesPass(draws); }
inline bool DetectorFrame::Senses(int k, bool pass_sees) const { return detector_.Senses(k, pass_sees); }
inline bool DetectorFrame::WholeInView(int k) const { return detector_.WholeInView(robot_, k); }
inline void DetectorFrame::Measure(int k, std::vector<Sighting>& seen) const { detector_.Measure(robot_, k, seen); }

}  // namespace formica::physics
