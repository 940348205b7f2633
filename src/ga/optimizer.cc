#include "ga/optimizer.h"

#include <stdexcept>

#include "ga/cmaes_optimizer.h"
#include "ga/study_ga.h"

namespace formica::ga {

std::vector<std::string> OptimizerIds() { return {"ga", "cmaes"}; }

std::unique_ptr<Optimizer> MakeOptimizer(const std::string& id, const std::vector<ParameterSpec>& specs,
                                         const OptimizerSettings& settings) {
  if (id == "ga") return std::make_unique<StudyGa>(specs, settings);
  if (id == "cmaes") return std::make_unique<CmaesOptimizer>(specs, settings);
  throw std::invalid_argument("unknown optimizer '" + id + "' (known: ga, cmaes)");
}

}  // namespace formica::ga
