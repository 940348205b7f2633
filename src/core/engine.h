#pragma once
/// @file
/// The Evaluation contract: world + genome + seeds -> result.

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/plugin.h"
#include "core/trace.h"
#include "core/world_spec.h"

namespace formica {

/// The seeds of one evaluation. The layout seed alone decides the layout, so
/// teams that share it see the same resources; the behaviour seed decides every
/// other draw (controllers, motion, sensor noise).
struct EvaluationSeeds {
  std::uint64_t layout = 0;
  std::uint64_t behaviour = 0;
  friend bool operator==(const EvaluationSeeds&, const EvaluationSeeds&) = default;
};

/// Seeds of replicate `i` of a batch run with master seed `seed`.
EvaluationSeeds SeedsForReplicate(std::uint64_t seed, std::uint64_t replicate);

/// One evaluation's metrics, kept compact: the names are shared by every result (of this
/// thread's evaluations) that reports the same names in the same order, so a batch holds one
/// copy of them (about 3 KB for the grid's 114) and each result only its values (8 bytes
/// each), where a `Metrics` would hold every name again. Reads like a `Metrics`.
class ResultMetrics {
 public:
  /// One metric as read: references into the list, valid while it is not changed.
  struct Ref {
    const std::string& name;
    const double& value;
    operator Metric() const { return {name, value}; }  // NOLINT: reads as a Metric
  };
  class const_iterator {
   public:
    const_iterator(const ResultMetrics* m, std::size_t i) : m_(m), i_(i) {}
    Ref operator*() const { return (*m_)[i_]; }
    const_iterator& operator++() {
      ++i_;
      return *this;
    }
    bool operator!=(const const_iterator& o) const { return i_ != o.i_; }
    bool operator==(const const_iterator& o) const { return i_ == o.i_; }

   private:
    const ResultMetrics* m_;
    std::size_t i_;
  };

  ResultMetrics() = default;
  /// What an engine made (names shared with the last list of the same names made on this thread).
  ResultMetrics(const Metrics& metrics);  // NOLINT: implicit, as `res.metrics = list`
  ResultMetrics(std::initializer_list<Metric> metrics) : ResultMetrics(Metrics(metrics)) {}

  std::size_t size() const { return values_.size(); }
  bool empty() const { return values_.empty(); }
  Ref operator[](std::size_t i) const { return {(*names_)[i], values_[i]}; }
  const_iterator begin() const { return {this, 0}; }
  const_iterator end() const { return {this, size()}; }
  /// The value of the metric named `name`, or nullptr.
  const double* Find(const std::string& name) const;
  /// Appends one (its names copied first if they are shared).
  void push_back(const Metric& m);
  /// The list as a `Metrics` (a copy).
  Metrics ToMetrics() const;
  /// Which shared list of names it has (equal for lists that share theirs).
  const void* names_id() const { return names_.get(); }

 private:
  std::shared_ptr<const std::vector<std::string>> names_;
  std::vector<double> values_;
};

/// The outcome of one evaluation.
struct EvaluationResult {
  int collected = 0;     ///< resources delivered to the nest
  bool ok = true;        ///< false if the evaluation failed (e.g. a physics blow-up)
  std::string failure;   ///< why it failed
  ResultMetrics metrics;  ///< per-evaluation figures, in a fixed order for a given world

  /// The value of a named metric; throws std::out_of_range if absent.
  double metric(const std::string& name) const;
  /// The value of a named metric, or nullptr where this evaluation has none.
  const double* FindMetric(const std::string& name) const;
};

/// A batch's metric names, each once, in the order they first appear (completed
/// evaluations first: a failed one may report fewer, or none).
std::vector<std::string> MetricNames(const std::vector<EvaluationResult>& results);

/// Data an engine derives from a world once, at load: immutable, shared by
/// every evaluation of that world (e.g. the grid's move tables).
class EngineData {
 public:
  virtual ~EngineData() = default;
};

/// Told, on the thread running an evaluation, how many simulated seconds it has
/// covered so far (for showing progress; it must not touch the evaluation).
using ProgressFn = std::function<void(double simulated_s)>;

/// A simulation engine ("grid", later "physics").
class Engine {
 public:
  virtual ~Engine() = default;
  virtual std::string id() const = 0;
  virtual std::string description() const = 0;
  /// Engine-specific checks of a loaded world; returns the problems found.
  virtual std::vector<ConfigError> Validate(const WorldSpec& world) const = 0;
  /// Top-level sections of a world file that this engine reads itself (e.g. the
  /// physics engine's `physics`, `robot`, `sensing`); other engines refuse them.
  virtual std::vector<std::string> WorldSections() const { return {}; }
  /// The keys of those sections, for `formica plugins`.
  virtual std::vector<KeyDoc> keys() const { return {}; }
  /// Derives the engine's data for a validated world (nullptr if it needs none),
  /// reading its own sections from `root`. Throws ConfigError(s) for bad input.
  virtual std::shared_ptr<const EngineData> Prepare(const WorldSpec& world,
                                                    const ConfigNode& root) const {
    (void)world;
    (void)root;
    return nullptr;
  }
  /// Runs one evaluation. Thread-safe: it touches no shared mutable state.
  virtual EvaluationResult Evaluate(const WorldSpec& world, const Genome& genome,
                                    const EvaluationSeeds& seeds) const = 0;
  /// Evaluate, telling `progress` every few simulated seconds how far it has got;
  /// the result is the same. The default tells nothing: engines whose evaluations
  /// take seconds or more override it.
  virtual EvaluationResult EvaluateWithProgress(const WorldSpec& world, const Genome& genome,
                                                const EvaluationSeeds& seeds, const ProgressFn& progress) const {
    (void)progress;
    return Evaluate(world, genome, seeds);
  }
  /// True if the engine writes traces (EvaluateTraced).
  virtual bool Traces() const { return false; }
  /// Evaluate, recording the run into `trace` (core/trace.h); the result is Evaluate's,
  /// bit for bit. Engines that write no traces (Traces() false) throw ConfigError.
  virtual EvaluationResult EvaluateTraced(const WorldSpec& world, const Genome& genome, const EvaluationSeeds& seeds,
                                          TraceLog& trace) const;
};

/// Runs one evaluation of `genome` in `world` as Evaluate does, recording it into `trace`.
EvaluationResult EvaluateTraced(const WorldSpec& world, const Genome& genome, const EvaluationSeeds& seeds,
                                TraceLog& trace);

/// Runs one evaluation of `genome` in `world` (validates the genome first),
/// telling `progress` (if given) how far it has got.
EvaluationResult Evaluate(const WorldSpec& world, const Genome& genome,
                          const EvaluationSeeds& seeds, const ProgressFn& progress = {});

}  // namespace formica
