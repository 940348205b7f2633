#pragma once
/// @file
/// Runs an experiment: every condition's GA replicates (resumable), then the
/// re-evaluation of the evolved genomes, the evolved parameters, the parameter
/// swap (the study's, one genome each, with t-tests; and over all replicates),
/// CSV tables, figures and a report.

#include <ostream>
#include <string>

#include "experiments/experiment.h"
#include "ga/evaluator.h"
#include "ga/failures.h"

namespace formica::experiments {

struct RunOptions {
  std::string out;
  int threads = 0;
  ga::BatchEvaluator* evaluator = nullptr;  ///< where evaluations run (e.g. MPI); nullptr: `threads` threads
  bool resume = false;
  std::string plot_script;  ///< path of scripts/plot_experiment.py ("" = no figures)
  ga::FailurePolicy failures;  ///< for every batch: each GA generation, each re-evaluation
  std::string plugins;         ///< the plug-ins loaded (ga::EvolutionOptions::plugins)
};

/// Runs (or resumes) the experiment into options.out; progress lines go to `log`.
/// Throws ConfigError (exit 2) if the folder holds another experiment, and
/// ga::EvaluationsFailed (exit 1) when a batch fails beyond options.failures
/// (failed evaluations are never scored: left out of every mean and test).
void RunExperiment(const ExperimentSpec& spec, const RunOptions& options, std::ostream& log);

}  // namespace formica::experiments
