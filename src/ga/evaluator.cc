#include "ga/evaluator.h"

#include "core/parallel.h"

namespace formica::ga {

ThreadEvaluator::ThreadEvaluator(int threads) : threads_(threads <= 0 ? HardwareThreads() : threads) {}

std::vector<EvaluationResult> ThreadEvaluator::EvaluateAll(const WorldSpec& world, const std::vector<Genome>& genomes,
                                                           const std::vector<EvaluationTask>& tasks) {
  std::vector<EvaluationResult> results(tasks.size());
  if (!progress_) {
    ParallelFor(tasks.size(), threads_, [&](std::size_t i, int) {
      results[i] = Evaluate(world, genomes[tasks[i].genome], tasks[i].seeds);
    });
    return results;
  }
  progress_->Started(tasks.size());
  ParallelFor(tasks.size(), threads_, [&](std::size_t i, int) {
    results[i] = Evaluate(world, genomes[tasks[i].genome], tasks[i].seeds,
                          [&, i](double simulated_s) { progress_->Advanced(i, simulated_s); });
    progress_->Finished(i);
  });
  return results;
}

}  // namespace formica::ga
