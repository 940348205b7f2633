#pragma once
/// @file
/// The optimiser interface (ask/tell): an optimiser proposes a population of
/// genomes, is told their fitness, and proposes the next. Every optimiser spends
/// the same budget per generation (population x evaluations), so runs can be
/// compared by evaluations spent. The state is text, for checkpoints.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/params.h"

namespace formica::ga {

/// Settings shared by the optimisers; defaults are the study's.
struct OptimizerSettings {
  int population = 100;
  std::uint64_t seed = 1;
  // The study's GA.
  double crossover_rate = 0.10;  ///< chance a gene comes from parent 2
  double mutation_rate = 0.10;   ///< chance a gene is mutated
  double mutation_sd = 0.05;     ///< mutation sd, relative to |v|
  // CMA-ES.
  double cmaes_sigma0 = 0.3;  ///< initial step, as a fraction of each gene's search range
  /// The GA: genomes that take the first places of the first population, in order (at
  /// most `population`; the other places are drawn from the initial distributions, and
  /// every place's draws are made as without them, so the rest are those of an unseeded run).
  std::vector<Genome> initial;
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  /// "ga" or "cmaes".
  virtual std::string id() const = 0;
  /// The genomes to evaluate this generation.
  virtual const std::vector<Genome>& population() const = 0;
  /// Takes the fitness of each genome of population() (higher is better) and
  /// prepares the next population.
  virtual void Tell(const std::vector<double>& fitness) = 0;
  /// The complete state (population, random streams, internals) as text.
  virtual std::string SaveState() const = 0;
  /// Restores a state written by SaveState of an optimiser made with the same
  /// settings; throws std::runtime_error if it does not fit.
  virtual void LoadState(const std::string& state) = 0;
};

/// Known optimiser ids, for messages.
std::vector<std::string> OptimizerIds();

/// Makes an optimiser whose first population is drawn from the parameters'
/// initial distributions. Throws std::invalid_argument for an unknown id.
std::unique_ptr<Optimizer> MakeOptimizer(const std::string& id, const std::vector<ParameterSpec>& specs,
                                         const OptimizerSettings& settings);

}  // namespace formica::ga
