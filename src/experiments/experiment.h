#pragma once
/// @file
/// Experiments of the study (docs/model.md §5): conditions (error worlds), GA replicates
/// per condition, re-evaluation of the evolved genomes, parameter swapping.

#include <cstdint>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/engine.h"
#include "core/registry.h"
#include "core/world_spec.h"
#include "ga/optimizer.h"

namespace formica::experiments {

/// One condition: a world (the experiment's base world with overrides).
struct Condition {
  std::string name;
  std::vector<ConfigOverride> sets;  ///< world overrides, e.g. errors.detection_miss_rate=0.4
  WorldSpec world;                   ///< the loaded, validated world of this condition
};

/// A loaded experiment file.
struct ExperimentSpec {
  std::string file;
  std::string name;
  std::string world_file;  ///< resolved relative to the experiment file
  std::uint64_t seed = 1;
  int replicates = 10;
  std::string optimizer = "ga";
  int generations = 100;
  int evaluations = 8;
  ga::OptimizerSettings settings;  ///< population and GA rates (seed set per replicate)
  int validation_layouts = 100;    ///< fresh layouts each replicate's genome is re-evaluated on
  int swap_layouts = 100;          ///< layouts of the swap test
  std::string baseline;            ///< the error-free condition whose genome is swapped
  std::vector<std::string> swap_worlds;  ///< conditions the swap is run in
  std::vector<std::string> curves;       ///< conditions whose F(c) curves are drawn
  std::vector<Condition> conditions;

  const Condition& condition(const std::string& name) const;
};

/// The keys of an experiment file, as the reader declares them (docs/world-keys.md).
std::vector<KeyDoc> ExperimentFileKeys();

/// Loads and validates an experiment file; `quick` applies its `quick:` budget.
/// Throws ConfigError / ConfigErrors naming file, line and field.
ExperimentSpec LoadExperiment(const std::string& path, bool quick, const Registry& registry);

/// The seed of replicate `r` of a condition: depends on the condition's name,
/// not its position, so adding conditions changes no other result.
std::uint64_t ReplicateSeed(const ExperimentSpec& spec, const std::string& condition, int r);

/// The seeds of validation layout `i` (shared by every condition and replicate).
EvaluationSeeds ValidationSeeds(const ExperimentSpec& spec, int i);
/// The seeds of swap layout `i` (the same for both genomes of a swap).
EvaluationSeeds SwapSeeds(const ExperimentSpec& spec, int i);

}  // namespace formica::experiments
