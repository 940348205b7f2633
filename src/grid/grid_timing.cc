// The grid's clock: the `grid:` section of a world file (docs/model.md rule 2.15).
#include "grid/grid_timing.h"

#include <cmath>
#include <optional>
#include <string>

#include "core/diagnostics.h"
#include "core/schema.h"

namespace formica::grid {

namespace {

const Schema<GridTiming>& GridTimingSchema() {
  static const Schema<GridTiming> schema = [] {
    Schema<GridTiming> s;
    s.Number("grid.tick_s", &GridTiming::tick_s, "s", Interval::Closed(1e-3, 3600),
             "length of a tick: one travel or return move of one cell (or a diagonal); the evaluation must be whole "
             "ticks; the genome's per-tick pheromone decay stays per tick of 1800/6750 s, as in the physics world");
    s.Integer("grid.search_step_ticks", &GridTiming::search_step_ticks, "ticks", 1, 1000000,
              "ticks from one search step (one cell) to the next; turns come every third step");
    s.Integer("grid.count_ticks", &GridTiming::count_ticks, "ticks", 0, 1000000,
              "ticks a robot spends where it found a resource before its return's first move (the iAnt's neighbour "
              "sweep); the count itself is made at the find");
    return s;
  }();
  return schema;
}

}  // namespace

std::vector<KeyDoc> GridTimingKeys() { return GridTimingSchema().Docs(); }

GridTiming ReadGridTiming(const WorldSpec& world, const ConfigNode& root) {
  GridTiming t;
  Diagnostics problems;
  GridTimingSchema().Read(root, t, problems);
  const std::optional<ConfigNode> tick_key = Schema<GridTiming>::At(root, "grid.tick_s");
  problems.ThrowIfAny();
  // The evaluation in whole ticks of the clock. evaluation.ticks counts the study's ticks,
  // which a clock of its own would not run.
  const std::string clock = tick_key ? "grid.tick_s = " + FormatDouble(t.tick_s) + " s" : std::string("1800/6750 s");
  if (tick_key && world.duration_key == "evaluation.ticks" && t.tick_s != kTickSeconds) {
    problems.Add(world.duration_location, world.duration_key,
                 "evaluation.ticks counts the study's ticks of 1800/6750 s, not those of " + clock +
                     " (" + tick_key->Location() + "): give evaluation.duration_s");
  } else {
    const double ticks = world.duration_s / t.tick_s;
    if (std::fabs(ticks - std::round(ticks)) > 1e-6) {
      problems.Add(world.duration_location, world.duration_key,
                   "the grid runs whole ticks of " + clock + "; " + FormatDouble(world.duration_s) + " s is " +
                       FormatDouble(ticks) + " ticks");
    } else if (std::round(ticks) < 1) {
      problems.Add(world.duration_location, world.duration_key,
                   "the grid runs at least one tick of " + clock + "; " + FormatDouble(world.duration_s) + " s is " +
                       FormatDouble(ticks) + " ticks");
    } else if (const double most = std::round(kMaxDurationS / kTickSeconds); std::round(ticks) > most) {
      // No more ticks than evaluation.ticks allows (a fine clock over a long run would take
      // minutes an evaluation, or hours).
      problems.Add(tick_key ? tick_key->Location() : world.duration_location, tick_key ? "grid.tick_s" : world.duration_key,
                   "the grid runs at most " + FormatDouble(most) + " ticks an evaluation; " + FormatDouble(world.duration_s) +
                       " s of " + clock + " is " + FormatDouble(ticks) + " ticks");
    }
  }
  problems.ThrowIfAny();
  return t;
}

}  // namespace formica::grid
