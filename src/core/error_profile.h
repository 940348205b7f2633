#pragma once
/// @file
/// The lab's error profiles (docs/iant-robot.md): an error per axis binned by the distance
/// from the nest centre, kept as counts, sums and sums of squares so that evaluations
/// pool exactly. Both engines keep them (the grid for its injected errors, the physics
/// world for its emergent ones); `app/emergent.h` pools them, `formica calibrate --model
/// distance` fits the lab's lines to them.

#include <string>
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

}  // namespace formica
