#pragma once
/// @file
/// A minimal baseline controller: search outward from the nest by a correlated
/// random walk, return with what is found, repeat. No memory, no pheromones.
/// It proves that the controller interface and the GA are not CPFA-specific.

#include <memory>
#include <vector>

#include "core/plugin.h"

namespace formica::random_walk {

/// The registered plug-in, id "formica.random_walk".
class RandomWalkPlugin final : public ControllerPlugin {
 public:
  std::string id() const override { return "formica.random_walk"; }
  std::string description() const override;
  const std::vector<ParameterSpec>& parameters() const override;
  std::unique_ptr<TeamController> MakeTeam(const Genome& genome,
                                           const TeamContext& context) const override;
};

}  // namespace formica::random_walk
