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

/// One bin of a measured error profile (app/emergent.h PooledProfile): events at distances
/// [from_m, to_m) from the nest, their number and mean distance, and the error's sd per
/// axis (NaN where not measured).
struct ProfileBin {
  double from_m = 0, to_m = 0, n = 0, mean_d_m = 0;
  double sd_m[2] = {0, 0};
};

/// The lab's line (sd = slope · d + intercept per axis, docs/iant-robot.md) fitted to a
/// measured profile, for a grid of cell `cell_m` whose nest lies `fence_m` from the
/// nearest side of its arena.
struct DistanceFit {
  DistanceError model;         ///< slope >= 0 per axis (a line that falls is fitted flat)
  int bins_used[2] = {0, 0};   ///< per axis
  double events_used[2] = {0, 0};
  std::string bins_text[2];    ///< which bins, e.g. "1-2, 2-3, 3-4 m"
};

/// Fits the lab's line per axis by weighted least squares of each bin's sd on its events'
/// mean distance, the weights n / sd² (an sd measured from n events has variance about
/// sd² / 2n). Each bin's variance is first corrected for the grid's rounding to cells
/// (Sheppard: − cell² / 12) and for the spread of distances within the bin (− slope² ·
/// width² / 12, with the slope of the previous of five rounds). A bin takes part if it
/// holds at least `min_events`, its sd less the rounding is at least one cell (below it
/// the grid rounds the error away, and the hinge max(·, 0) bends the bin's sd off the
/// line), and its far edge plus twice its sd lies within `fence_m` (beyond, the fence
/// cuts the errors short). Throws std::runtime_error naming the profile if fewer than two
/// bins take part on an axis.
DistanceFit FitDistanceError(const std::vector<ProfileBin>& bins, double cell_m, double fence_m,
                             const std::string& name, double min_events = 30);

}  // namespace formica::experiments
