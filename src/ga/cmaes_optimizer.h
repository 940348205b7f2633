#pragma once
/// @file
/// CMA-ES (pagmo2's implementation of Hansen's 2006 "classic" CMA-ES) behind the
/// ask/tell optimiser interface, so it runs on formica's own parallel,
/// deterministic evaluator and checkpoints like the GA.

#include <memory>
#include <vector>

#include "ga/optimizer.h"

namespace formica::ga {

/// Searches each gene in [0, upper], where upper is the initial distribution's
/// upper bound (uniform) or its 0.99 quantile (exponential); samples outside are
/// clipped onto the box (pagmo's force_bounds). The first population is drawn
/// from the initial distributions, as for the GA; CMA-ES starts from its best.
/// pagmo's cmaes evaluates inside evolve(), one individual after another; to
/// evaluate a generation in parallel, each generation's samples are first drawn
/// on a copy of the algorithm (same random state, so the same samples), then
/// evaluated by formica, then replayed into the real algorithm with their fitness.
class CmaesOptimizer final : public Optimizer {
 public:
  CmaesOptimizer(const std::vector<ParameterSpec>& specs, const OptimizerSettings& settings);
  ~CmaesOptimizer() override;

  std::string id() const override { return "cmaes"; }
  const std::vector<Genome>& population() const override { return population_; }
  void Tell(const std::vector<double>& fitness) override;
  std::string SaveState() const override;
  void LoadState(const std::string& state) override;

  /// The search box's upper bounds, per gene.
  const std::vector<double>& upper() const { return upper_; }

 private:
  struct Impl;
  std::vector<ParameterSpec> specs_;
  OptimizerSettings settings_;
  std::vector<double> upper_;
  std::vector<Genome> population_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace formica::ga
