#pragma once
/// @file
/// The genetic algorithm of the 2013 study (docs/model.md §4).

#include <vector>

#include "core/random.h"
#include "ga/optimizer.h"

namespace formica::ga {

/// Fully generational, no elitism, no clamping. Each child: two independent
/// binary tournaments pick its parents (two distinct random teams; the larger
/// fitness wins, a tie goes to the second drawn; both parents may be the same
/// team); each gene comes from parent 2 with chance crossover_rate, else parent
/// 1; then with chance mutation_rate it gets v += N(0, mutation_sd·|v|).
/// The tournament rule: the larger fitness wins; a tie goes to the second drawn.
inline std::size_t TournamentWinner(std::size_t first, std::size_t second, const std::vector<double>& fitness) {
  return fitness[first] > fitness[second] ? first : second;
}

class StudyGa final : public Optimizer {
 public:
  StudyGa(const std::vector<ParameterSpec>& specs, const OptimizerSettings& settings);

  std::string id() const override { return "ga"; }
  const std::vector<Genome>& population() const override { return population_; }
  void Tell(const std::vector<double>& fitness) override;
  std::string SaveState() const override;
  void LoadState(const std::string& state) override;

  /// One binary tournament over `fitness`: draws two distinct teams, returns the winner.
  std::size_t Tournament(const std::vector<double>& fitness);
  /// Crossover of two parents then mutation (exposed for tests).
  Genome Breed(const Genome& parent1, const Genome& parent2);

 private:
  std::vector<ParameterSpec> specs_;
  OptimizerSettings settings_;
  Rng rng_;
  std::vector<Genome> population_;
};

}  // namespace formica::ga
