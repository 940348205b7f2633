#include "core/engine.h"

#include <stdexcept>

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

EvaluationResult Evaluate(const WorldSpec& world, const Genome& genome,
                          const EvaluationSeeds& seeds, const ProgressFn& progress) {
  FORMICA_THROW_UNLESS(world.engine != nullptr && world.controller != nullptr, world.file);
  ValidateGenome(world.controller->parameters(), genome);
  if (progress) return world.engine->EvaluateWithProgress(world, genome, seeds, progress);
  return world.engine->Evaluate(world, genome, seeds);
}

}  // namespace formica
