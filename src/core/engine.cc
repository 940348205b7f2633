#include "core/engine.h"

#include <algorithm>
#include <locale>
#include <stdexcept>

#include "core/io.h"
#include "core/registry.h"

namespace formica {

EvaluationSeeds SeedsForReplicate(std::uint64_t seed, std::uint64_t replicate) {
  const std::uint64_t r = DeriveSeed(seed, replicate);
  return EvaluationSeeds{DeriveSeed(r, StreamTag::kLayout), DeriveSeed(r, StreamTag::kBehaviour)};
}

ResultMetrics::ResultMetrics(const Metrics& metrics) {
  // The last names made on this thread: an engine reports the same names in the same order
  // evaluation after evaluation, so nearly every result shares them.
  thread_local std::shared_ptr<const std::vector<std::string>> last;
  bool same = last && last->size() == metrics.size();
  for (std::size_t i = 0; same && i < metrics.size(); ++i) same = (*last)[i] == metrics[i].name;
  if (!same) {
    auto names = std::make_shared<std::vector<std::string>>();
    names->reserve(metrics.size());
    for (const Metric& m : metrics) names->push_back(m.name);
    last = std::move(names);
  }
  names_ = last;
  values_.reserve(metrics.size());
  for (const Metric& m : metrics) values_.push_back(m.value);
}

const double* ResultMetrics::Find(const std::string& name) const {
  for (std::size_t i = 0; i < values_.size(); ++i) {
    if ((*names_)[i] == name) return &values_[i];
  }
  return nullptr;
}

void ResultMetrics::push_back(const Metric& m) {
  auto names = names_ ? std::make_shared<std::vector<std::string>>(*names_) : std::make_shared<std::vector<std::string>>();
  names->push_back(m.name);
  names_ = std::move(names);
  values_.push_back(m.value);
}

Metrics ResultMetrics::ToMetrics() const {
  Metrics out;
  for (const Ref r : *this) out.push_back(r);
  return out;
}

double EvaluationResult::metric(const std::string& name) const {
  if (const double* v = metrics.Find(name)) return *v;
  throw std::out_of_range("no metric named " + name);
}

const double* EvaluationResult::FindMetric(const std::string& name) const { return metrics.Find(name); }

std::vector<std::string> MetricNames(const std::vector<EvaluationResult>& results) {
  std::vector<std::string> names;
  std::vector<const void*> lists;  // name lists already read (results share them)
  for (const bool completed : {true, false}) {
    for (const EvaluationResult& r : results) {
      if (r.ok != completed) continue;
      if (std::find(lists.begin(), lists.end(), r.metrics.names_id()) != lists.end()) continue;
      lists.push_back(r.metrics.names_id());
      for (const ResultMetrics::Ref m : r.metrics) {
        if (std::find(names.begin(), names.end(), m.name) == names.end()) names.push_back(m.name);
      }
    }
  }
  return names;
}

EvaluationResult Engine::EvaluateTraced(const WorldSpec& world, const Genome& genome, const EvaluationSeeds& seeds,
                                        TraceLog& trace) const {
  (void)genome, (void)seeds, (void)trace;
  throw ConfigError(world.file, "engine", "the engine '" + id() + "' writes no traces");
}

namespace {
// Runs `run` for `world`'s controller: a plug-in controller's exception fails the
// evaluation (the failure policy, --max-failed, decides the rest), named for the plug-in.
template <typename Run>
EvaluationResult Guarded(const WorldSpec& world, const Genome& genome, Run&& run) {
  FORMICA_THROW_UNLESS(world.engine != nullptr && world.controller != nullptr, world.file);
  ValidateGenome(world.controller->parameters(), genome);
  // What an engine reports is checked (a plug-in engine's is not trusted).
  auto checked = [&](EvaluationResult r) {
    const int most = world.layout ? world.layout->resource_count() : 0;
    if (r.ok && (r.collected < 0 || r.collected > most)) {
      r.ok = false;
      r.failure = "engine '" + world.engine_id + "' reported " + std::to_string(r.collected) + " collected, outside 0.." +
                  std::to_string(most) + " (the layout's resources)";
    }
    return r;
  };
  if (world.controller_origin.empty() || world.controller_origin == kBuiltinOrigin) return checked(run());
  auto failed = [&](const std::string& what) {
    EvaluationResult r;
    r.ok = false;
    r.failure = "controller '" + world.controller_id + "' (plug-in " + world.controller_origin + "): the evaluation threw" + what;
    return r;
  };
  // The locale is formica's again after a plug-in's code has run (core/io.h). Only when
  // the plug-in changed it: setlocale is not safe beside other threads, so an evaluation
  // thread calls it only to undo what the plug-in itself did.
  struct Pin {
    ~Pin() {
      if (std::locale() != std::locale::classic()) PinCLocale();
    }
  } pin;
  try {
    return checked(run());
  } catch (const std::exception& e) {
    return failed(std::string(": ") + e.what());
  } catch (...) {
    return failed(" something that is not a std::exception");
  }
}
}  // namespace

EvaluationResult Evaluate(const WorldSpec& world, const Genome& genome,
                          const EvaluationSeeds& seeds, const ProgressFn& progress) {
  return Guarded(world, genome, [&] {
    if (progress) return world.engine->EvaluateWithProgress(world, genome, seeds, progress);
    return world.engine->Evaluate(world, genome, seeds);
  });
}

EvaluationResult EvaluateTraced(const WorldSpec& world, const Genome& genome, const EvaluationSeeds& seeds,
                                TraceLog& trace) {
  return Guarded(world, genome, [&] { return world.engine->EvaluateTraced(world, genome, seeds, trace); });
}

}  // namespace formica
