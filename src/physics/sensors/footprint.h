#pragma once
/// @file
/// The geometry of a robot's view (docs/model.md §6): the down camera's ground footprint (its
/// four corner rays, from the URDF camera link, the horizontal FOV and the image
/// aspect, meet the floor in a quadrilateral) and the available tags whose centres lie
/// inside it, found through a bucket grid of the tags' places at the start. Both
/// detectors count passes by it; the camera gates its frames on it.

#include <vector>

#include "core/geometry.h"
#include "core/world_spec.h"
#include "physics/physics_spec.h"

namespace formica::physics {

class PhysicsWorld;

class FootprintGeometry {
 public:
  /// Buckets the world's tags by where they lie now (the start).
  FootprintGeometry(const WorldSpec& world, const PhysicsSpec& spec, const PhysicsWorld& physics);
  /// Robot i's camera footprint (4 corners in W; empty if it does not see the floor).
  std::vector<Vec2> Footprint(int i) const;
  /// Tags whose centre lies in robot i's footprint (available ones only), in order.
  std::vector<int> TagsInFootprint(int i) const;
  /// Whether any tag (on the floor, carried, delivered or falling) could reach into
  /// robot i's view.
  bool MayBeInView(int i) const;

 private:
  const WorldSpec& world_;
  const PhysicsSpec& spec_;
  const PhysicsWorld& physics_;
  double bucket_m_ = 0.5;
  int buckets_ = 0;
  std::vector<std::vector<int>> bucket_tags_;
};

}  // namespace formica::physics
