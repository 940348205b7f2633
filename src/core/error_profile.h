#pragma once
/// @file
/// The lab's error profiles (docs/iant-robot.md): an error per axis binned by the distance
/// from the nest centre, kept as counts, sums and sums of squares so that evaluations
/// pool exactly. Both engines keep them (the grid for its injected errors, the physics
/// world for its emergent ones); `app/emergent.h` pools them, `formica calibrate --model
/// distance` fits the lab's lines to them. Besides the lab's two, both keep the errors of
/// going back to a delivered find (docs/iant-world.md, "The lab's error profiles"): the
/// return error (a trip to one's own find) and the recruit error (to another robot's), for
/// which FindPlaces keeps where each delivered find truly was.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/geometry.h"
#include "core/plugin.h"

namespace formica {

/// Width of the profiles' bins of distance from the nest centre, m: bin k is [k, k + 1) m.
inline constexpr double kProfileBinM = 1.0;
/// Bins that cover every point of an arena of side `size_m` from a nest at `nest_W`.
int ProfileBins(double size_m, const Vec2& nest_W);

/// An error (estimate minus truth, per axis) in bins of kProfileBinM of a distance from
/// the nest centre.
struct ErrorProfile {
  struct Bin {
    long n = 0;
    double sum_x = 0, sum_y = 0, sq_x = 0, sq_y = 0;
    double sum_d = 0;  ///< of the events' distances (their mean distance, for fitting lines)
  };
  std::vector<Bin> bins;
  /// Adds one error at `distance_m` from the nest (beyond the last bin: the last bin).
  void Add(double distance_m, const Vec2& error);
  /// Adds another profile's tallies bin by bin (the same bins).
  void Merge(const ErrorProfile& other);
  /// Appends `<name>_bin<k>_n`, `_sum_x_m`, `_sum_y_m`, `_sq_x_m2`, `_sq_y_m2`, `_sum_d_m`
  /// per bin.
  void Append(const std::string& name, Metrics& out) const;
};

/// Where each delivered find truly was, by the place its robot recorded (NestVisit::found_W_est,
/// which the controller is given and sends robots back to): so that a trip's target can be
/// traced to the find behind it. A place recorded again (the grid's cells) keeps the latest
/// delivery. Recording draws nothing and decides nothing.
class FindPlaces {
 public:
  struct Find {
    Vec2 true_W{0, 0};  ///< where the resource truly was
    int robot = -1;     ///< the robot that delivered it
  };
  /// Records a delivery: the robot's recorded place `est_W`, the find's true place.
  void Record(const Vec2& est_W, const Vec2& true_W, int robot) { finds_[Key(est_W)] = Find{true_W, robot}; }
  /// The latest delivery recorded at exactly `est_W`, or nullptr (a target no delivery
  /// recorded: an edge trip, a controller's own point).
  const Find* At(const Vec2& est_W) const {
    const auto it = finds_.find(Key(est_W));
    return it == finds_.end() ? nullptr : &it->second;
  }

 private:
  static std::pair<double, double> Key(const Vec2& p) { return {p.x(), p.y()}; }
  std::map<std::pair<double, double>, Find> finds_;
};

}  // namespace formica
