#pragma once
/// @file
/// Calibrating the grid's detection error (docs/model.md §3, §8) from what a physics world
/// measured, in the grid's own unit. The grid misses a resource with probability d_e
/// at each search step's look-ahead check, so what d_e governs is how many resources a
/// searching robot finds per search step. The physics robot's camera (or footprint)
/// sees a patch of floor wider than one cell and its detector misses some tags that
/// pass through it, so its per-pass miss rate is no grid d_e; its finds per search step
/// are comparable. The fit finds the d_e at which the grid's robots, running the same
/// genome, find as many resources per search step as the physics robots did.

#include <cstdint>
#include <functional>
#include <vector>

#include "core/engine.h"
#include "core/params.h"
#include "core/world_spec.h"
#include "ga/evaluator.h"

namespace formica::experiments {

/// Resources picked up per search step (the "pickups" and "search_steps" metrics both
/// worlds report), pooled over the evaluations that completed; NaN if they made no
/// search step.
double FindsPerSearchStep(const std::vector<EvaluationResult>& results);

struct DetectionFit {
  double miss_rate = 0;  ///< the fitted d_e, in [0, 0.999]
  double target = 0;     ///< finds per search step to reproduce
  double achieved = 0;   ///< the grid's finds per search step at miss_rate
  double at_zero = 0;    ///< the grid's finds per search step with perfect detection
  /// The target lies outside what d_e in [0, 0.999] can give: at or above at_zero (the
  /// physics robots find as many per step as a grid robot that misses nothing, or
  /// more), or below the grid's at 0.999. miss_rate is then that end.
  bool at_bound = false;
  long evaluations = 0;  ///< grid evaluations run
};

/// The grid's d_e at which its finds per search step equal `target`, by bisection over
/// [0, 0.999] to within `tolerance`. Every trial runs `genome` on `replicates` grid
/// evaluations with the same seeds (SeedsForReplicate(seed, i)), so the trials differ
/// only in d_e. `grid_at(d)` is the grid world with detection_miss_rate d (and whatever
/// else was calibrated already, e.g. σ); loaded from a file with overrides, it can be
/// sent to MPI ranks.
DetectionFit FitDetectionMissRate(const std::function<WorldSpec(double)>& grid_at, const Genome& genome,
                                  double target, int replicates, std::uint64_t seed, ga::BatchEvaluator& evaluator,
                                  double tolerance = 1e-4);

}  // namespace formica::experiments
