// Passes through the view, the injected miss and the detector's answer (see tag_sensing.h).
#include "physics/sensors/tag_sensing.h"

#include <algorithm>

#include "physics/metrics.h"
#include "physics/physics_world.h"
#include "physics/sensors/footprint.h"
#include "physics/physics_keys.h"

namespace formica::physics {

TagSensing::TagSensing(const WorldSpec& world, const PhysicsWorld& physics, const FootprintGeometry& view,
                       ResourceDetector& detector, std::uint64_t behaviour_seed, int robots, PhysicsMetrics& metrics)
    : world_(world), physics_(physics), view_(view), detector_(detector), metrics_(metrics), in_view_(static_cast<std::size_t>(robots)) {
  for (std::size_t i = 0; i < static_cast<std::size_t>(robots); ++i) {
    rng_.emplace_back(DeriveSeed(behaviour_seed, StreamTag::kDetector, i));
  }
}

std::vector<Sighting> TagSensing::Sightings(int i, long period, Wanted wanted) {
  if (!detector_.FrameDue(period)) return {};
  std::vector<InView>& in_view = in_view_[static_cast<std::size_t>(i)];
  const std::vector<PhysicsTag>& tags = physics_.tags();
  const std::vector<int> footprint = view_.TagsInFootprint(i);
  // A search for new tags passes over those read before (the lab's server answers "old")
  // as if they were not there: their passes are kept (and draw what any pass draws) but
  // are neither counted nor reported, and the detector need not decode them; nor, in any
  // pass, a tag it has already sensed in it (a pass is detected once).
  auto find = [&in_view](int k) {
    return std::find_if(in_view.begin(), in_view.end(), [k](const InView& e) { return e.tag == k; });
  };
  known_.clear();
  for (int k : footprint) {
    const auto it = find(k);
    const bool ignored = it != in_view.end() ? it->ignored : wanted == Wanted::kUnread && tags[static_cast<std::size_t>(k)].read;
    if (ignored || (it != in_view.end() && it->detected)) known_.push_back(k);
  }
  const DetectorFrame frame = detector_.TakeFrame(i, period, known_);

  // Passes through the view by geometry. Per pass, a detector that decides per pass draws
  // its own miss (sensing.footprint.miss_rate: part of the measured detection miss rate)
  // and either detector the injected one (errors.detection_miss_rate, on top).
  const double injected = world_.errors.detection_miss_rate;
  std::vector<InView> now;
  std::vector<Sighting> seen;
  Rng& draws = rng_[static_cast<std::size_t>(i)];
  for (int k : footprint) {
    const auto it = find(k);
    InView e{k, true, false};
    bool pass_sees = false;
    if (it != in_view.end()) {
      e = *it;  // still the same pass through the view
      pass_sees = e.detected;
    } else {
      e.ignored = wanted == Wanted::kUnread && tags[static_cast<std::size_t>(k)].read;
      if (!e.ignored) ++metrics_.tag_passes;
      pass_sees = frame.SeesPass(draws);
      e.keep = !(injected > 0) || draws.Uniform() >= injected;
    }
    if (e.ignored) {
      now.push_back(e);
      continue;
    }
    if (!e.whole && frame.WholeInView(k)) {
      e.whole = true;
      ++metrics_.tag_passes_whole;
    }
    const bool sensed = frame.Senses(k, pass_sees);
    if (sensed && !e.detected) {
      e.detected = true;
      if (e.keep) ++metrics_.tag_detections;  // passes reported to the controller (detector and injected miss)
    }
    if (e.whole && e.detected && !e.counted_whole) {
      e.counted_whole = true;
      ++metrics_.tag_detections_whole;
    }
    now.push_back(e);
    if (!e.keep || !sensed) continue;
    frame.Measure(k, seen);
  }
  in_view = std::move(now);
  return seen;
}

void DeclareDetectorKeys(PhysicsSchema& s) {
  s.Choice("sensing.detector", &PhysicsSpec::detector, {{"footprint", Detector::kFootprint}, {"camera", Detector::kCamera}},
           "footprint: a tag whose centre lies in the camera's ground footprint is seen; camera: the rendered image goes "
           "through the tag detector and only a decoded tag is seen");
}

}  // namespace formica::physics
