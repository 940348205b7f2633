// Registers the foraging arena's layout types: power_law, clustered, random.
#include "core/registry.h"
#include "foraging/layouts.h"

namespace formica {
void RegisterForaging(Registry& registry) {
  using foraging::PilesLayoutPlugin;
  registry.Add(std::make_unique<PilesLayoutPlugin>(
      "power_law", "the study's power-law layout: 64 singles, 16 piles of 4, 4 of 16, 1 of 64", 64,
      std::vector<foraging::PileGroup>{{16, 4}, {4, 16}, {1, 64}}));
  registry.Add(std::make_unique<PilesLayoutPlugin>("clustered", "4 piles of 64", 0,
                                                   std::vector<foraging::PileGroup>{{4, 64}}));
  registry.Add(std::make_unique<PilesLayoutPlugin>("random", "256 singles", 256,
                                                   std::vector<foraging::PileGroup>{}));
}
}  // namespace formica
