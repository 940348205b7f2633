#pragma once
/// @file
/// Grid versus physics (docs/model.md §8): one parameter set evaluated in several worlds on
/// paired layouts and seeds (replicate i uses the same layout seed, hence the same
/// resource cells, in every world: cells in the grid, their centres in metres in the
/// physics world), summarised per world and compared pairwise with the first world.

#include <string>
#include <vector>

#include "core/world_spec.h"

namespace formica::experiments {

/// One world's resources collected per replicate (failed evaluations marked).
struct WorldResults {
  std::string world;
  std::vector<double> collected;
  std::vector<bool> ok;
};

struct WorldSummary {
  std::string world;
  int n = 0, failed = 0;
  double mean = 0, sd = 0, ci95 = 0;  ///< ci95: half-width of the Student-t 95% interval
};

/// A world against the reference (the first world), on the replicates both completed.
struct PairedDifference {
  std::string world, reference;
  int n = 0;
  double mean = 0, sd = 0, ci95 = 0;  ///< of world - reference, per replicate
  double gap = 0;                     ///< mean(world) / mean(reference) - 1 on those pairs
  double t = 0, dof = 0, p = 1;       ///< paired t-test
};

struct Comparison {
  std::vector<WorldSummary> worlds;
  std::vector<PairedDifference> paired;  ///< one per world after the first
};

/// Summaries and paired differences. Throws std::invalid_argument if the worlds'
/// replicate counts differ.
Comparison Compare(const std::vector<WorldResults>& results);

/// Checks that the worlds can be paired: the same arena lattice and nest, and the same
/// resource cells on each of the first `replicates` layout seeds derived from `seed`.
/// Throws ConfigError naming the first world that differs and how.
void CheckPaired(const std::vector<const WorldSpec*>& worlds, std::uint64_t seed, int replicates);

}  // namespace formica::experiments
