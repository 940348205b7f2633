#pragma once
/// @file
/// The grid's clock: the world's `grid:` section (docs/model.md rule 2.15), read and
/// checked once at load (GridEngine::Prepare).

#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "core/plugin.h"
#include "core/world_spec.h"

namespace formica::grid {

/// The grid's clock (the world's `grid:` section, docs/model.md §2): the length of a
/// tick (one travel move), the ticks between two search steps, and the ticks a robot
/// spends where it found a resource before its return begins (the iAnt's neighbour
/// sweep). The defaults are the study's.
struct GridTiming {
  double tick_s = kTickSeconds;  ///< grid.tick_s
  long search_step_ticks = 4;    ///< grid.search_step_ticks
  long count_ticks = 0;          ///< grid.count_ticks
};

/// The keys of the `grid:` section, for `formica plugins`.
std::vector<KeyDoc> GridTimingKeys();

/// Reads `root`'s `grid:` section (absent: the study's clock) and checks that the
/// evaluation of `world` is whole ticks of it (evaluation.ticks, which counts the study's
/// ticks, is refused beside a clock of its own). Throws ConfigErrors naming file:line.
GridTiming ReadGridTiming(const WorldSpec& world, const ConfigNode& root);

}  // namespace formica::grid
