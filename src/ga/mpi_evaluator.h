#pragma once
/// @file
/// Batch evaluation across processes with MPI (OpenMPI): rank 0 hands out
/// tasks one at a time to whichever rank is free (dynamic task farming) and
/// evaluates on one thread of its own between messages; results come back
/// keyed by task, so they land in the same slots as a threaded run's and the
/// run is identical for any number of ranks.
///
/// Every rank loads the world itself (from the same files and overrides) and
/// they check at start-up that they all hold the same world (its hash). If a
/// rank dies, mpirun ends the whole job; the evolution's checkpoint then
/// resumes it (`formica evolve --mpi --resume`).

#include <cstdint>
#include <vector>

#include "ga/evaluator.h"

namespace formica::ga {

/// MPI for the life of this object: initialised (threads funnelled: only the
/// thread that made it calls MPI) and finalised. One per process.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Every rank's `value`, in rank order, on every rank (collective).
  std::vector<std::uint64_t> AllGather(std::uint64_t value) const;
  /// Ends every rank of the job now with exit code `code` (does not return).
  [[noreturn]] void Abort(int code) const;

 private:
  int rank_ = 0, size_ = 1;
  bool threads_ok_ = false;
  friend class MpiEvaluator;
};

/// The evaluator on rank 0. Ranks >= 1 run RunMpiWorker meanwhile.
class MpiEvaluator final : public BatchEvaluator {
 public:
  /// `world_hash`: the world every worker holds (EvaluateAll refuses another).
  MpiEvaluator(const MpiSession& session, std::uint64_t world_hash);
  /// Tells every worker to stop.
  ~MpiEvaluator() override;
  MpiEvaluator(const MpiEvaluator&) = delete;
  MpiEvaluator& operator=(const MpiEvaluator&) = delete;

  /// Runs every task on the workers and on rank 0 itself; element i of the
  /// result belongs to tasks[i]. Throws std::runtime_error naming the rank if a
  /// worker's evaluation threw (after every outstanding task has come back).
  std::vector<EvaluationResult> EvaluateAll(const WorldSpec& world, const std::vector<Genome>& genomes,
                                            const std::vector<EvaluationTask>& tasks) override;
  /// Evaluations run at once: one per rank.
  int parallelism() const override { return size_; }

 private:
  int size_;
  bool local_;  ///< rank 0 evaluates too (needs funnelled threads)
  std::uint64_t world_hash_;
};

/// A worker's life (ranks >= 1): evaluate the tasks rank 0 sends in `world`
/// until it says stop.
void RunMpiWorker(const WorldSpec& world);

/// The wire form of tasks and results (exposed for tests): bit-exact, so a
/// result read back equals the one written.
std::vector<char> EncodeTask(std::uint64_t id, const Genome& genome, const EvaluationSeeds& seeds);
void DecodeTask(const std::vector<char>& bytes, std::uint64_t& id, Genome& genome, EvaluationSeeds& seeds);
std::vector<char> EncodeResult(std::uint64_t id, const EvaluationResult& result);
EvaluationResult DecodeResult(const std::vector<char>& bytes, std::uint64_t& id);

}  // namespace formica::ga
