#pragma once
/// @file
/// The one policy for failed evaluations (docs/errors.md), used by every command
/// that evaluates (evaluate, evolve, experiment, compare, calibrate):
///  - a failed evaluation (EvaluationResult::ok false) is never scored: it is
///    counted, and left out of every mean, sum and test;
///  - each batch of evaluations (evaluate's replicates, an evolve generation, a
///    compare world, an experiment's re-evaluation, calibrate's physics runs) may
///    hold at most a share `max_failed` of failures (`--max-failed`, default 0);
///    a batch beyond it, or one where every evaluation failed, ends the command
///    with exit code 1 and the first failure's reason.

#include <cstddef>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/engine.h"
#include "ga/evaluator.h"

namespace formica::ga {

/// How many failed evaluations a batch may hold.
struct FailurePolicy {
  double max_failed = 0;  ///< the largest share of a batch that may fail, in [0, 1]
};

/// A batch failed beyond the policy: the command ends with exit code 1.
class EvaluationsFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The failures of one batch.
struct FailureCount {
  int failed = 0;
  int total = 0;
  std::size_t first = 0;  ///< index of the first failure (meaningful when failed > 0)
};

/// Counts the failures in `results`.
FailureCount CountFailures(const std::vector<EvaluationResult>& results);

/// Applies the policy to one batch: throws EvaluationsFailed when more than
/// policy.max_failed of `results` failed, or all of them did. The message names
/// the batch (`what`, e.g. "generation 3"), the count, and the first failure as
/// `label(index)` (e.g. "team 4, evaluation 1"; "evaluation N" without a label)
/// with its reason. Returns the count (failures within the policy are the
/// caller's to report).
FailureCount ApplyFailurePolicy(const std::vector<EvaluationResult>& results, const FailurePolicy& policy,
                                const std::string& what,
                                const std::function<std::string(std::size_t)>& label = {});

/// One line describing a batch's failures within the policy ("" if none failed):
/// "WHAT: N of M evaluations failed (within --max-failed F); first: LABEL: REASON".
std::string DescribeFailures(const std::vector<EvaluationResult>& results, const FailureCount& count,
                             const FailurePolicy& policy, const std::string& what,
                             const std::function<std::string(std::size_t)>& label = {});

/// The one way a batch's failures are handled: ApplyFailurePolicy (beyond the policy:
/// EvaluationsFailed), then, for failures within it, DescribeFailures's line written to
/// `warnings` after `prefix` (nothing where `warnings` is null). Returns the count.
FailureCount PoliceBatch(const std::vector<EvaluationResult>& results, const FailurePolicy& policy,
                         const std::string& what, const std::function<std::string(std::size_t)>& label,
                         std::ostream* warnings, const std::string& prefix = "");

/// An evaluator that applies the policy to every batch it runs (for code that
/// evaluates through a BatchEvaluator without looking at failures itself, e.g.
/// calibrate's fit): each batch is named `what` and a numbered trial.
class PolicedEvaluator final : public BatchEvaluator {
 public:
  PolicedEvaluator(BatchEvaluator& inner, FailurePolicy policy, std::string what, std::ostream* warnings)
      : inner_(inner), policy_(policy), what_(std::move(what)), warnings_(warnings) {}
  std::vector<EvaluationResult> EvaluateAll(const WorldSpec& world, const std::vector<Genome>& genomes,
                                            const std::vector<EvaluationTask>& tasks) override;
  int parallelism() const override { return inner_.parallelism(); }

 private:
  BatchEvaluator& inner_;
  FailurePolicy policy_;
  std::string what_;
  std::ostream* warnings_;
  int batches_ = 0;
};

}  // namespace formica::ga
