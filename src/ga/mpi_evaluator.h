#pragma once
/// @file
/// Batch evaluation across processes with MPI (OpenMPI): rank 0 runs the
/// command and hands out tasks one at a time to whichever rank is free
/// (dynamic task farming), evaluating on one thread of its own between
/// messages; results come back keyed by task, so they land in the same slots
/// as a threaded run's and the output is identical for any number of ranks.
///
/// Worlds travel as their description (file and overrides): before anything
/// in a world is evaluated (rank 0's own share included), rank 0 sends every
/// rank that has not seen it the world's file name and overrides; each loads
/// it itself (the same files must be there), checks its hash against rank 0's
/// and answers, and rank 0 waits for every answer, so a rank with other files
/// stops the job before any result exists. If a rank dies, mpirun ends the whole job; a
/// command's checkpoints then resume it (e.g. `formica evolve --mpi --resume`).

#include <cstdint>
#include <string>
#include <vector>

#include "core/registry.h"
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
  explicit MpiEvaluator(const MpiSession& session);
  /// Tells every worker to stop.
  ~MpiEvaluator() override;
  MpiEvaluator(const MpiEvaluator&) = delete;
  MpiEvaluator& operator=(const MpiEvaluator&) = delete;

  /// Runs every task on the workers and on rank 0 itself; element i of the
  /// result belongs to tasks[i]. `world` must have been loaded from a file
  /// (LoadWorldFile), so that the workers can load it too. Throws ConfigError
  /// (exit 2) naming the rank if a worker could not load the world or holds
  /// other files for it (before evaluating anything), std::runtime_error naming the rank if a worker's
  /// evaluation threw (in both cases after every outstanding task came back).
  std::vector<EvaluationResult> EvaluateAll(const WorldSpec& world, const std::vector<Genome>& genomes,
                                            const std::vector<EvaluationTask>& tasks) override;
  /// Evaluations run at once: one per rank.
  int parallelism() const override { return size_; }

 private:
  /// Sends `world` to every worker that has not confirmed it and waits for
  /// each one's answer; throws ConfigError naming the first rank that refused.
  void ShareWorld(const WorldSpec& world);

  int size_;
  bool local_;  ///< rank 0 evaluates too (needs funnelled threads)
  std::vector<std::vector<std::uint64_t>> known_;  ///< per rank: the worlds (hashes) it has confirmed
};

/// A worker's life (ranks >= 1): load the worlds rank 0 describes, evaluate
/// the tasks it sends, until it says stop. `plugin_error` is why this rank could
/// not load the command's plug-ins ("" if it could): such a rank refuses every
/// world with it, so rank 0 ends the job naming the rank, as for a world it
/// cannot load.
void RunMpiWorker(const Registry& registry, const std::string& plugin_error = "");

/// A world as it travels: enough to load it again.
struct WorldRef {
  std::uint64_t hash = 0;
  std::string file;
  std::vector<ConfigOverride> overrides;
};

/// The wire form of worlds, tasks and results (exposed for tests): bit-exact,
/// so what is read back equals what was written.
std::vector<char> EncodeWorld(const WorldSpec& world);
WorldRef DecodeWorld(const std::vector<char>& bytes);
std::vector<char> EncodeTask(std::uint64_t id, std::uint64_t world, const Genome& genome,
                             const EvaluationSeeds& seeds);
void DecodeTask(const std::vector<char>& bytes, std::uint64_t& id, std::uint64_t& world, Genome& genome,
                EvaluationSeeds& seeds);
std::vector<char> EncodeResult(std::uint64_t id, const EvaluationResult& result);
EvaluationResult DecodeResult(const std::vector<char>& bytes, std::uint64_t& id);

}  // namespace formica::ga
