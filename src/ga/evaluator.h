#pragma once
/// @file
/// Batch evaluation: many (genome, seeds) tasks, results keyed by task so the
/// order in which workers finish never matters. Threads now; MPI plugs in here.

#include <vector>

#include "core/engine.h"

namespace formica::ga {

/// One evaluation to run: which genome, with which seeds.
struct EvaluationTask {
  std::size_t genome = 0;
  EvaluationSeeds seeds;
};

/// Told how a batch is getting on, from the threads that evaluate it: it must be
/// thread-safe, and it never changes a result.
class BatchProgress {
 public:
  virtual ~BatchProgress() = default;
  /// A batch of `tasks` evaluations starts.
  virtual void Started(std::size_t tasks) = 0;
  /// Task `task` has covered `simulated_s` seconds (engines with long evaluations only).
  virtual void Advanced(std::size_t task, double simulated_s) = 0;
  /// Task `task` is done.
  virtual void Finished(std::size_t task) = 0;
};

class BatchEvaluator {
 public:
  virtual ~BatchEvaluator() = default;
  /// Runs every task; element i of the result belongs to tasks[i].
  virtual std::vector<EvaluationResult> EvaluateAll(const WorldSpec& world, const std::vector<Genome>& genomes,
                                                    const std::vector<EvaluationTask>& tasks) = 0;
  /// Number of evaluations run at once.
  virtual int parallelism() const = 0;
};

/// Evaluates on a pool of threads that take tasks from a shared counter.
class ThreadEvaluator final : public BatchEvaluator {
 public:
  /// `threads` = 0 uses every core.
  explicit ThreadEvaluator(int threads);
  std::vector<EvaluationResult> EvaluateAll(const WorldSpec& world, const std::vector<Genome>& genomes,
                                            const std::vector<EvaluationTask>& tasks) override;
  int parallelism() const override { return threads_; }
  /// Reports every later batch's progress to `progress` (nullptr: none); it must
  /// outlive those batches.
  void set_progress(BatchProgress* progress) { progress_ = progress; }

 private:
  int threads_;
  BatchProgress* progress_ = nullptr;
};

}  // namespace formica::ga
