// Registers the random-walk baseline controller ("formica.random_walk").
#include "core/registry.h"
#include "random_walk/random_walk.h"

namespace formica {
void RegisterRandomWalk(Registry& registry) {
  registry.Add(std::make_unique<random_walk::RandomWalkPlugin>());
}
}  // namespace formica
