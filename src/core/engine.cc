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

double EvaluationResult::metric(const std::string& name) const {
  for (const Metric& m : metrics) {
    if (m.name == name) return m.value;
  }
  throw std::out_of_range("no metric named " + name);
}

const double* EvaluationResult::FindMetric(const std::string& name) const {
  for (const Metric& m : metrics) {
    if (m.name == name) return &m.value;
  }
  return nullptr;
}

std::vector<std::string> MetricNames(const std::vector<EvaluationResult>& results) {
  std::vector<std::string> names;
  for (const bool completed : {true, false}) {
    for (const EvaluationResult& r : results) {
      if (r.ok != completed) continue;
      for (const Metric& m : r.metrics) {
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
