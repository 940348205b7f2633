#pragma once
/// @file
/// The evolution driver: generations of an optimiser evaluated on shared
/// layouts, logged, checkpointed after every generation and resumable, with
/// byte-identical outputs whether or not the run was interrupted.

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "core/engine.h"
#include "core/world_spec.h"
#include "ga/evaluator.h"
#include "ga/failures.h"
#include "ga/optimizer.h"

namespace formica::ga {

/// What `formica evolve` was asked to do.
struct EvolutionOptions {
  std::string world_file;   ///< as given (recorded in outputs)
  std::string optimizer = "ga";
  int generations = 100;
  int evaluations = 8;      ///< layouts per team per generation (shared by all teams)
  OptimizerSettings settings;
  std::string out_dir;
  bool resume = false;
  FailurePolicy failures;            ///< how many failed evaluations a generation may hold
  std::ostream* warnings = nullptr;  ///< where failures within the policy are reported (none if null)
  /// The plug-in libraries loaded ("name hash" each, ';'-separated; empty: none): part of the
  /// checkpoint's identity, so a run is never resumed with a rebuilt or another plug-in.
  std::string plugins;
};

/// One generation's summary, measured before breeding.
struct GenerationRecord {
  int generation = 0;       ///< 1-based
  long evaluations = 0;     ///< evaluations spent so far
  double best = 0, mean = 0, sd = 0;  ///< fitness over teams (sum over the E evaluations)
  int failed = 0;           ///< evaluations that failed (not scored; see ga/failures.h)
  Genome best_genome, mean_genome;
};

/// Told after each generation (e.g. to draw progress).
class EvolutionObserver {
 public:
  virtual ~EvolutionObserver() = default;
  virtual void OnGeneration(const GenerationRecord& record, int generations, double evaluations_per_s,
                            double seconds_left) = 0;
  /// Asked after each OnGeneration: true ends the run there, its checkpoint written, as a
  /// kill would (the run can be resumed); RunEvolution returns that generation's record.
  virtual bool StopRequested() const { return false; }
};

/// The seeds of team `team`'s evaluation `e` in generation `g` (0-based): the
/// layout seed depends on (seed, g, e) only, so every team sees the same layouts.
EvaluationSeeds GenerationSeeds(std::uint64_t seed, int g, int team, int e);

/// Runs (or resumes) an evolution, writing into options.out_dir:
/// generations.csv, best.yaml, mean.yaml, checkpoint (after every generation,
/// atomically) and timing.log. Throws ConfigError (exit code 2) when the folder
/// holds another run, or its checkpoint is corrupt or does not match the options.
/// A generation whose failed evaluations exceed options.failures is not recorded:
/// EvaluationsFailed is thrown (exit code 1) with the last good checkpoint kept.
/// A team's fitness is the sum of its completed evaluations scaled to all E of
/// them (sum * E / completed); a team none of whose evaluations completed has 0.
/// Returns the last generation's record (generation 0 if the run was already complete).
GenerationRecord RunEvolution(const EvolutionOptions& options, const WorldSpec& world, BatchEvaluator& evaluator,
                              EvolutionObserver* observer = nullptr);

/// Reads one data row of generations.csv back into its record (the inverse of
/// how RunEvolution writes it); throws std::runtime_error if the row does not fit.
GenerationRecord ParseGenerationRow(const std::string& line, std::size_t genes);

/// One data row of generations.csv (with its line end), as RunEvolution writes it.
std::string GenerationRow(const GenerationRecord& record, int evaluations);

/// The CSV columns of generations.csv for a controller's parameters.
std::string GenerationsHeader(const std::vector<ParameterSpec>& specs);

}  // namespace formica::ga
